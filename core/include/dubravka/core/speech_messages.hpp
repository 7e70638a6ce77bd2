#pragma once
// What the speech recognizer says about what the visitors said (issue 8), and what the dialogue tells it
// to listen for. Plain values: the dialogue and the ASR never include each other.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace dubravka {

// input.speech.activity: voice activity started or ended on one channel (after endpointing).
struct SpeechActivity {
  static constexpr std::string_view kType = "input.speech.activity";
  std::string microphone;
  std::string area;          // user area of the microphone
  bool speaking = false;     // true at speech start, false at speech end
};
void to_json(nlohmann::json& j, const SpeechActivity& a);
void from_json(const nlohmann::json& j, SpeechActivity& a);

struct RecognizedWord {
  std::string word;
  double start = 0.0;        // seconds from the utterance's start
  double end = 0.0;
  double confidence = 0.0;   // 0..1
};
void to_json(nlohmann::json& j, const RecognizedWord& w);
void from_json(const nlohmann::json& j, RecognizedWord& w);

// input.speech.recognized: one utterance decoded whole against the current grammar.
// The message origin is the utterance's start time.
struct SpeechRecognized {
  static constexpr std::string_view kType = "input.speech.recognized";
  std::string area;          // the speaker's user area (after crosstalk rejection)
  std::string text;          // lower-case words separated by single spaces
  std::vector<RecognizedWord> words;
  double duration = 0.0;     // seconds of speech
  double confidence = 0.0;   // 0..1
  std::string grammar;       // name of the grammar / dialogue state it was decoded against
  // Other readings of the same utterance that passed the recognizer's tests, best first (the
  // language model's N-best; in the JSON only when there are some). The dialogue may take one it
  // understands better than `text`; the recognizer knows nothing of what the words mean.
  std::vector<std::string> alternatives;
};
void to_json(nlohmann::json& j, const SpeechRecognized& r);
void from_json(const nlohmann::json& j, SpeechRecognized& r);

// input.speech.unrecognized: speech was heard but matched nothing the current grammar allows.
struct SpeechUnrecognized {
  static constexpr std::string_view kType = "input.speech.unrecognized";
  std::string area;
  double duration = 0.0;
  std::string hypothesis;    // what an open decode heard, when available (for the log only)
  std::string grammar;
};
void to_json(nlohmann::json& j, const SpeechUnrecognized& u);
void from_json(const nlohmann::json& j, SpeechUnrecognized& u);

// input.speech.ignored: speech activity that ended and will get no recognition result (a cough, a
// door, a tone; a burst too short to be a word; an utterance that collided with the other visitor's).
// With it, every end of speech activity is followed by exactly one of recognized, unrecognized or
// ignored for that area, so the dialogue can wait for the result without guessing.
struct SpeechIgnored {
  static constexpr std::string_view kType = "input.speech.ignored";
  std::string area;
  double duration = 0.0;
  std::string reason;        // "non-speech", "too short", "collision"
};
void to_json(nlohmann::json& j, const SpeechIgnored& i);
void from_json(const nlohmann::json& j, SpeechIgnored& i);

// input.speech.collision: both visitors spoke at the same time.
struct SpeechCollision {
  static constexpr std::string_view kType = "input.speech.collision";
  double overlap = 0.0;      // seconds both channels carried their own speech
};
void to_json(nlohmann::json& j, const SpeechCollision& c);
void from_json(const nlohmann::json& j, SpeechCollision& c);

// dialogue.grammar: what the recognizer should listen for from now on (sent when the dialogue state
// changes). Either a JSGF grammar, a keyword list, or both (keywords spot inside free speech).
struct RecognitionGrammar {
  static constexpr std::string_view kType = "dialogue.grammar";
  std::string name;                   // dialogue state name, echoed in recognition messages
  std::string jsgf;                   // complete JSGF text, "" for none
  std::vector<std::string> keywords;  // lower-case phrases
  // Open vocabulary: sentences visitors may say in this state, lower case, "*" where any ordinary
  // English may stand (an AIML wildcard). The recognizer builds a language model from them.
  std::vector<std::string> sentences;
};
void to_json(nlohmann::json& j, const RecognitionGrammar& g);
void from_json(const nlohmann::json& j, RecognitionGrammar& g);

// output.audio.block: audio the agent is playing through the loudspeaker right now (its origin is the
// time the first sample leaves the speaker), so the recognizer can suppress the agent's own voice.
struct AgentAudio {
  static constexpr std::string_view kType = "output.audio.block";
  int sample_rate = 22050;
  std::vector<std::int16_t> samples;
  double from = 0;  // s into her line of samples[0]: a line is sent in pieces as it plays (0: its start)
};
void to_json(nlohmann::json& j, const AgentAudio& a);
void from_json(const nlohmann::json& j, AgentAudio& a);

}  // namespace dubravka
