// The BusAdapter's state saved and restored with its engine's (BusAdapterOptions::resume): what a
// dialogue process restarted mid-session needs besides the engine to go on as if it had never stopped.
#include <stdexcept>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"

namespace dubravka::dialogue {

namespace {

constexpr const char* kFormat = "dubravka.dialogue.adapter/1";

nlohmann::json output_json(const Output& o) {
  return {{"utterance", o.utterance}, {"bml", o.bml},         {"time_ns", to_ns(o.time)},
          {"trigger", o.trigger},     {"answers", o.answer_ids}, {"confidence", o.confidence ? nlohmann::json(*o.confidence) : nlohmann::json()}};
}

Output output_of(const nlohmann::json& j) {
  Output o;
  o.utterance = j.at("utterance").get<Utterance>();
  o.bml = j.at("bml").get<BmlRequest>();
  o.time = from_ns(j.at("time_ns").get<std::int64_t>());
  o.trigger = j.at("trigger").get<std::string>();
  o.answer_ids = j.at("answers").get<std::vector<std::string>>();
  if (!j.at("confidence").is_null()) o.confidence = j.at("confidence").get<double>();
  return o;
}

nlohmann::json times_json(const std::map<std::string, TimePoint>& times) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, t] : times) j[key] = to_ns(t);
  return j;
}

// States saved before barge-in was kept have none of it: nothing was in progress then.
std::map<std::string, TimePoint> times_of(const nlohmann::json& j, const char* key) {
  std::map<std::string, TimePoint> out;
  if (!j.contains(key)) return out;
  for (const auto& [k, ns] : j.at(key).items()) out[k] = from_ns(ns.get<std::int64_t>());
  return out;
}

}  // namespace

nlohmann::json BusAdapter::save() const {
  std::lock_guard lock(mutex_);
  nlohmann::json j;
  j["format"] = kFormat;
  j["engine"] = engine_.save();
  j["areas"] = nlohmann::json::object();
  for (const auto& [area, seen] : areas_)
    j["areas"][area] = {{"present", seen.present}, {"away", seen.away}, {"observer", seen.observer}, {"attention", seen.attention}};
  j["grammar"] = grammar_sent_ ? nlohmann::json(grammar_state_) : nlohmann::json();
  j["unspoken"] = nlohmann::json::object();
  for (const auto& [block, u] : unspoken_) j["unspoken"][block] = u;
  j["held"] = nlohmann::json::array();
  for (const Output& o : held_) j["held"].push_back(output_json(o));
  j["talking"] = talking_;
  j["awaiting"] = nlohmann::json::object();
  for (const auto& [area, a] : awaiting_) j["awaiting"][area] = {{"count", a.count}, {"since_ns", to_ns(a.since)}};
  j["timers_held"] = timers_held_;
  j["agent_speaking"] = agent_speaking_;
  j["own_blocks"] = own_blocks_;
  // Barge-in: when voices and her speech began, and the pause she is in (its block ends at his result).
  j["voice_since"] = times_json(voice_since_);
  j["speech_since"] = times_json(speech_since_);
  j["listening"] = listening_ ? nlohmann::json{{"block", listening_->block}, {"area", listening_->area}, {"over", listening_->over}}
                             : nlohmann::json();
  return j;
}

// Everything is read before anything changes: a state that does not fit leaves engine and adapter fresh.
void BusAdapter::restore(const nlohmann::json& j) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("saved dialogue state: " + why); };
  if (!j.is_object()) fail("not a JSON object");
  if (j.value("format", std::string()) != kFormat)
    fail("format '" + j.value("format", std::string()) + "', expected '" + kFormat + "'");
  std::map<std::string, Seen> areas;
  std::optional<std::string> grammar;
  std::map<std::string, Utterance> unspoken;
  std::vector<Output> held;
  std::map<std::string, Awaited> awaiting;
  try {
    for (const auto& [area, s] : j.at("areas").items())
      areas[area] = {s.at("present").get<bool>(), s.at("away").get<bool>(), s.at("observer").get<bool>(),
                     s.value("attention", std::string())};  // absent in states saved before side talk
    if (!j.at("grammar").is_null()) grammar = j.at("grammar").get<std::string>();
    for (const auto& [block, u] : j.at("unspoken").items()) unspoken[block] = u.get<Utterance>();
    for (const auto& o : j.at("held")) held.push_back(output_of(o));
    for (const auto& [area, a] : j.at("awaiting").items())
      awaiting[area] = {a.at("count").get<int>(), from_ns(a.at("since_ns").get<std::int64_t>())};
    auto talking = j.at("talking").get<std::map<std::string, bool>>();
    auto speaking = j.at("agent_speaking").get<std::map<std::string, bool>>();
    const bool timers_held = j.at("timers_held").get<bool>();
    const int own_blocks = j.at("own_blocks").get<int>();
    auto voice_since = times_of(j, "voice_since");
    auto speech_since = times_of(j, "speech_since");
    std::optional<Listening> listening;
    if (j.contains("listening") && !j.at("listening").is_null())
      listening = Listening{j.at("listening").at("block").get<std::string>(), j.at("listening").at("area").get<std::string>(),
                            j.at("listening").at("over").get<bool>()};
    engine_.restore(j.at("engine"));  // the last check: it changes nothing when it throws
    areas_ = std::move(areas);
    grammar_sent_ = grammar.has_value();
    grammar_state_ = grammar.value_or("");
    unspoken_ = std::move(unspoken);
    held_ = std::move(held);
    awaiting_ = std::move(awaiting);
    talking_ = std::move(talking);
    agent_speaking_ = std::move(speaking);
    timers_held_ = timers_held;
    own_blocks_ = own_blocks;
    voice_since_ = std::move(voice_since);
    speech_since_ = std::move(speech_since);
    listening_ = std::move(listening);
  } catch (const nlohmann::json::exception& e) {
    fail(e.what());
  }
}

}  // namespace dubravka::dialogue
