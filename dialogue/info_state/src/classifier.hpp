#pragma once
// A learned companion to the BM25 retrieval: multinomial logistic regression over the stemmed,
// synonym-mapped terms of each answer category's patterns and examples (unigrams and bigrams),
// trained when first needed. BM25 scores word overlap; the classifier learns which words tell
// categories apart (that "ticket" weighs more than "walls" against walls.length), and gives
// probabilities. Deterministic: a fixed sample order and a fixed number of passes.
#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace dubravka::dialogue {

class Classifier {
 public:
  // One training text: its features and its class (0 .. classes-1).
  struct Sample {
    std::vector<std::string> features;
    std::size_t label = 0;
  };
  void train(const std::vector<Sample>& samples, std::size_t classes);
  // P(class | features) over `among` only (the classes reachable now), in that order; features
  // never seen in training are ignored.
  std::vector<double> probabilities(const std::vector<std::string>& features,
                                    const std::vector<std::size_t>& among) const;
  bool trained() const { return classes_ > 0; }

 private:
  std::unordered_map<std::string, std::size_t> index_;  // feature -> row
  std::vector<double> w_;                               // row-major: feature x class
  std::vector<double> bias_;
  std::size_t classes_ = 0;
};

// The classifier's features of a term sequence: each term, and each pair of neighbours.
std::vector<std::string> classifier_features(const std::vector<std::string>& terms);

}  // namespace dubravka::dialogue
