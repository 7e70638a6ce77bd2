#include "retrieval_lexicon.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dubravka::dialogue {
namespace {

constexpr std::array<const char*, 4> kPos = {"noun", "verb", "adj", "adv"};
// A word's commonest senses only: the rare ones ("church" as a verb, to perform a church service)
// would bring words that have nothing to do with the visitor's question.
constexpr std::size_t kSenses = 2;
// Pointers worth following: what a sense is a kind or instance of (@, @i), similar adjectives (&), the
// noun an adjective is a value of ("tall" -> "height", =), the noun an adjective pertains to (\).
constexpr std::array<const char*, 5> kPointers = {"@", "@i", "&", "=", "\\"};

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("WordNet data missing: cannot read " + file.string() + " (install the Debian package wordnet-base, tools/deps.txt)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int pos_of(char c) {
  switch (c) {
    case 'n': return 0;
    case 'v': return 1;
    case 'a':
    case 's': return 2;
    case 'r': return 3;
  }
  return -1;
}

std::string spaced(std::string lemma) {
  std::replace(lemma.begin(), lemma.end(), '_', ' ');
  if (auto paren = lemma.find('('); paren != std::string::npos) lemma.erase(paren);  // adjective markers "(a)"
  return lemma;
}

void add_once(std::vector<std::string>& out, std::string w) {
  if (!w.empty() && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(std::move(w));
}

}  // namespace

Lexicon::Lexicon(const std::filesystem::path& dir) {
  for (std::size_t p = 0; p < kPos.size(); ++p) {
    data_.push_back(read_all(dir / (std::string("data.") + kPos[p])));
    std::istringstream index(read_all(dir / (std::string("index.") + kPos[p])));
    for (std::string line; std::getline(index, line);) {
      if (line.empty() || line[0] == ' ') continue;  // the licence at the top
      // lemma pos synset_cnt p_cnt [ptr_symbol...] sense_cnt tagsense_cnt synset_offset...
      std::istringstream f(line);
      std::string lemma, pos;
      std::size_t synsets = 0, pointers = 0;
      f >> lemma >> pos >> synsets >> pointers;
      std::string skip;
      for (std::size_t i = 0; i < pointers + 2; ++i) f >> skip;
      auto& senses = index_[lemma];
      for (std::size_t i = 0; i < synsets && i < kSenses; ++i) {
        std::uint32_t offset = 0;
        if (f >> offset) senses.push_back({static_cast<std::uint8_t>(p), offset});
      }
    }
  }
  for (std::size_t p = 0; p < kPos.size(); ++p) {
    std::istringstream exc(read_all(dir / (std::string(kPos[p]) + ".exc")));
    for (std::string line; std::getline(exc, line);) {
      std::istringstream f(line);
      std::string form, base;
      f >> form;
      while (f >> base) exceptions_[form].emplace_back(base, static_cast<int>(p));
    }
  }
}

const Lexicon& Lexicon::wordnet() {
  static const Lexicon lexicon("/usr/share/wordnet");
  return lexicon;
}

// WordNet's own morphology (morphy), part of speech by part of speech: the word itself (any part),
// its irregular forms, then the regular endings taken off ("founded" is a verb only, never the noun "found").
std::vector<std::pair<std::string, int>> Lexicon::base_forms(const std::string& word) const {
  struct Ending {
    const char *end, *base;
    int pos;
  };
  static const std::array<Ending, 15> kEndings = {{{"ses", "s", 0}, {"xes", "x", 0}, {"zes", "z", 0}, {"ches", "ch", 0},
                                                  {"shes", "sh", 0}, {"men", "man", 0}, {"ies", "y", 0}, {"s", "", 0},
                                                  {"ies", "y", 1}, {"s", "", 1}, {"es", "e", 1}, {"es", "", 1},
                                                  {"ed", "e", 1}, {"ed", "", 1}, {"ing", "e", 1}}};
  std::vector<std::pair<std::string, int>> out;
  auto add = [&](const std::string& b, int pos) {
    if (!index_.count(b)) return;
    std::pair<std::string, int> f{b, pos};
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  };
  add(word, -1);
  if (auto it = exceptions_.find(word); it != exceptions_.end())
    for (auto& [b, pos] : it->second) add(b, pos);
  for (auto& e : kEndings) {
    std::string end = e.end;
    if (word.size() <= end.size() + 2 || word.compare(word.size() - end.size(), end.size(), end) != 0) continue;
    add(word.substr(0, word.size() - end.size()) + e.base, e.pos);
  }
  for (const char* end : {"ing", "er", "est"}) {  // "walking" -> "walk"; "taller" -> "tall"
    std::string e = end;
    if (word.size() > e.size() + 2 && word.compare(word.size() - e.size(), e.size(), e) == 0)
      add(word.substr(0, word.size() - e.size()), e == "ing" ? 1 : 2);
  }
  return out;
}

void Lexicon::add_synset(const Sense& s, int hops, std::vector<std::string>& out) const {
  const std::string& data = data_[s.pos];
  if (s.offset >= data.size()) return;
  auto end = data.find('\n', s.offset);
  // synset_offset lex_filenum ss_type w_cnt(hex) [word lex_id]... p_cnt [symbol offset pos source/target]...
  std::istringstream f(data.substr(s.offset, end == std::string::npos ? std::string::npos : end - s.offset));
  std::string offset, file, type, count;
  f >> offset >> file >> type >> count;
  const auto words = std::stoul(count, nullptr, 16);
  for (unsigned long i = 0; i < words; ++i) {
    std::string w, lex_id;
    f >> w >> lex_id;
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    add_once(out, spaced(w));
  }
  std::size_t pointers = 0;
  f >> pointers;
  std::vector<Sense> next;
  for (std::size_t i = 0; i < pointers; ++i) {
    std::string symbol, pos, source_target;
    std::uint32_t target = 0;
    f >> symbol >> target >> pos >> source_target;
    if (hops > 0 && !pos.empty() && pos_of(pos[0]) >= 0 &&
        std::find(kPointers.begin(), kPointers.end(), symbol) != kPointers.end())
      next.push_back({static_cast<std::uint8_t>(pos_of(pos[0])), target});
  }
  for (auto& n : next) add_synset(n, hops - 1, out);
}

std::vector<std::string> Lexicon::related(const std::string& word) const {
  auto bases = base_forms(word);
  std::vector<std::string> out;
  for (auto& b : bases) add_once(out, spaced(b.first));
  for (auto& [b, pos] : bases)
    for (auto& s : index_.at(b))
      if (pos < 0 || s.pos == pos) add_synset(s, 1, out);
  return out;
}

}  // namespace dubravka::dialogue
