// `dubravka chat FILE [--events FILE.jsonl]`: runs a dialogue script on a virtual clock. Interactive,
// an author types what visitors say and do; with --events it reads the same as JSON lines.
#include <unistd.h>

#include <fstream>
#include <iostream>

#include "dubravka/app/commands.hpp"
#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/transcript.hpp"

namespace dubravka::app {
namespace {

struct ChatArgs {
  std::string script;
  std::string events;
  bool bml = false;
  unsigned seed = 1;
  double tail = 0;
};

constexpr const char* kHelp =
    "  left: TEXT | right: TEXT     a visitor says TEXT\n"
    "  :arrive left|right           a visitor steps into an area\n"
    "  :leave left|right            the visitor leaves\n"
    "  :attention left|right away|toward\n"
    "  :unrecognized left|right     speech heard but not understood\n"
    "  :collision                   both spoke at once\n"
    "  :observer                    someone watches from outside the areas\n"
    "  :done [BMLID]                the agent finished speaking\n"
    "  :wait SECONDS                let time pass (timers fire)\n"
    "  :state  :vars  :grammar  :help  :quit\n";

void print(const std::vector<dialogue::Output>& outputs, TimePoint start, bool bml) {
  for (const auto& o : outputs) {
    std::cout << dialogue::format_output(o, start) << "\n";
    if (bml) std::cout << "    " << o.bml.xml << "\n";
  }
  std::cout.flush();
}

int interactive(dialogue::Engine& engine, VirtualClock& clock, TimePoint start, bool bml) {
  bool tty = isatty(STDIN_FILENO) != 0;
  if (tty) std::cout << "Type :help for the commands.\n";
  std::string line;
  while (true) {
    if (tty) std::cout << "[" << engine.state() << "] > " << std::flush;
    if (!std::getline(std::cin, line)) break;
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    dialogue::ChatInput input;
    try {
      input = dialogue::parse_chat_line(line, clock.now());
    } catch (const std::invalid_argument& e) {
      std::cout << "? " << e.what() << "\n";
      continue;
    }
    if (auto* event = std::get_if<dialogue::InputEvent>(&input)) {
      print(engine.handle(*event), start, bml);
      continue;
    }
    auto& cmd = std::get<dialogue::ChatCommand>(input);
    if (cmd.name == "quit") break;
    if (cmd.name == "help") std::cout << kHelp;
    if (cmd.name == "state") std::cout << engine.state() << "\n";
    if (cmd.name == "vars") {
      for (auto& [k, v] : engine.variables()) std::cout << "  " << k << " = " << v << "\n";
    }
    if (cmd.name == "grammar") std::cout << engine.grammar().jsgf;
    if (cmd.name == "wait") {
      clock.advance(from_seconds(cmd.seconds));
      print(engine.poll(), start, bml);
    }
  }
  for (auto& w : engine.warnings()) std::cerr << "warning: " << w << "\n";
  return 0;
}

int run_chat(const ChatArgs& args) {
  auto load = dialogue::load_script(args.script);
  for (const auto& p : load.problems) std::cerr << p.to_string() << "\n";
  if (!load.usable()) {
    std::cerr << "dubravka chat: the script has errors; fix them first (dubravka check " << args.script << ")\n";
    return 2;
  }
  TimePoint start{};
  VirtualClock clock(start);
  dialogue::EngineOptions options;
  options.seed = args.seed;
  dialogue::Engine engine(load.script, clock, options);
  if (args.events.empty()) return interactive(engine, clock, start, args.bml);

  std::ifstream in(args.events);
  if (!in) {
    std::cerr << "dubravka chat: cannot open " << args.events << "\n";
    return 2;
  }
  auto run = dialogue::run_events(engine, clock, in, args.events, start, from_seconds(args.tail));
  print(run.outputs, start, args.bml);
  for (auto& d : run.problems) std::cerr << d.to_string() << "\n";
  for (auto& w : engine.warnings()) std::cerr << "warning: " << w << "\n";
  return run.problems.empty() ? 0 : 1;
}

}  // namespace

void add_chat_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<ChatArgs>();
  auto* cmd = root.add_subcommand("chat", "Talk to a dialogue script in the terminal, or run an events file");
  cmd->add_option("file", args->script, "The script, e.g. scripts/dubrovnik.aiml")->required();
  cmd->add_option("--events", args->events, "JSON lines of events to run instead of reading the terminal");
  cmd->add_flag("--bml", args->bml, "Print each BML block under its utterance");
  cmd->add_option("--seed", args->seed, "Seed for <random>")->capture_default_str();
  cmd->add_option("--tail", args->tail, "With --events: seconds to run on after the last event, for timers")
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run_chat(*args); });
}

}  // namespace dubravka::app
