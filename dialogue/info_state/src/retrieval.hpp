#pragma once
// Robust matching: when only a broad pattern (the catch-all "*", or a category marked d:fallback)
// matches, find the answer category whose words fit the input best. A BM25 model over each answer
// category's patterns, its <d:example> questions and the patterns of the categories that srai to it,
// after Snowball stemming, stop-word removal and the script's <d:synonyms>. Only categories reachable
// in the current state, topic and that take part, so retrieval respects the dialogue state.
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <unordered_map>
#include <string>
#include <vector>

#include "classifier.hpp"
#include "dubravka/dialogue/script_problem.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

struct Guess {
  std::size_t category = 0;  // the answer category (an index into Script::categories)
  double confidence = 0;     // 0..1: the share of the input's weight it covers, times its lead
  double score = 0;
};

class Retriever {
 public:
  explicit Retriever(const Script& script);

  // The best answer category for `input` (normalised words) in that context, if any shares a word.
  std::optional<Guess> best(const std::vector<std::string>& input, const std::string& state,
                            const std::vector<std::string>& that, const std::vector<std::string>& topic) const;
  // Every category that shares a word with `input`, best first (the first is `best`).
  std::vector<Guess> rank(const std::vector<std::string>& input, const std::string& state,
                          const std::vector<std::string>& that, const std::vector<std::string>& topic) const;
  // What the engine answers when the Graphmaster matched `matched`: a confident retrieval's category;
  // for a d:fallback pattern that retrieval says belongs elsewhere, the catch-all (asking again
  // beats a confident wrong answer); else nullopt, the match stands. `confidence` is set for a broad match.
  struct Routing {
    std::optional<std::size_t> category;
    std::optional<double> confidence;
  };
  Routing reroute(std::size_t matched, const std::vector<std::string>& input, const std::string& state,
                  const std::vector<std::string>& that, const std::vector<std::string>& topic) const;
  // A category whose match only says "something was said": retrieval may replace it.
  bool is_broad(const Category& c) const;
  // Where a category's answer comes from: itself, or what its fixed-text srai reaches, followed.
  std::size_t destination(std::size_t category) const;
  // Stemmed, synonym-mapped content words of some text (for tests and the checks).
  std::vector<std::string> terms(const std::vector<std::string>& words) const;

 private:
  // The BM25 documents of one context (state, that, topic), built when first needed.
  struct Index {
    std::vector<std::size_t> category;
    std::vector<std::unordered_map<std::string, int>> tf;
    std::vector<double> length;
    std::vector<std::vector<std::set<std::string>>> texts;  // each pattern's and example's terms
    std::unordered_map<std::string, int> df;
    double average = 1;
  };
  std::optional<std::size_t> catch_all(const std::string& state, const std::vector<std::string>& that,
                                       const std::vector<std::string>& topic) const;
  // The answer a category gives: its d:id, or the category itself when it has none.
  std::string answer_of(std::size_t category) const;
  const Index& index_for(const std::string& state, const std::vector<std::string>& that,
                         const std::vector<std::string>& topic) const;

  const Script& s_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, Index> indexes_;
  std::vector<std::size_t> destination_;          // per category
  std::vector<std::vector<std::string>> terms_;   // per category: its own pattern and example terms
  std::vector<std::vector<std::vector<std::string>>> texts_;  // per category: the same, text by text
  std::vector<bool> candidate_;                   // per category: an answer category (d:id or examples)
  std::vector<std::vector<std::vector<std::string>>> synonyms_;  // stemmed phrases, first is canonical
  // The learned model beside BM25, trained on first use (classifier.hpp); one class per answer category.
  const Classifier& classifier() const;
  mutable std::once_flag trained_;
  mutable Classifier classifier_;
  std::vector<std::size_t> class_of_;  // per category: its class, or npos
};

// `dubravka check` warnings: an example that the engine would route to another category, or that it
// would not understand confidently enough.
void check_examples(const Script& script, std::vector<ScriptProblem>& problems);

}  // namespace dubravka::dialogue
