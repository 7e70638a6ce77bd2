#pragma once
// The likelihood-ratio tests of one search's best hypothesis against the unconstrained phone loop
// decoded on the same audio (see asr/README.md, Recognition). Larger ratios mean a worse fit.
#include <functional>
#include <string>
#include <vector>

#include "recognizer_support.hpp"

namespace dubravka::asr::detail {

struct PassScore {
  std::vector<const Segment*> words;  // the hypothesis' words (into the segments scored), fillers left out
  std::vector<double> word_llr;       // per word, per frame
  std::string text;                   // the words, lower case, variants' "(2)" removed
  double utterance_llr = 0;           // over the words' span, fillers inside it included
  double worst_word_llr = 0;          // worst word, or a long silence between words
  double whole_llr = 0;               // over every segment, fillers included
  double speech_left_out = 0;         // seconds of sounding frames given to fillers next to a word
};

// `phone_frame`: the phone loop's acoustic score per frame; `sounding(f)`: frame f is as loud as speech.
PassScore score_pass(const std::vector<Segment>& segs, const std::vector<double>& phone_frame,
                     const std::function<bool(int)>& sounding);

}  // namespace dubravka::asr::detail
