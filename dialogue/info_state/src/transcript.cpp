#include "dubravka/dialogue/transcript.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

const char* priority_name(BmlPriority p) {
  switch (p) {
    case BmlPriority::Interrupt: return "interrupt";
    case BmlPriority::Merge: return "merge";
    case BmlPriority::Normal: return "normal";
  }
  return "normal";
}

void require_area(const std::string& area, const std::string& command) {
  if (area != "left" && area != "right") {
    throw std::invalid_argument(":" + command + " needs an area: left or right");
  }
}

}  // namespace

std::string format_output(const Output& o, TimePoint start) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%.3f]", to_seconds(o.time - start));
  return std::string(stamp) + " " + o.utterance.state + " -> " + o.utterance.addressee + " (" +
         priority_name(o.bml.priority) + ") " + o.utterance.bml_id + ": " + o.utterance.text;
}

ChatInput parse_chat_line(const std::string& line, TimePoint now) {
  auto words = split_words(line);
  if (words.empty()) throw std::invalid_argument("empty line");
  InputEvent e;
  e.time = now;
  if (words[0][0] != ':') {
    auto colon = line.find(':');
    auto who = colon == std::string::npos ? "" : squeeze_spaces(line.substr(0, colon));
    if (who != "left" && who != "right") {
      throw std::invalid_argument("say who speaks: 'left: how long are the walls' or 'right: ...'");
    }
    e.kind = EventKind::Speech;
    e.area = who;
    e.text = squeeze_spaces(line.substr(colon + 1));
    if (e.text.empty()) throw std::invalid_argument("nothing said after '" + who + ":'");
    return e;
  }
  auto command = words[0].substr(1);
  auto arg = [&](std::size_t i) { return i < words.size() ? words[i] : std::string(); };
  if (command == "wait") {
    ChatCommand c{"wait", 0};
    try {
      c.seconds = std::stod(arg(1));
    } catch (const std::exception&) {
      c.seconds = -1;
    }
    if (!(c.seconds >= 0 && c.seconds < 1e6)) throw std::invalid_argument(":wait needs seconds, e.g. ':wait 5'");
    return c;
  }
  if (command == "state" || command == "vars" || command == "grammar" || command == "help" || command == "quit") {
    return ChatCommand{command, 0};
  }
  if (command == "arrive" || command == "leave" || command == "unrecognized") {
    require_area(arg(1), command);
    e.kind = command == "arrive" ? EventKind::Arrive : command == "leave" ? EventKind::Leave : EventKind::Unrecognized;
    e.area = arg(1);
    return e;
  }
  if (command == "attention") {
    require_area(arg(1), command);
    if (arg(2) != "away" && arg(2) != "toward") throw std::invalid_argument(":attention left|right away|toward");
    e.kind = EventKind::Attention;
    e.area = arg(1);
    e.value = arg(2);
    return e;
  }
  if (command == "collision" || command == "observer" || command == "done") {
    e.kind = command == "collision" ? EventKind::Collision : command == "observer" ? EventKind::Observer : EventKind::Finished;
    e.value = command == "done" ? arg(1) : "";
    return e;
  }
  throw std::invalid_argument("unknown command '" + words[0] + "' (try :help)");
}

EventRun run_events(Engine& engine, VirtualClock& clock, std::istream& jsonl, const std::string& name,
                    TimePoint start, Duration tail) {
  EventRun run;
  std::string line;
  int number = 0;
  TimePoint last = start;
  while (std::getline(jsonl, line)) {
    ++number;
    if (squeeze_spaces(line).empty() || squeeze_spaces(line)[0] == '#') continue;
    InputEvent e;
    try {
      e = event_from_json(nlohmann::json::parse(line), start);
    } catch (const std::exception& ex) {
      run.problems.push_back(Diagnostic{name, number, 0, ex.what()});
      continue;
    }
    if (e.time < last) {
      run.problems.push_back(Diagnostic{name, number, 0, "events must be in time order"});
      continue;
    }
    last = e.time;
    clock.set(e.time);
    for (auto& o : engine.handle(e)) run.outputs.push_back(std::move(o));
  }
  clock.set(last + tail);
  for (auto& o : engine.poll()) run.outputs.push_back(std::move(o));
  return run;
}

}  // namespace dubravka::dialogue
