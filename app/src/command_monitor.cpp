// `dubravka monitor --bus mqtt://host:port[/kiosk]`: each kiosk's health and current users on one broker,
// from the retained messages, redrawn every few seconds in the terminal (docs/mqtt.md).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/mqtt/monitor.hpp"
#include "monitor_frame.hpp"

namespace dubravka::app {

namespace {

struct MonitorArgs {
  std::string bus;
  double interval = 2;
  double seconds = 0;
  bool once = false;
  bool frame = false;
  FrameRequestArgs frame_args;
};

std::atomic<bool> g_monitor_stop{false};
void on_monitor_signal(int) { g_monitor_stop = true; }

int run_monitor(const MonitorArgs& args) {
  // Without a kiosk name: every kiosk on the broker.
  std::string url = args.bus;
  const auto scheme = url.find("://");
  const bool all = scheme != std::string::npos && url.find('/', scheme + 3) == std::string::npos;
  mqtt::MqttBusOptions options;
  try {
    options = mqtt::parse_bus_url(all ? url + "/all" : url);
    if (all) options.kiosk.clear();
  } catch (const std::exception& e) {
    std::cerr << "dubravka monitor: --bus: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<mqtt::MqttMonitor> monitor;
  try {
    monitor = std::make_unique<mqtt::MqttMonitor>(options);
  } catch (const std::exception& e) {
    std::cerr << "dubravka monitor: --bus: " << e.what() << "\n";
    return 2;
  }
  monitor->wait_synced(std::chrono::seconds(5));
  SystemClock clock;
  std::signal(SIGINT, on_monitor_signal);
  std::signal(SIGTERM, on_monitor_signal);
  const bool tty = ::isatty(1) != 0;
  const TimePoint start = clock.now();
  for (TimePoint next = start;; next += from_seconds(args.interval)) {
    const auto kiosks = monitor->kiosks();
    if (tty && !args.once) std::cout << "\x1b[H\x1b[2J";  // redraw in place
    std::cout << "dubravka monitor: " << options.host << ":" << options.port << ", " << kiosks.size() << " kiosk(s)\n"
              << mqtt::monitor_text(kiosks, to_ns(clock.now())) << std::flush;
    if (args.once || g_monitor_stop) break;
    if (args.seconds > 0 && clock.now() - start >= from_seconds(args.seconds)) break;
    while (!g_monitor_stop && clock.now() < next + from_seconds(args.interval))
      clock.sleep_until(std::min(next + from_seconds(args.interval), clock.now() + std::chrono::milliseconds(100)));
    if (g_monitor_stop) break;
    if (!tty) std::cout << "\n";
  }
  return 0;
}

}  // namespace

void add_monitor_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<MonitorArgs>();
  CLI::App* cmd = root.add_subcommand("monitor", "Each kiosk's health and current users on an MQTT broker, refreshed in the terminal");
  cmd->add_option("--bus", args->bus, "mqtt://[user@]host[:port] (every kiosk) or mqtt://host:port/kiosk (one)")->required();
  cmd->add_option("--interval", args->interval, "Seconds between refreshes")->check(CLI::Range(0.2, 3600.0))->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Stop after this many seconds (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--once", args->once, "Print what the broker holds now and exit");
  FrameRequestArgs& f = args->frame_args;
  cmd->add_option("--frame", f.camera, "Ask the kiosk of --bus for its camera's newest frame (a camera id; empty: the first) "
                  "and write it to --out as a JPEG, then exit")->expected(0, 1)->trigger_on_parse();
  cmd->add_option("--out", f.out, "--frame: the JPEG to write");
  cmd->add_option("--quality", f.quality, "--frame: JPEG quality")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--width", f.max_width, "--frame: scaled down to at most this width (0: as the camera delivers it)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--wait", f.wait_s, "--frame: seconds to wait for the answer")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->callback([args, cmd, &exit_code] {
    if (cmd->count("--frame") > 0) {
      args->frame_args.bus = args->bus;
      exit_code = request_frame(args->frame_args);
      return;
    }
    exit_code = run_monitor(*args);
  });
}

}  // namespace dubravka::app
