#include "dubravka/dialogue/input_event.hpp"

#include <cmath>
#include <stdexcept>

namespace dubravka::dialogue {
namespace {

struct KindName {
  EventKind kind;
  std::string_view name;
};
constexpr KindName kNames[] = {
    {EventKind::Speech, "speech"},       {EventKind::Unrecognized, "unrecognized"},
    {EventKind::Collision, "collision"}, {EventKind::Arrive, "arrive"},
    {EventKind::Leave, "leave"},         {EventKind::Attention, "attention"},
    {EventKind::Observer, "observer"},   {EventKind::Timer, "timer"},
    {EventKind::Finished, "finished"},
};

std::string string_field(const nlohmann::json& j, const char* name) {
  if (!j.contains(name)) return {};
  if (!j[name].is_string()) throw std::invalid_argument(std::string("\"") + name + "\" must be a string");
  return j[name].get<std::string>();
}

}  // namespace

std::string_view to_string(EventKind kind) {
  for (auto& k : kNames) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

std::optional<EventKind> event_kind_from(std::string_view name) {
  for (auto& k : kNames) {
    if (k.name == name) return k.kind;
  }
  return std::nullopt;
}

InputEvent event_from_json(const nlohmann::json& j, TimePoint start) {
  if (!j.is_object()) throw std::invalid_argument("an event must be a JSON object");
  InputEvent e;
  auto kind = event_kind_from(string_field(j, "event"));
  if (!kind) throw std::invalid_argument("\"event\" must be one of speech, unrecognized, collision, arrive, leave, attention, observer, finished");
  e.kind = *kind;
  if (e.kind == EventKind::Timer) throw std::invalid_argument("timer events come from the script's own timers");
  double t = 0;
  if (j.contains("t")) {
    if (!j["t"].is_number()) throw std::invalid_argument("\"t\" must be a number of seconds");
    t = j["t"].get<double>();
    if (!std::isfinite(t) || t < 0 || t > 1e6) throw std::invalid_argument("\"t\" must be between 0 and 1e6 seconds");
  }
  e.time = start + from_seconds(t);
  e.area = string_field(j, "area");
  e.text = string_field(j, "text");
  e.value = string_field(j, "value");
  bool needs_area = e.kind == EventKind::Speech || e.kind == EventKind::Unrecognized || e.kind == EventKind::Arrive ||
                    e.kind == EventKind::Leave || e.kind == EventKind::Attention;
  if (needs_area && e.area != "left" && e.area != "right") {
    throw std::invalid_argument("\"area\" must be \"left\" or \"right\" for a " + std::string(to_string(e.kind)) + " event");
  }
  if (e.kind == EventKind::Attention && e.value != "away" && e.value != "toward") {
    throw std::invalid_argument("\"value\" must be \"away\" or \"toward\" for an attention event");
  }
  return e;
}

}  // namespace dubravka::dialogue
