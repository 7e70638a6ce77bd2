// Saving and restoring an Engine's memory (engine_memory.hpp): a dialogue process killed mid-session
// starts again from its last saved state, greets nobody twice and keeps its timers and random choices.
#include <sstream>
#include <stdexcept>

#include "builtin_variables.hpp"
#include "engine_memory.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

namespace {

constexpr const char* kFormat = "dubravka.dialogue.engine/1";

// A time that may be unknown: nanoseconds, or null.
nlohmann::json ns_or_null(const std::optional<TimePoint>& t) { return t ? nlohmann::json(to_ns(*t)) : nlohmann::json(); }

// A time saved under `key`, or none when null or (a state saved before the field existed) absent.
std::optional<TimePoint> time_or_none(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return from_ns(j.at(key).get<std::int64_t>());
}

nlohmann::json spoken_json(const Spoken& s) {
  return {{"bml_id", s.bml_id},
          {"text", s.text},
          {"full_text", s.full_text},
          {"reached", s.reached},
          {"reached_at_ns", ns_or_null(s.reached_at)},
          {"reply", s.reply},
          {"resumable", s.resumable},
          {"front_since_ns", ns_or_null(s.front_since)},
          {"paused_at_ns", ns_or_null(s.paused_at)}};
}

Spoken spoken_of(const nlohmann::json& j) {
  Spoken s;
  s.bml_id = j.at("bml_id").get<std::string>();
  s.text = j.at("text").get<std::string>();
  s.full_text = j.at("full_text").get<std::string>();
  s.reached = j.at("reached").get<std::size_t>();
  if (!j.at("reached_at_ns").is_null()) s.reached_at = from_ns(j.at("reached_at_ns").get<std::int64_t>());
  s.reply = j.at("reply").get<bool>();
  s.resumable = j.value("resumable", true);  // a state saved before d:resumable: every line was
  s.front_since = time_or_none(j, "front_since_ns");
  s.paused_at = time_or_none(j, "paused_at_ns");
  return s;
}

nlohmann::json script_json(const Script& script) {
  return {{"file", script.file.filename().string()}, {"categories", script.categories.size()}};
}

void fail(const std::string& why) { throw std::invalid_argument("saved dialogue state: " + why); }

}  // namespace

nlohmann::json save_memory(const EngineMemory& m, const Script& script) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["script"] = script_json(script);
  j["state"] = m.state;
  j["variables"] = m.vars;
  j["that"] = m.that;
  j["users"] = {{"left", {{"present", m.left_present}, {"away", m.left_away}}},
                {"right", {{"present", m.right_present}, {"away", m.right_away}}}};
  j["queue"] = nlohmann::json::array();
  for (const Spoken& s : m.queue) j["queue"].push_back(spoken_json(s));
  j["interrupted"] = m.interrupted ? spoken_json(*m.interrupted) : nlohmann::json();
  j["last_text"] = m.last_text;
  j["timers"] = nlohmann::json::array();
  for (const PendingTimer& t : m.timers)
    j["timers"].push_back({{"name", t.name},
                           {"due_ns", to_ns(t.due)},
                           {"order", t.order},
                           {"after_block", t.after_block ? nlohmann::json(*t.after_block) : nlohmann::json()},
                           {"length_ns", t.length.count()}});
  j["timer_order"] = m.timer_order;
  j["held_since_ns"] = m.held_since ? nlohmann::json(to_ns(*m.held_since)) : nlohmann::json();
  j["away_heard"] = m.away_heard;
  j["away_deferred"] = m.away_deferred;
  j["bml_count"] = m.bml_count;
  j["now_ns"] = to_ns(m.now);
  std::ostringstream random;
  random << m.rng;  // the generator's whole state: the same <random> choices after a restart
  j["random"] = random.str();
  return j;
}

EngineMemory restore_memory(const nlohmann::json& j, const Script& script, const EngineMemory& fresh) {
  if (!j.is_object()) fail("not a JSON object");
  if (j.value("format", std::string()) != kFormat)
    fail("format '" + j.value("format", std::string()) + "', expected '" + kFormat + "'");
  if (j.value("script", nlohmann::json()) != script_json(script))
    fail("saved for script " + j.value("script", nlohmann::json()).dump() + ", this one is " + script_json(script).dump());
  EngineMemory m;
  try {
    m.state = j.at("state").get<std::string>();
    if (m.state != script.initial_state && !script.find_state(m.state)) fail("state '" + m.state + "' is not in the script");
    m.vars = j.at("variables").get<std::map<std::string, std::string>>();
    for (const auto& [name, value] : fresh.vars) {
      if (m.vars.count(name)) continue;
      if (is_later_builtin_variable(name)) m.vars[name] = value;
      else fail("variable '" + name + "' is missing");
    }
    m.that = j.at("that").get<std::vector<std::string>>();
    const auto& users = j.at("users");
    m.left_present = users.at("left").at("present").get<bool>();
    m.left_away = users.at("left").at("away").get<bool>();
    m.right_present = users.at("right").at("present").get<bool>();
    m.right_away = users.at("right").at("away").get<bool>();
    for (const auto& s : j.at("queue")) m.queue.push_back(spoken_of(s));
    if (!j.at("interrupted").is_null()) m.interrupted = spoken_of(j.at("interrupted"));
    m.last_text = j.at("last_text").get<std::string>();
    for (const auto& t : j.at("timers")) {
      PendingTimer timer;
      timer.name = t.at("name").get<std::string>();
      timer.due = from_ns(t.at("due_ns").get<std::int64_t>());
      timer.order = t.at("order").get<std::uint64_t>();
      if (!t.at("after_block").is_null()) timer.after_block = t.at("after_block").get<std::string>();
      timer.length = Duration(t.at("length_ns").get<std::int64_t>());
      m.timers.push_back(std::move(timer));
    }
    m.timer_order = j.at("timer_order").get<std::uint64_t>();
    if (!j.at("held_since_ns").is_null()) m.held_since = from_ns(j.at("held_since_ns").get<std::int64_t>());
    m.away_heard = j.at("away_heard").get<std::set<std::string>>();
    // Saved before looks away waited for her to finish: none waiting.
    m.away_deferred = j.value("away_deferred", std::set<std::string>{});
    m.bml_count = j.at("bml_count").get<int>();
    m.now = from_ns(j.at("now_ns").get<std::int64_t>());
    std::istringstream random(j.at("random").get<std::string>());
    random >> m.rng;
    if (random.fail()) fail("'random' is not a generator state");
  } catch (const nlohmann::json::exception& e) {
    fail(e.what());
  }
  return m;
}

}  // namespace dubravka::dialogue
