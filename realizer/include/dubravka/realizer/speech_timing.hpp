#pragma once
// When each word of a speech behaviour starts, before it is spoken. Issue 5 plugs espeak-ng in here;
// until then EstimatedSpeechTiming gives deterministic times from syllable counts.
#include <string>
#include <vector>

namespace dubravka::realizer {

struct SpeechTimes {
  std::vector<double> word_starts;  // seconds from speech start, one per word, nondecreasing
  double duration = 0;              // seconds from speech start to its end
};

class SpeechTiming {
 public:
  virtual ~SpeechTiming() = default;
  // `words` as written (punctuation attached); `audio_file` set when the speech plays a recording.
  virtual SpeechTimes time(const std::vector<std::string>& words, const std::string& audio_file) const = 0;
};

struct SpeechRate {
  double syllables_per_second = 4.5;
  double min_word_seconds = 0.12;    // even "a" takes this long
  double comma_pause = 0.15;         // after , ; :
  double sentence_pause = 0.35;      // after . ! ?
};

class EstimatedSpeechTiming final : public SpeechTiming {
 public:
  explicit EstimatedSpeechTiming(SpeechRate rate = {}) : rate_(rate) {}
  SpeechTimes time(const std::vector<std::string>& words, const std::string& audio_file) const override;
  // Vowel groups in the word (at least 1 for any word with a letter or digit).
  static int syllables(const std::string& word);

 private:
  SpeechRate rate_;
};

}  // namespace dubravka::realizer
