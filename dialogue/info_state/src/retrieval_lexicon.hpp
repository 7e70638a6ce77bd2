#pragma once
// Words related to a word the script does not hold, from WordNet 3.0 (Debian wordnet-base): the
// lemmas of its commonest senses and of what those senses are kinds of (hypernyms), so that a
// visitor's "basilica" can reach the script's "church". Read once per process, never changed after.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <unordered_map>
#include <vector>

namespace dubravka::dialogue {

class Lexicon {
 public:
  // The WordNet files in `dir` (index.*, data.*, *.exc); throws std::runtime_error naming the first
  // file that is missing or unreadable.
  explicit Lexicon(const std::filesystem::path& dir);
  // The system's WordNet (/usr/share/wordnet), loaded at its first use; throws as the constructor does.
  static const Lexicon& wordnet();

  // Lower-case lemmas related to `word` (lower case, any inflection), multi-word lemmas with spaces;
  // the word's own base forms first, then in WordNet's order (commonest sense first), no repeats.
  std::vector<std::string> related(const std::string& word) const;

 private:
  struct Sense {
    std::uint8_t pos;  // index into data_
    std::uint32_t offset;
  };
  std::vector<std::pair<std::string, int>> base_forms(const std::string& word) const;  // lemma, part (-1 any)
  void add_synset(const Sense& s, int hops, std::vector<std::string>& out) const;

  std::vector<std::string> data_;                                    // data.noun, .verb, .adj, .adv
  std::unordered_map<std::string, std::vector<Sense>> index_;        // lemma ("_" for spaces) -> senses
  std::unordered_map<std::string, std::vector<std::pair<std::string, int>>> exceptions_;  // irregular form -> bases
};

}  // namespace dubravka::dialogue
