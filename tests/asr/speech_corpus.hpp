#pragma once
// Test speech for the ASR suites and benchmarks: espeak-ng voices speaking the tour's questions and
// answers (several voices and rates, noise added here), real recordings from ../shared/assets/speech
// and Debian's pocketsphinx-testdata, and two-channel mixes with crosstalk.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/asr/jsgf.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::asr::testing {

using Samples = std::vector<std::int16_t>;

struct Voice {
  std::string name;  // espeak-ng voice, e.g. "en-us", "en-gb+f3"
  int rate = 160;    // words per minute
  int pitch = 50;
};
std::vector<Voice> tour_voices();        // the voices the accuracy figures are measured with
std::string describe(const Voice& v);

// espeak-ng speaking `text` (16 kHz, cached under the system temp folder); empty when espeak-ng fails.
Samples speak(const std::string& text, const Voice& voice);

// `samples` with noise added at `snr_db` relative to the speech level (white plus a 100 Hz hum and
// a little low-passed rumble), reproducible for a seed.
Samples add_noise(const Samples& samples, double snr_db, unsigned seed);
Samples pad(const Samples& samples, double before_s, double after_s);
// The clip with silence before and after it and background noise over all of it, as in a room where
// the noise was there before the visitor spoke (SNR against the clip's own speech level).
Samples pad_in_noise(const Samples& clip, double before_s, double after_s, double snr_db, unsigned seed);
// Without the leading and trailing silence (10 ms frames below -50 dBFS).
Samples trim(const Samples& samples);
Samples scale(const Samples& samples, double gain_db);
// a + b * gain (dB), b delayed by `delay_s`; the result is as long as the longer of the two.
Samples mix(const Samples& a, const Samples& b, double gain_db, double delay_s = 0.0);
// Level of the speech (loudest 10 ms frames), dBFS.
double speech_level_db(const Samples& s);
// Resampled by `factor` and played back at the original rate: tempo and pitch change together.
Samples speed(const Samples& s, double factor);

// Reads a file relative to DUBRAVKA_TEST_DATA (tests/asr) or an absolute one.
std::string read_text(const std::filesystem::path& file);
// The dialogue's grammars for the tour, written by `dubravka chat scripts/dubrovnik.aiml` :grammar.
std::string tour_grammar();        // the Waiting/Tour states (questions about the town)
std::string firsttime_grammar();   // FirstTime: "Is this your first time in Dubrovnik?" (yes/no and questions)

// The fixed sentences (closed alternatives) of a public rule.
std::vector<std::string> closed_sentences(const std::string& jsgf);

// Questions and statements a visitor might say that the tour grammar cannot produce.
std::vector<std::string> out_of_grammar_sentences();

// Real speech.
std::filesystem::path shared_speech_dir();  // ../shared/assets/speech (DUBRAVKA_SHARED respected)
std::filesystem::path pocketsphinx_testdata_dir();
struct Recording {
  std::string name;
  std::string text;   // what is said (lower case)
  Samples samples;
};
// Clips of speech_commands split into single words (yes, no, go, stop, down, left, right, up).
std::vector<Recording> speech_command_words();
std::vector<Recording> librispeech_clips();
std::vector<Recording> rhasspy_clips();
std::vector<Recording> pocketsphinx_librivox_clips();
std::vector<Recording> pocketsphinx_cards_clips();

// "a b c" -> "#JSGF V1.0; grammar g; public <s> = a b c | ...;"
std::string sentence_grammar(const std::vector<std::string>& sentences, const std::string& name = "g");

// Questions spoken one after another (en-us, 150 wpm), 1.2 s apart, in quiet background noise.
Samples questions_in_a_row(const std::vector<std::string>& texts);
// Plays `audio` into microphone `name` (area `name`) in real time, as a device would, until it is all delivered.
void speak_into_microphone(Bus& bus, Clock& clock, const Samples& audio, const std::string& name);

}  // namespace dubravka::asr::testing
