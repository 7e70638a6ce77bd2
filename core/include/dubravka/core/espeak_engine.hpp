#pragma once
// espeak-ng is one engine per process: one voice, one set of initialisation options, and not safe to
// call from two threads. The speech synthesizer (realizer) and the recognizer's pronunciation guesser
// (asr) both use it, so both take this one lock and keep this record: a second espeak_Initialize
// resets the first one's options (phoneme events, buffer length), and a voice set by one changes the
// other's speech (the agent's timing changed when the recognizer guessed words mid-session).
#include <mutex>
#include <string>

namespace dubravka::core {

struct EspeakEngine {
  std::mutex mutex;
  // Set by whoever initialises first (with kEspeakBufferMs and phoneme events, as synthesis needs):
  // the sample rate, or -1 after a failed initialisation; 0 before.
  int sample_rate = 0;
  std::string voice;  // the voice last set by anyone ("" unknown): set yours again when it differs
};

inline constexpr int kEspeakBufferMs = 20;  // synthesis hands out its first audio after one clause

EspeakEngine& espeak_engine();

}  // namespace dubravka::core
