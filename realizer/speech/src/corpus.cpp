#include "dubravka/realizer/speech/corpus.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <pugixml.hpp>

#include "utf8.hpp"

namespace dubravka::realizer::speech {
namespace fs = std::filesystem;
namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_word_char(unsigned char c) { return std::isalnum(c) || c >= 0x80 || c == '\'' || c == '-'; }
bool is_edge_punct(char c) { return std::string_view(",.;:!?").find(c) != std::string_view::npos; }
bool has_letter(std::string_view w) {
  return std::any_of(w.begin(), w.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) >= 0x80; });
}

// Removes printf specifiers, markup, accelerators, quotes and brackets; "" when the sentence is unfit.
std::string clean_sentence(std::string s) {
  std::string t;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '%') {  // %s %d %1$s %-10lu %%
      std::size_t j = i + 1;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || std::string_view("$-+ #.'lhzjtqL*").find(s[j]) != std::string_view::npos) && j - i < 8) ++j;
      if (j < s.size() && std::isalpha(static_cast<unsigned char>(s[j]))) { i = j; t += ' '; continue; }
      return {};
    }
    if (c == '<') {
      std::size_t close = s.find('>', i);
      if (close == std::string::npos) return {};
      i = close;
      t += ' ';
      continue;
    }
    if (c == '_' || c == '&') continue;  // accelerators
    if (std::string_view("\"()[]`*").find(c) != std::string_view::npos) { t += ' '; continue; }
    if (static_cast<unsigned char>(c) == 0xE2 && i + 2 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0x80) {
      unsigned char d = static_cast<unsigned char>(s[i + 2]);
      if (d == 0x9C || d == 0x9D || d == 0x9E || d == 0x98 || d == 0x99) {  // curly quotes
        t += d == 0x99 ? "'" : " ";
        i += 2;
        continue;
      }
      if (d == 0x93 || d == 0x94 || d == 0xA6) return {};  // dashes, ellipsis
    }
    if (static_cast<unsigned char>(c) == 0xC2 && i + 1 < s.size() && (static_cast<unsigned char>(s[i + 1]) == 0xBB || static_cast<unsigned char>(s[i + 1]) == 0xAB)) {
      ++i;  // « »
      t += ' ';
      continue;
    }
    t += c;
  }
  std::vector<std::string> words = split_blanks(t);
  if (words.size() < 4 || words.size() > 40) return {};
  for (std::string& w : words) {
    std::size_t a = 0, b = w.size();
    while (b > a && is_edge_punct(w[b - 1])) --b;
    if (a == b || (!has_letter(std::string_view(w).substr(a, b - a)) && !std::isdigit(static_cast<unsigned char>(w[a])))) return {};
    for (std::size_t i = a; i < b; ++i)
      if (!is_word_char(static_cast<unsigned char>(w[i])) && !(w[i] == '.' && i + 1 < b)) return {};
    if (w[a] == '-' || w[a] == '\'') return {};
    std::size_t digits = static_cast<std::size_t>(std::count_if(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }));
    if (digits > 4) return {};
    if (b - a > 30) return {};
  }
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

std::uint32_t fnv1a(std::string_view s) {
  std::uint32_t h = 2166136261u;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return h;
}

std::uint32_t read_u32(const std::string& d, std::size_t at, bool swap) {
  if (at + 4 > d.size()) return 0;
  std::uint32_t v = static_cast<unsigned char>(d[at]) | static_cast<unsigned char>(d[at + 1]) << 8 |
                    static_cast<unsigned char>(d[at + 2]) << 16 | static_cast<std::uint32_t>(static_cast<unsigned char>(d[at + 3])) << 24;
  if (swap) v = (v >> 24) | ((v >> 8) & 0xFF00) | ((v << 8) & 0xFF0000) | (v << 24);
  return v;
}

}  // namespace

std::vector<std::string> sentences_of(const std::string& text) {
  std::vector<std::string> out;
  std::string flat;
  for (char c : text) flat += (c == '\n' || c == '\t' || c == '\r') ? ' ' : c;
  std::size_t from = 0;
  for (std::size_t i = 0; i <= flat.size(); ++i) {
    bool end = i == flat.size();
    if (!end && (flat[i] == '.' || flat[i] == '!' || flat[i] == '?') && (i + 1 == flat.size() || flat[i + 1] == ' ')) {
      // "Mr. Smith", "e.g. this": not an end when the word is a short abbreviation
      std::size_t w = flat.rfind(' ', i);
      std::string_view last(flat.data() + (w == std::string::npos ? 0 : w + 1), i - (w == std::string::npos ? 0 : w + 1));
      bool abbrev = flat[i] == '.' && (last == "Mr" || last == "Mrs" || last == "Dr" || last == "St" || last == "vs" || last == "etc" ||
                                       last.find('.') != std::string_view::npos || (last.size() == 1 && std::isupper(static_cast<unsigned char>(last[0]))));
      if (abbrev) continue;
      end = true;
      ++i;
    }
    if (!end) continue;
    std::string s = clean_sentence(flat.substr(from, i - from));
    if (!s.empty()) out.push_back(std::move(s));
    from = i;
  }
  return out;
}

bool held_out(const std::string& sentence) { return fnv1a(sentence) % 10 == 3; }

Corpus split_corpus(std::vector<std::string> sentences) {
  Corpus c;
  std::unordered_set<std::string> seen;
  for (std::string& s : sentences) {
    if (!seen.insert(s).second) continue;
    (held_out(s) ? c.eval : c.train).push_back(std::move(s));
  }
  return c;
}

