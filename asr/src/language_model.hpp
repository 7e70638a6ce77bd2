#pragma once
// Open vocabulary: a bigram language model for one dialogue state, built from the sentences the
// dialogue publishes ("where * cable car": "*" is a wildcard that any ordinary English may fill),
// interpolated with the unigrams of the commonest words of the general en-us model.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dubravka::asr {

struct CommonWord {
  std::string word;
  double probability = 0;  // unigram probability in the general model
};

// The `count` commonest words of the general model (ARPA or sphinx binary), most frequent first,
// without sentence markers. Read once per process and file (thread-safe); throws std::runtime_error.
const std::vector<CommonWord>& common_words(const std::filesystem::path& general_lm, std::size_t count);

struct LanguageModelWeights {
  double script_bigram = 0.7;   // share of the script's own bigram after a script word
  double script_unigram = 0.5;  // share of the script's words in the unigram distribution
};

// ARPA text of the interpolated bigram. `general` is the common-word list (already restricted to
// words with a pronunciation); every word of the sentences is in the vocabulary.
std::string build_arpa(const std::vector<std::string>& sentences, const std::vector<CommonWord>& general,
                       const LanguageModelWeights& weights = {});

// How ordinary English the words are: the mean natural log-probability per word (the sentence end
// included) under the general model's trigrams. A word the model lacks counts as kUnknownWordLogProb.
// The model is read once per process and file (thread-safe); throws std::runtime_error.
constexpr double kUnknownWordLogProb = -12.0;
double general_log_prob_per_word(const std::filesystem::path& general_lm, const std::vector<std::string>& words);

// The words of the sentences (no "*"), for the dictionary.
std::vector<std::string> sentence_words(const std::vector<std::string>& sentences);

// `sentence` with each of `words` replaced by `by` (single spaces).
std::string replace_words(const std::string& sentence, const std::set<std::string>& words, const std::string& by);

}  // namespace dubravka::asr
