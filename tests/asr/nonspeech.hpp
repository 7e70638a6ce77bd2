#pragma once
// Non-speech sounds for the rejection tests and benchmark, generated in code from a fixed seed:
// coughs, door slams, music snippets, tones, clapping, babble and the bundled session's voiced test
// signal. Each comes with 0.6 s of room noise before and 0.8 s after it, as the speech items do.
#include <cstdint>
#include <string>
#include <vector>

namespace dubravka::asr::testing {

struct NonSpeech {
  std::string kind;  // "cough", "door", "music", "tone", "clap", "babble", "buzz"
  std::string name;  // kind and number
  std::vector<std::int16_t> samples;  // 16 kHz mono
};

// `per_kind` sounds of each of the seven kinds (7 x per_kind in all), the same on every run.
std::vector<NonSpeech> non_speech_sounds(int per_kind);

}  // namespace dubravka::asr::testing
