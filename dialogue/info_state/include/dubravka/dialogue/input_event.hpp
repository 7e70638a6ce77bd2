#pragma once
// What the engine reacts to. Perception and ASR messages are translated into these by an adapter, so
// the engine does not depend on their payload types.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "dubravka/core/time.hpp"

namespace dubravka::dialogue {

enum class EventKind {
  Speech,        // recognized speech: `text` holds the words, `area` the speaker
  Unrecognized,  // speech was heard in `area` but not understood
  Collision,     // both visitors spoke at once
  Arrive,        // a visitor stepped into `area`
  Leave,         // the visitor in `area` left
  Attention,     // the visitor in `area` looks away (`value` "away") or back ("toward")
  Observer,      // someone is watching from outside the user areas
  Timer,         // a script timer named `value` expired (made by the engine itself)
  Finished,      // the agent finished the utterance whose BML block id is `value` (empty: the current one)
};

struct InputEvent {
  EventKind kind = EventKind::Speech;
  std::string area;   // "left", "right" or "" when it concerns nobody in particular
  std::string text;   // Speech only
  // Speech: the recognizer's other readings of the utterance, best first; the engine takes the first
  // it understands when it does not understand `text` (SpeechRecognized::alternatives).
  std::vector<std::string> alternatives;
  std::string value;  // Attention: "away"/"toward"; Timer: timer name; Finished: BML id
  TimePoint time{};  // when it happened, on the engine's clock (script timers start from it)
};

std::string_view to_string(EventKind kind);
std::optional<EventKind> event_kind_from(std::string_view name);

// One line of an events file: {"t": 1.5, "event": "speech", "area": "left", "text": "..."}.
// `t` is seconds from `start`. Throws std::invalid_argument naming the problem.
InputEvent event_from_json(const nlohmann::json& j, TimePoint start);

}  // namespace dubravka::dialogue
