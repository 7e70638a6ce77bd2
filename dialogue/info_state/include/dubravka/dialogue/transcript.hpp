#pragma once
// Running events through an engine and writing what it said, for `dubravka chat` and the tests.
#include <istream>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "dubravka/core/clock.hpp"
#include "dubravka/dialogue/engine.hpp"

namespace dubravka::dialogue {

// One line of the transcript: "[12.500] Tour -> left (interrupt) bml4: text".
std::string format_output(const Output& output, TimePoint start);

// A chat command that is not an event.
struct ChatCommand {
  std::string name;  // "wait", "state", "vars", "grammar", "help", "quit"
  double seconds = 0;  // wait
};
using ChatInput = std::variant<InputEvent, ChatCommand>;

// Parses what an author types in `dubravka chat`: "left: how long are the walls", ":arrive right",
// ":attention left away". Throws std::invalid_argument with a hint on a bad line.
ChatInput parse_chat_line(const std::string& line, TimePoint now);

struct EventRun {
  std::vector<Output> outputs;
  std::vector<Diagnostic> problems;  // bad lines (skipped)
};

// Runs an events file (JSON lines, see input_event.hpp): sets the clock to each event's time, fires the
// timers due by then, handles the event. Timers due after the last event fire too, up to `tail`.
EventRun run_events(Engine& engine, VirtualClock& clock, std::istream& jsonl, const std::string& name,
                    TimePoint start, Duration tail = std::chrono::seconds(0));

}  // namespace dubravka::dialogue
