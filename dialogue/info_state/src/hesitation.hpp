#pragma once
// Hesitant speech, made harmless before matching: "um where is the the cathedral" is asked as
// "where is the cathedral". Applied to what a visitor said (typed, or the recognizer's words), never
// to the script's own patterns or examples.
#include <set>
#include <string>
#include <vector>

#include "script_model.hpp"

namespace dubravka::dialogue {

class Hesitations {
 public:
  // Learns what the script's patterns say themselves: a filler word or a repeat written in a pattern
  // ("BYE BYE") is content there and is kept.
  explicit Hesitations(const Script& script);

  // Normalised words (normalise_input) without the hesitations: filler words (UM, UH, ER, HMM...),
  // a word or phrase of up to three words said twice running ("IS THE IS THE"), and a self-repair
  // "X I MEAN Y", which keeps only Y.
  std::vector<std::string> clean(std::vector<std::string> words) const;

 private:
  std::set<std::string> pattern_words_;
  std::set<std::vector<std::string>> pattern_repeats_;
};

}  // namespace dubravka::dialogue
