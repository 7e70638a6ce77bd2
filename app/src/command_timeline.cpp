// `dubravka timeline EVENTS.jsonl --out page.html`: the session timeline from an event log (what
// `replay --log` or `run --log` wrote), with the verdicts of an expected.json when one is given.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/kiosk/session_check.hpp"
#include "dubravka/kiosk/timeline.hpp"

namespace dubravka::app {
namespace {

struct TimelineArgs {
  std::string events, expected, session, out, title;
};

int run_timeline(const TimelineArgs& args) {
  std::vector<Diagnostic> problems;
  std::vector<Message> messages;
  try {
    messages = read_event_log(args.events, MessageRegistry::with_core_types(), &problems);
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  }
  for (const auto& d : problems) std::cerr << d.to_string() << "\n";
  // Times count from the session's start when the session is named, else from the log's first message.
  std::optional<Session> session;
  if (!args.session.empty()) {
    try {
      SessionLoadOptions quick;
      quick.decode_all_frames = false;
      session = load_session(args.session, quick);
    } catch (const InputError& e) {
      std::cerr << "dubravka timeline: cannot use the session:\n";
      for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
      return 2;
    }
  }
  TimePoint start = session ? session->start : TimePoint::max();
  TimePoint last = TimePoint::min();
  for (const Message& m : messages) {
    if (!session) start = std::min(start, m.origin);
    last = std::max(last, m.origin);
  }
  if (messages.empty()) start = last = session ? session->start : TimePoint{};
  const double span = std::max(1.0, to_seconds(last - start));
  const double duration = session ? to_seconds(session->duration) : span;
  std::optional<SessionExpectations> expected;
  if (!args.expected.empty()) {
    std::ifstream in(args.expected);
    if (!in) {
      std::cerr << "dubravka timeline: cannot read " << args.expected << "\n";
      return 2;
    }
    std::stringstream text;
    text << in.rdbuf();
    try {
      expected = parse_expectations(text.str(), args.expected, from_seconds(duration));
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
      return 2;
    }
  } else if (session && session->expected) {
    expected = session->expected;
  }
  // The logged traffic goes through a bus again, to the same collectors a replay attaches.
  LocalBus bus;
  std::unique_ptr<kiosk::SessionCheck> check;
  if (expected) check = std::make_unique<kiosk::SessionCheck>(bus, start);
  kiosk::TimelineRecorder timeline(bus, start);
  for (Message& m : messages) bus.publish(std::move(m));
  bus.shutdown();
  kiosk::TimelinePage page;
  page.title = !args.title.empty() ? args.title : session ? session->name : std::filesystem::path(args.events).stem().string();
  page.duration_s = duration;
  if (check) page.results = check->check(*expected);
  std::string error;
  if (!timeline.write(args.out, page, &error)) {
    std::cerr << "dubravka timeline: " << error << "\n";
    return 1;
  }
  int met = 0;
  for (const auto& r : page.results) met += r.met ? 1 : 0;
  std::cout << "timeline: " << args.out << " (" << duration << " s";
  if (expected) std::cout << ", " << met << " of " << page.results.size() << " expectations met";
  std::cout << ")\n";
  return 0;
}

}  // namespace

void add_timeline_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<TimelineArgs>();
  CLI::App* cmd = root.add_subcommand("timeline", "Draw a session timeline (one HTML page) from an event log");
  cmd->add_option("events", args->events, "Event log (JSON lines, from replay --log or run --log)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "The HTML page to write")->required();
  cmd->add_option("--expected", args->expected, "expected.json whose verdicts the page shows")->check(CLI::ExistingFile);
  cmd->add_option("--session", args->session, "The session folder: its start time, length and expected.json");
  cmd->add_option("--title", args->title, "Page title (default: the session's or the log's name)");
  cmd->callback([args, &exit_code] { exit_code = run_timeline(*args); });
}

}  // namespace dubravka::app
