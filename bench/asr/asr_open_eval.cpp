// Open-vocabulary and non-speech figures (asr/README.md): the kiosk's recognition for a dialogue
// state (the grammar the dialogue publishes there, kiosk::state_recognition) on
//  * generated non-speech sounds (tests/asr/nonspeech.hpp): how many produce a recognition;
//  * visitor questions spoken by several espeak-ng voices: word error rate and how many questions keep
//    their key words, per half of the corpus (TSV: question, target, half; "author"/"heldout").
// Usage: asr_open_eval [--script F] [--state S] [--nonspeech N] [--corpus F.tsv] [--voices N] [--verbose]
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "../../tests/asr/nonspeech.hpp"
#include "../../tests/asr/speech_corpus.hpp"
#include "dubravka/asr/listener.hpp"
#include "dubravka/kiosk/state_recognition.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

std::vector<std::string> words_of(const std::string& s) {
  std::vector<std::string> out;
  std::string w;
  for (char c : s + " ") {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '\'') {
      w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  return out;
}

std::size_t edit_distance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Words that carry no topic: a question keeps its key words when every other word was heard.
const std::set<std::string>& function_words() {
  static const std::set<std::string> w = {
      "a", "an", "the", "is", "are", "was", "were", "be", "been", "do", "does", "did", "can", "could", "would",
      "will", "shall", "should", "may", "might", "must", "i", "me", "my", "we", "us", "our", "you", "your", "it",
      "its", "this", "that", "these", "those", "there", "here", "what", "where", "when", "who", "whom", "which",
      "why", "how", "of", "to", "in", "on", "at", "for", "from", "with", "about", "by", "up", "into", "and", "or",
      "so", "if", "then", "please", "tell", "some", "any", "much", "many", "get", "go", "have", "has", "had",
      "just", "also", "very", "there's", "what's", "i'm", "it's", "let's", "like", "know", "want", "need"};
  return w;
}

struct Question {
  std::string text, half;
};

std::vector<Question> read_corpus(const std::string& file) {
  std::vector<Question> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    if (cols.size() < 3 || cols[0] == "question") continue;
    out.push_back({cols[0], cols.back() == "heldout" ? "heldout" : (cols.back() == "author" ? "author" : cols[2])});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string script = std::string(DUBRAVKA_SOURCE_DIR) + "/scripts/dubrovnik.aiml", state = "Tour", corpus;
  int per_kind = 16, voices = 4;
  bool verbose = false, no_lm = false;
  std::vector<std::string> after;
  RecognizerOptions ro;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--script") script = next();
    else if (a == "--state") state = next();
    else if (a == "--after") after.push_back(next());
    else if (a == "--nonspeech") per_kind = std::stoi(next());
    else if (a == "--corpus") corpus = next();
    else if (a == "--voices") voices = std::stoi(next());
    else if (a == "--verbose") verbose = true;
    else if (a == "--no-lm") no_lm = true;  // the grammar alone (bounded word loop), for comparison
    else if (a == "--min-hiss") ro.min_hiss_fraction = std::stod(next());
    else if (a == "--no-nonspeech-test") ro.min_spectral_change_db = ro.min_spectral_change_hiss_db = ro.min_voiced_fraction = 0;
    else if (a == "--lm") {  // weight bigram unigram common-words wip
      std::istringstream in(next());
      in >> ro.lm_weight >> ro.lm_script_bigram >> ro.lm_script_unigram >> ro.common_words >> ro.lm_wip;
    }
    else {
      std::cerr << "asr_open_eval: unknown option " << a << "\n";
      return 2;
    }
  }
  RecognitionGrammar grammar = kiosk::state_recognition(script, state, after);
  if (no_lm) grammar.sentences.clear();
  Listener listener({}, ro);
  listener.set_grammar(grammar);
  if (per_kind > 0) {
    std::map<std::string, std::pair<int, int>> by_kind;  // recognized, total
    int recognized = 0, total = 0;
    for (auto& s : non_speech_sounds(per_kind)) {
      bool any = false;
      std::string text;
      double change = 0, voiced = 0, formant = 0, hiss = 0;
      for (auto& d : listener.listen(s.samples)) {
        change = std::max(change, d.spectral_change_db);
        voiced = std::max(voiced, d.voiced_fraction);
        formant = std::max(formant, d.formant_change_db);
        hiss = std::max(hiss, d.hiss_fraction);
        if (d.recognized) any = true, text += (text.empty() ? "" : " | ") + d.text;
      }
      by_kind[s.kind].first += any;
      by_kind[s.kind].second += 1;
      recognized += any;
      ++total;
      if (verbose) std::cout << s.name << "\tchange " << std::fixed << std::setprecision(2) << change << "\tvoiced " << voiced << "\tformant " << formant << "\thiss " << hiss << "\t" << (any ? text : "-") << "\n";
    }
    std::cout << "non-speech: " << total - recognized << "/" << total << " produce no recognition ("
              << std::fixed << std::setprecision(1) << 100.0 * (total - recognized) / std::max(1, total) << " %)\n";
    for (auto& [k, v] : by_kind) std::cout << "  " << k << ": " << v.second - v.first << "/" << v.second << " rejected\n";
  }
  if (!corpus.empty()) {
    const auto questions = read_corpus(corpus);
    const std::vector<Voice> all = {{"en-us", 150, 50}, {"en", 165, 50}, {"en+m3", 140, 50}, {"en+f2", 175, 50},
                                    {"en-us+f3", 160, 60}, {"en-gb-scotland", 150, 40}};
    struct Tally {
      std::size_t errors = 0, words = 0, items = 0, kept = 0, key_words = 0, key_heard = 0;
    };
    std::map<std::string, Tally> tally;
    for (auto& q : questions) {
      const auto ref = words_of(q.text);
      for (int v = 0; v < voices && v < static_cast<int>(all.size()); ++v) {
        const Samples audio = pad_in_noise(trim(speak(q.text, all[static_cast<std::size_t>(v)])), 0.6, 0.8, 30, 7u + static_cast<unsigned>(v));
        std::string heard;
        double change = 1e9, voiced = 1e9, formant = 1e9, hiss = 1e9;
        std::string tried;
        for (auto& d : listener.listen(audio)) {
          change = std::min(change, d.spectral_change_db);
          voiced = std::min(voiced, d.voiced_fraction);
          formant = std::min(formant, d.formant_change_db);
          hiss = std::min(hiss, d.hiss_fraction);
          for (auto& a : d.attempts)
            tried += " [" + a.pass + ": " + a.text + " " + std::to_string(static_cast<int>(a.utterance_llr)) + "/" + std::to_string(static_cast<int>(a.worst_word_llr)) + "/" + std::to_string(static_cast<int>(a.whole_llr)) + (a.accepted ? " ok]" : "]");
          if (d.recognized) heard += (heard.empty() ? "" : " ") + d.text;
        }
        const auto hyp = words_of(heard);
        std::set<std::string> hyp_set(hyp.begin(), hyp.end());
        auto& t = tally[q.half];
        t.errors += edit_distance(ref, hyp);
        t.words += ref.size();
        ++t.items;
        bool kept = true;
        for (auto& w : ref) {
          if (function_words().count(w)) continue;
          ++t.key_words;
          if (hyp_set.count(w)) ++t.key_heard;
          else kept = false;
        }
        t.kept += kept;
        if (verbose) std::cout << q.half << "\t" << describe(all[static_cast<std::size_t>(v)]) << "\t" << q.text << "\t=> " << heard << "\tchange " << change << "\tvoiced " << voiced << "\tformant " << formant << "\thiss " << hiss << "\t" << tried << "\n";
      }
    }
    for (auto& [half, t] : tally)
      std::cout << half << ": " << t.items << " spoken questions, word error rate " << std::setprecision(1) << std::fixed
                << 100.0 * t.errors / std::max<std::size_t>(1, t.words) << " %, key words heard " << 100.0 * t.key_heard / std::max<std::size_t>(1, t.key_words)
                << " %, questions with every key word " << 100.0 * t.kept / std::max<std::size_t>(1, t.items) << " %\n";
  }
  return 0;
}
