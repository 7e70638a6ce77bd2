#pragma once
// A JSGF (Java Speech Grammar Format 1.0) reader: the grammars the dialogue sends for each state.
//
// It checks a grammar before pocketsphinx sees it (sphinxbase only logs its complaints), reporting
// every problem with its line and column; lists the words, so that pronunciations can be found for
// those not in the dictionary; and derives the "closed" part of a grammar (the alternatives without
// `+` or `*` repetition), which the recognizer tries first: a free word loop such as the dialogue's
// `<word>+` matches anything made of its words, so a fixed phrase is preferred whenever it fits.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace dubravka::asr {

struct JsgfExpansion {
  enum class Kind { Token, RuleRef, Sequence, Alternatives, Optional, Plus, Star, Null, Void };
  Kind kind = Kind::Null;
  std::string text;                     // Token: the word(s); RuleRef: the rule name
  std::vector<JsgfExpansion> children;  // Sequence, Alternatives; one child for Optional, Plus, Star
  std::vector<double> weights;          // Alternatives with /weights/, else empty
  int line = 0, column = 0;
};

struct JsgfRule {
  std::string name;
  bool is_public = false;
  JsgfExpansion body;
  int line = 0;
};

struct JsgfGrammar {
  std::string name;
  std::vector<JsgfRule> rules;

  const JsgfRule* find(std::string_view rule) const;
  // Every word the public rules can produce (lower case; a quoted token's words separately).
  std::set<std::string> words() const;
  // True when a public rule can reach a `+` or `*`.
  bool has_repetition() const;
  // The grammar without the alternatives that need a repetition (`x*` becomes "nothing", `x+` is
  // dropped); nullopt when no public rule is left.
  std::optional<JsgfGrammar> closed() const;
  // The grammar with every repetition bounded: `x+` allows one or two x, `x*` none to two. A free
  // word loop then still takes short answers and a wildcard's word or two, but cannot swallow a
  // whole utterance of unrelated speech word by word.
  JsgfGrammar bounded() const;
  // JSGF text pocketsphinx reads (words lower-cased, rules reachable from a public rule only).
  std::string to_text() const;
};

// Parses and checks: header, grammar name, rule syntax, undefined or duplicate rules, recursion, a
// public rule. Throws InputError with every problem found (file = `source`).
JsgfGrammar parse_jsgf(std::string_view text, const std::filesystem::path& source = "grammar");

// A keyword list for spotting: one phrase per line, optionally followed by a threshold written
// /1e-20/; `#` starts a comment. Throws InputError for bad lines.
struct Keyword {
  std::string phrase;       // lower case, single spaces
  double threshold = 0.0;   // 0: choose by phrase length
};
std::vector<Keyword> parse_keywords(std::string_view text, const std::filesystem::path& source = "keywords");

}  // namespace dubravka::asr
