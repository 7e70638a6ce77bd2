#pragma once
// Lip sync: phonemes -> visemes -> the standard viseme channels of core/face_channels.hpp
// (viseme_sil ... viseme_U), with coarticulation and jaw opening from loudness.
//
// Every phoneme becomes one target (diphthongs two, one per half). A target holds fully over its
// phoneme and ramps in and out over kBlend seconds on either side, so neighbours overlap and blend.
// A phoneme shorter than kShort is weakened in proportion (no flapping on short phonemes), except
// bilabials (p b m): those always close the lips fully, suppress the other visemes and the jaw.
// The jaw follows the loudness envelope of the audio (10 ms RMS frames, fast attack, slow release).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/realizer/speech/tts.hpp"

namespace dubravka::realizer::speech {

inline constexpr int kVisemeCount = 15;  // order of dubravka::face::kVisemes
enum Viseme : int { kSil = 0, kPP, kFF, kTH, kDD, kkk, kCH, kSS, knn, kRR, kaa, kE, kI, kO, kU };

struct MouthFrame {
  std::array<float, kVisemeCount> visemes{};  // weights 0..1 in kVisemes order, summing to 1
  float jaw = 0;                              // jaw opening 0..1
  float weight(std::string_view channel) const;  // by channel name ("viseme_aa"); 0 for others
  int dominant() const;                           // index of the largest weight
};

// espeak-ng mnemonic (en, hr) -> viseme; a diphthong also gives its second half (else -1).
struct VisemePair {
  int first = kSil;
  int second = -1;
  float strength = 1;  // schwa and h are weaker
};
VisemePair viseme_of_espeak(std::string_view phoneme);
// CMU / pocketsphinx phone ("AA", "P", "SIL", ...) -> viseme.
VisemePair viseme_of_arpabet(std::string_view phone);

struct TimedPhone {
  std::string name;
  double start = 0, end = 0;
};

struct VisemeTarget {
  int viseme = kSil;
  double start = 0, end = 0;
  float weight = 1;
};

class LipSync {
 public:
  static constexpr double kBlend = 0.05;  // seconds each side
  static constexpr double kShort = 0.04;

  LipSync() = default;
  static LipSync from_synthesis(const Synthesis& synthesis);
  // Phones from an alignment of recorded audio (arpabet names), with the audio for the jaw.
  static LipSync from_phones(const std::vector<TimedPhone>& phones, const std::vector<std::int16_t>& samples, int sample_rate);

  MouthFrame at(double t) const;  // t: seconds from the start of the speech
  double duration() const { return duration_; }
  const std::vector<VisemeTarget>& targets() const { return targets_; }

 private:
  void add(int viseme, double start, double end, float weight);
  void add_phone(const VisemePair& v, double start, double end);
  void loudness(const std::vector<std::int16_t>& samples, int sample_rate);
  std::vector<VisemeTarget> targets_;
  std::vector<float> envelope_;  // 100 Hz, 0..1
  double duration_ = 0;
};

}  // namespace dubravka::realizer::speech