std::vector<std::string> fortune_sentences(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".u8" && e.path().stem() != "art" && e.path().stem() != "ascii-art") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::string text = read_all(f);
    std::istringstream lines(text);
    std::string cookie, line;
    auto flush = [&] {
      for (std::string& s : sentences_of(cookie)) out.push_back(std::move(s));
      cookie.clear();
    };
    while (std::getline(lines, line)) {
      if (line == "%") flush();
      else if (line.find("-- ") != std::string::npos && line.find_first_not_of(" \t") == line.find("-- ")) flush();  // attribution
      else cookie += line + "\n";
    }
    flush();
  }
  return out;
}

std::vector<std::string> read_mo(const fs::path& file, std::string* error) {
  std::vector<std::string> out;
  std::string d = read_all(file);
  if (d.size() < 28) {
    if (error) *error = file.string() + ": not a message catalogue";
    return out;
  }
  std::uint32_t magic = read_u32(d, 0, false);
  bool swap = magic == 0xde120495u;
  if (!swap && magic != 0x950412deu) {
    if (error) *error = file.string() + ": not a message catalogue (bad magic)";
    return out;
  }
  std::uint32_t n = read_u32(d, 8, swap), orig = read_u32(d, 12, swap), trans = read_u32(d, 16, swap);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t olen = read_u32(d, orig + 8 * i, swap);
    std::uint32_t len = read_u32(d, trans + 8 * i, swap), off = read_u32(d, trans + 8 * i + 4, swap);
    if (olen == 0 || static_cast<std::size_t>(off) + len > d.size()) continue;  // the header entry, or damage
    std::string s = d.substr(off, len);
    s = s.substr(0, s.find('\0'));  // first plural form
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::string> catalogue_sentences(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".mo") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files)
    for (const std::string& msg : read_mo(f))
      for (std::string& s : sentences_of(msg)) out.push_back(std::move(s));
  return out;
}

Corpus load_corpus(const std::string& language) {
  Corpus c;
  std::vector<std::string> sentences;
  std::string where = language == "hr" ? kCroatianCatalogues : kFortunesDir;
  sentences = language == "hr" ? catalogue_sentences() : fortune_sentences();
  c = split_corpus(std::move(sentences));
  c.sources.push_back(where);
  if (c.train.empty())
    c.warnings.push_back("no " + language + " sentences found in " + where +
                         (language == "hr" ? " (Croatian catalogues come with installed packages)" : " (install the Debian package 'fortunes')"));
  return c;
}

std::vector<std::string> joined_utterances(const std::vector<std::string>& sentences, std::size_t max_words) {
  std::vector<std::string> out;
  std::string current;
  std::size_t words = 0, count = 0;
  auto flush = [&] {
    if (count >= 2) out.push_back(current);
    current.clear();
    words = count = 0;
  };
  for (const std::string& s : sentences) {
    std::size_t n = split_blanks(s).size();
    if (words + n > max_words) flush();
    if (n > max_words) continue;
    current += (current.empty() ? "" : " ") + s;
    words += n;
    ++count;
  }
  flush();
  return out;
}

namespace {

bool ends_sentence(const std::string& word) {
  std::size_t b = word.find_last_not_of("\"')");
  return b != std::string::npos && std::string_view(".!?").find(word[b]) != std::string_view::npos;
}

// The fixed text of a template: its text nodes and <bot> names; everything else is not what it says.
void template_text(const pugi::xml_node& node, const std::unordered_map<std::string, std::string>& bot, std::string& out) {
  for (const pugi::xml_node& child : node.children()) {
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      out += child.value();
    } else if (child.type() == pugi::node_element) {
      std::string_view name = child.name();
      if (name == "bot") {
        auto it = bot.find(child.attribute("name").value());
        if (it != bot.end()) out += it->second;
      } else if (name == "uppercase" || name == "lowercase") {
        template_text(child, bot, out);
      } else {
        out += ' ';  // srai, star, get, condition, random, think and the d: elements say nothing fixed
      }
    }
  }
}

}  // namespace

std::vector<std::string> script_utterances(const fs::path& script, std::string* error) {
  std::vector<std::string> out;
  pugi::xml_document doc;
  pugi::xml_parse_result parsed = doc.load_file(script.c_str());
  if (!parsed) {
    if (error) *error = script.string() + ": " + parsed.description();
    return out;
  }
  std::unordered_map<std::string, std::string> bot;
  std::vector<pugi::xml_node> templates;  // in document order
  std::vector<pugi::xml_node> stack{doc.document_element()};
  while (!stack.empty()) {
    pugi::xml_node n = stack.back();
    stack.pop_back();
    std::string_view name = n.name();
    if (name.size() >= 3 && name.substr(name.size() - 3) == "bot" && name.find(':') != std::string_view::npos)
      bot[n.attribute("name").value()] = n.attribute("value").value();
    if (name == "template") templates.push_back(n);
    for (pugi::xml_node c = n.last_child(); c; c = c.previous_sibling())
      if (c.type() == pugi::node_element) stack.push_back(c);
  }
  std::unordered_set<std::string> seen;
  for (const pugi::xml_node& t : templates) {
    std::string text;
    template_text(t, bot, text);
    std::vector<std::string> words = split_blanks(text);
    std::string joined;
    std::size_t sentences = 0;
    for (const std::string& w : words) {
      joined += (joined.empty() ? "" : " ") + w;
      sentences += ends_sentence(w);
    }
    if (sentences >= 2 && seen.insert(joined).second) out.push_back(joined);
  }
  return out;
}

}  // namespace dubravka::realizer::speech
