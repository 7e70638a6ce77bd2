#include "dubravka/core/speech_messages.hpp"

namespace dubravka {

void to_json(nlohmann::json& j, const SpeechActivity& a) {
  j = {{"microphone", a.microphone}, {"area", a.area}, {"speaking", a.speaking}};
}
void from_json(const nlohmann::json& j, SpeechActivity& a) {
  a.microphone = j.value("microphone", "");
  j.at("area").get_to(a.area);
  j.at("speaking").get_to(a.speaking);
}

void to_json(nlohmann::json& j, const RecognizedWord& w) {
  j = {{"word", w.word}, {"start", w.start}, {"end", w.end}, {"confidence", w.confidence}};
}
void from_json(const nlohmann::json& j, RecognizedWord& w) {
  j.at("word").get_to(w.word);
  w.start = j.value("start", 0.0);
  w.end = j.value("end", 0.0);
  w.confidence = j.value("confidence", 0.0);
}

void to_json(nlohmann::json& j, const SpeechRecognized& r) {
  j = {{"area", r.area},         {"text", r.text},           {"words", r.words},
       {"duration", r.duration}, {"confidence", r.confidence}, {"grammar", r.grammar}};
  if (!r.alternatives.empty()) j["alternatives"] = r.alternatives;
}
void from_json(const nlohmann::json& j, SpeechRecognized& r) {
  j.at("area").get_to(r.area);
  j.at("text").get_to(r.text);
  r.words = j.value("words", std::vector<RecognizedWord>{});
  r.duration = j.value("duration", 0.0);
  r.confidence = j.value("confidence", 0.0);
  r.grammar = j.value("grammar", "");
  r.alternatives = j.value("alternatives", std::vector<std::string>{});
}

void to_json(nlohmann::json& j, const SpeechUnrecognized& u) {
  j = {{"area", u.area}, {"duration", u.duration}, {"hypothesis", u.hypothesis}, {"grammar", u.grammar}};
}
void from_json(const nlohmann::json& j, SpeechUnrecognized& u) {
  j.at("area").get_to(u.area);
  u.duration = j.value("duration", 0.0);
  u.hypothesis = j.value("hypothesis", "");
  u.grammar = j.value("grammar", "");
}

void to_json(nlohmann::json& j, const SpeechIgnored& i) { j = {{"area", i.area}, {"duration", i.duration}, {"reason", i.reason}}; }
void from_json(const nlohmann::json& j, SpeechIgnored& i) {
  j.at("area").get_to(i.area);
  i.duration = j.value("duration", 0.0);
  i.reason = j.value("reason", "");
}

void to_json(nlohmann::json& j, const SpeechCollision& c) { j = {{"overlap", c.overlap}}; }
void from_json(const nlohmann::json& j, SpeechCollision& c) { c.overlap = j.value("overlap", 0.0); }

void to_json(nlohmann::json& j, const RecognitionGrammar& g) {
  j = {{"name", g.name}, {"jsgf", g.jsgf}, {"keywords", g.keywords}};
  if (!g.sentences.empty()) j["sentences"] = g.sentences;
}
void from_json(const nlohmann::json& j, RecognitionGrammar& g) {
  j.at("name").get_to(g.name);
  g.jsgf = j.value("jsgf", "");
  g.keywords = j.value("keywords", std::vector<std::string>{});
  g.sentences = j.value("sentences", std::vector<std::string>{});
}

// The event log keeps the agent's audio as metadata only, as it does for microphone blocks.
void to_json(nlohmann::json& j, const AgentAudio& a) {
  j = {{"sample_rate", a.sample_rate}, {"samples", a.samples.size()}};
  if (a.from > 0) j["from"] = a.from;
}
void from_json(const nlohmann::json& j, AgentAudio& a) {
  a.sample_rate = j.value("sample_rate", 22050);
  a.from = j.value("from", 0.0);
}

}  // namespace dubravka
