// `dubravka component NAME --bus mqtt://host:port/kiosk`: one part of a kiosk as its own process on
// the kiosk's MQTT bus. For now `log`: what crosses the broker for this kiosk, into an event log
// (on a machine other than the kiosk's, or beside it), until Ctrl-C, --seconds or --idle.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "bus_option.hpp"
#include "dubravka/app/commands.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka::app {

namespace {

struct ComponentArgs {
  std::string name;
  std::string bus;
  std::string log;
  double seconds = 0;  // stop after this long (0: no limit)
  double idle = 0;     // stop once nothing arrived for this long after the first message (0: never)
};

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int run_log_component(const ComponentArgs& args) {
  if (args.log.empty()) {
    std::cerr << "dubravka component log: --log FILE is required\n";
    return 2;
  }
  std::unique_ptr<Bus> bus;
  try {
    bus = make_bus(args.bus, false);
  } catch (const std::exception& e) {
    std::cerr << "dubravka component log: --bus: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<EventLogWriter> log;
  try {
    log = std::make_unique<EventLogWriter>(args.log);
  } catch (const InputError& e) {
    std::cerr << "dubravka component log: " << e.diagnostics().front().to_string() << "\n";
    return 2;
  }
  SystemClock clock;
  std::atomic<std::int64_t> last_ns{0};
  SubscribeOptions options;
  options.name = "component log activity";
  options.delivery = Delivery::Inline;
  auto activity = bus->subscribe("*", [&](const Message&) { last_ns = to_ns(clock.now()); }, options);
  log->attach(*bus);
  take_retained(*bus);
  std::cerr << "dubravka component log: recording into " << args.log << "\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const TimePoint start = clock.now();
  while (!g_stop) {
    clock.sleep_until(clock.now() + std::chrono::milliseconds(50));
    const TimePoint now = clock.now();
    if (args.seconds > 0 && now - start >= from_seconds(args.seconds)) break;
    const std::int64_t last = last_ns.load();
    if (args.idle > 0 && last != 0 && now - from_ns(last) >= from_seconds(args.idle)) break;
  }
  bus->shutdown();
  log->close();
  print_bus_transport(*bus, std::cerr);
  std::cerr << "dubravka component log: " << log->written() << " messages in " << args.log << "\n";
  return 0;
}

}  // namespace

void add_component_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<ComponentArgs>();
  CLI::App* cmd = root.add_subcommand("component", "Run one part of a kiosk as its own process on the kiosk's MQTT bus");
  cmd->add_option("name", args->name, "Which part: log (the kiosk's traffic into an event log)")
      ->required()
      ->check(CLI::IsMember({"log"}));
  cmd->add_option("--bus", args->bus, kBusOptionHelp)->required();
  cmd->add_option("--log", args->log, "log: the event log to write (JSON lines, docs/recording-format.md)");
  cmd->add_option("--seconds", args->seconds, "Stop after this many seconds (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", args->idle, "Stop once nothing arrived for this many seconds after the first message")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &exit_code] { exit_code = run_log_component(*args); });
}

}  // namespace dubravka::app
