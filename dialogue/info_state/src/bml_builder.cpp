#include "bml_builder.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <vector>

#include "dubravka/core/xml_text.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

const char* composition(BmlPriority p) {
  switch (p) {
    case BmlPriority::Interrupt: return "REPLACE";  // stop what is being said
    case BmlPriority::Merge: return "MERGE";        // run alongside it
    case BmlPriority::Normal: return "APPEND";      // after it
  }
  return "APPEND";
}

std::string bare(const std::string& word) {
  std::string out;
  for (char c : word) {
    if (std::isalnum(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) >= 0x80) out += c;
  }
  return to_lower(out);
}

bool is_greeting(const std::vector<std::string>& words) {
  static const std::set<std::string> greetings = {"hello", "hi", "welcome", "goodbye", "bye"};
  if (words.empty()) return false;
  auto first = bare(words[0]);
  return greetings.count(first) || (first == "good" && words.size() > 1 && bare(words[1]) == "morning");
}

bool is_affirmation(const std::vector<std::string>& words) {
  static const std::set<std::string> yes = {"yes", "yeah", "certainly", "exactly", "indeed", "sure", "right", "correct"};
  if (words.empty()) return false;
  auto first = bare(words[0]);
  return yes.count(first) || (first == "of" && words.size() > 1 && bare(words[1]) == "course");
}

// Stress falls on numbers and on names (capitalised words inside a sentence): the facts of a tour.
bool is_stressed(const std::vector<std::string>& words, std::size_t i) {
  auto b = bare(words[i]);
  if (b.empty()) return false;
  bool number = std::isdigit(static_cast<unsigned char>(b[0])) != 0;
  bool sentence_start = i == 0 || ends_sentence(words[i - 1]);
  bool name = !sentence_start && std::isupper(static_cast<unsigned char>(words[i][0])) && bare(words[i]) != "i";
  return number || name;
}

}  // namespace

std::string gaze_target(const std::string& area) { return "user." + area; }

namespace {

void replace_all(std::string& text, const std::string& mark, const std::string& by) {
  for (auto at = text.find(mark); at != std::string::npos; at = text.find(mark, at + by.size())) text.replace(at, mark.size(), by);
}

// The author aims at whoever the line is for ({addressee}: user.left, user.right, user.both) or whoever
// spoke ({speaker}), and times behaviours by sentence ({sentence2}: where the second one starts; past the
// last, the last one's start) without counting words.
std::string fill_author_marks(const BmlSpec& spec, const std::vector<std::size_t>& sentence_starts) {
  std::string own = spec.author_bml;
  replace_all(own, "{addressee}", gaze_target(spec.addressee));
  replace_all(own, "{speaker}", gaze_target(spec.speaker.empty() ? spec.addressee : spec.speaker));
  const std::string mark = "{sentence";
  for (auto at = own.find(mark); at != std::string::npos; at = own.find(mark, at + 1)) {
    const auto close = own.find('}', at);
    if (close == std::string::npos) break;
    const std::string digits = own.substr(at + mark.size(), close - at - mark.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 3) continue;
    const std::size_t n = std::stoul(digits);
    const std::size_t k = std::min(n, sentence_starts.size() + 1);
    own.replace(at, close + 1 - at, k <= 1 ? std::string("speech1:start") : "speech1:w" + std::to_string(sentence_starts[k - 2]));
  }
  return own;
}

}  // namespace

std::string build_bml(const BmlSpec& spec) {
  auto words = split_words(spec.text);
  bool author = !spec.author_bml.empty();
  bool author_gaze = spec.author_bml.find("<gaze") != std::string::npos;

  // Where the rules need sync points: beats on stressed words, gaze shifts at sentence starts.
  constexpr std::size_t kMaxBeats = 3;
  std::vector<std::size_t> beats;
  std::vector<std::size_t> sentence_starts;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (!author && beats.size() < kMaxBeats && is_stressed(words, i)) beats.push_back(i);
    if (i > 0 && ends_sentence(words[i - 1])) sentence_starts.push_back(i);
  }
  // Every sentence start carries a mark, so the realizer's progress tells the engine where to resume.
  std::set<std::size_t> syncs(beats.begin(), beats.end());
  syncs.insert(sentence_starts.begin(), sentence_starts.end());
  bool both = spec.addressee == "both";

  std::string out = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + xml_escape(spec.id) +
                    "\" characterId=\"dubravka\" composition=\"" + composition(spec.priority) + "\">";
  if (!words.empty()) {
    out += "<speech id=\"speech1\"><text>";
    for (std::size_t i = 0; i < words.size(); ++i) {
      if (i > 0) out += ' ';
      if (syncs.count(i)) out += "<sync id=\"w" + std::to_string(i) + "\"/>";
      out += xml_escape(words[i]);
    }
    out += "</text></speech>";
  }
  std::string start = words.empty() ? "" : " start=\"speech1:start\"";
  if (!author_gaze && (spec.addressee == "left" || spec.addressee == "right")) {
    // A gaze shift, not a gaze: she keeps looking at the addressee for the whole line and after it,
    // while the visitor answers (a plain gaze returns to straight ahead after a moment).
    out += "<gazeShift id=\"gaze1\" target=\"" + gaze_target(spec.addressee) + "\" influence=\"HEAD\"" + start + "/>";
  } else if (!author_gaze && both) {
    // Speaking to both: alternate between them sentence by sentence, starting on the left.
    out += "<gazeShift id=\"gaze1\" target=\"user.left\" influence=\"HEAD\"" + start + "/>";
    int n = 2;
    for (auto s : sentence_starts) {
      out += "<gazeShift id=\"gaze" + std::to_string(n) + "\" target=\"" + (n % 2 == 0 ? "user.right" : "user.left") +
             "\" influence=\"HEAD\" start=\"speech1:w" + std::to_string(s) + "\"/>";
      ++n;
    }
  }
  if (author) {
    out += fill_author_marks(spec, sentence_starts);
  } else {
    if (is_greeting(words)) out += "<gesture id=\"wave1\" lexeme=\"WAVE\" mode=\"RIGHT_HAND\"" + start + "/>";
    if (is_affirmation(words)) out += "<head id=\"nod1\" lexeme=\"NOD\"" + start + "/>";
    int n = 1;
    for (auto b : beats) {
      out += "<gesture id=\"beat" + std::to_string(n++) + "\" lexeme=\"BEAT\" start=\"speech1:w" + std::to_string(b) + "\"/>";
    }
  }
  out += "</bml>";
  return out;
}

}  // namespace dubravka::dialogue
