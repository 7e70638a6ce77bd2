#pragma once
// The recognition the kiosk uses in a dialogue state, outside the kiosk: for `dubravka asr --script
// --state` and for spoken evaluations of a script. The grammar is the one the dialogue publishes on
// the bus in that state (dialogue.grammar), so the kiosk and these tools listen for the same things.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::kiosk {

// The dialogue.grammar of `state`. With `after` (chat lines: "left: yes", ":arrive right",
// ":wait 2"), the script runs from its start through them first (a visitor who speaks before
// arriving arrives first) and must then be in `state`; the grammar then includes what that context
// opens (topics). Throws InputError naming the script, the line or the state and the reason.
RecognitionGrammar state_recognition(const std::filesystem::path& script, const std::string& state,
                                     const std::vector<std::string>& after = {});

struct Heard {
  std::string text;                   // the recognized utterances' words, joined; "" when none
  std::vector<RecognizedWord> words;  // with per-word confidences
  // Other readings that passed the recognizer's tests (one utterance heard: its alternatives).
  std::vector<std::string> alternatives;
  int utterances = 0;                 // found by the endpointer
  int recognized = 0;
  // Per utterance, how it was decided: each pass tried ("lm 'where is it' 41.2/97.0/35.3 0.10 s
  // rejected"), or "not speech": for tools that look at failures.
  std::vector<std::string> decisions;
};

// Loads the recognizer once for one state; hears any number of recordings, each endpointed and
// decoded as the kiosk's ASR does (one microphone, no agent voice). Not thread-safe: one per thread.
class StateHearing {
 public:
  // `recognizer`: the thresholds (asr::set_recognizer_option); the defaults are the kiosk's.
  StateHearing(const std::filesystem::path& script, const std::string& state, const std::vector<std::string>& after = {},
               asr::RecognizerOptions recognizer = {});
  // For a grammar at hand (a script changed in memory); set_grammar switches it, as the kiosk does.
  explicit StateHearing(const RecognitionGrammar& grammar, asr::RecognizerOptions recognizer = {});
  void set_grammar(const RecognitionGrammar& grammar);  // throws InputError
  ~StateHearing();
  Heard hear(const std::filesystem::path& wav);          // throws InputError for a bad file
  Heard hear(std::span<const std::int16_t> samples_16k);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One recording at once: StateHearing(script, state).hear(wav).text.
std::string hear(const std::filesystem::path& script, const std::string& state, const std::filesystem::path& wav);

}  // namespace dubravka::kiosk
