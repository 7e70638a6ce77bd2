// `dubravka component NAME --bus mqtt://host:port/kiosk`: one part of a kiosk as its own process on
// the kiosk's MQTT bus. `log`: what crosses the broker for this kiosk, into an event log (on a machine
// other than the kiosk's, or beside it), until Ctrl-C, --seconds or --idle. inputs, perception, asr,
// dialogue, realizer: the kiosk's stages (split_component.hpp). render: her poses and voice into a
// video (split_render.cpp).
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "bus_option.hpp"
#include "dubravka/app/commands.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/time.hpp"
#include "split_component.hpp"

namespace dubravka::app {

std::atomic<bool> g_component_stop{false};

namespace {

struct ComponentArgs {
  std::string name;
  std::string bus;
  std::string log;
  double seconds = 0;  // stop after this long (0: no limit)
  double idle = 0;     // stop once nothing arrived for this long after the first message (0: never)
  ComponentOptions stage;
};


std::atomic<bool>& g_stop = g_component_stop;
void on_signal(int) { g_component_stop = true; }

int run_component(ComponentArgs& args) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  args.stage.name = args.name;
  args.stage.bus = args.bus;
  args.stage.seconds = args.seconds;
  if (args.name == "render") return run_render_component(args.stage);
  if (args.name == "dialogue" || args.name == "realizer") return run_stage_component(args.stage);
  return run_input_component(args.stage);
}

int run_log_component(const ComponentArgs& args) {
  if (args.log.empty()) {
    std::cerr << "dubravka component log: --log FILE is required\n";
    return 2;
  }
  std::unique_ptr<Bus> bus = make_bus_or_say(args.bus, false, "dubravka component log");
  if (!bus) return 2;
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
  cmd->add_option("name", args->name,
                  "Which part: log (the kiosk's traffic into an event log); inputs (perception and ASR of a "
                  "session's cameras and microphones), perception, asr, dialogue, realizer, render (her poses and voice into a video) (docs/mqtt.md)")
      ->required()
      ->check(CLI::IsMember({"log", "inputs", "perception", "asr", "dialogue", "realizer", "render"}));
  cmd->add_option("--bus", args->bus, kBusOptionHelp)->required();
  cmd->add_option("--log", args->log, "log: the event log to write (JSON lines, docs/recording-format.md)");
  cmd->add_option("--seconds", args->seconds, "Stop after this many seconds (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", args->idle, "Stop once nothing arrived for this many seconds after the first message")
      ->check(CLI::NonNegativeNumber);
  ComponentOptions& st = args->stage;
  cmd->add_option("--session", st.session, "inputs, perception, asr: the recorded session to read");
  cmd->add_flag("--lockstep", st.lockstep,
                "inputs: after each step wait for the dialogue to settle it (a replay that decides as one process does)");
  cmd->add_option("--speed", st.speed, "inputs: 0 as fast as the others follow, 1 real time")->check(CLI::NonNegativeNumber);
  cmd->add_option("--block-ms", st.block_ms, "inputs: audio block length in milliseconds")->check(CLI::Range(1, 1000));
  cmd->add_flag("--no-faces", st.no_faces, "perception: motion only");
  cmd->add_option("--script", st.script, "dialogue: the script (default scripts/dubrovnik.aiml)");
  cmd->add_option("--voice", st.voice, "realizer: espeak-ng voice")->capture_default_str();
  cmd->add_option("--timing", st.timing, "realizer: speech timing")->capture_default_str();
  cmd->add_option("--await", st.await, "inputs: also wait for this component's ready before the first step (e.g. render)")
      ->check(CLI::IsMember({"render"}));
  cmd->add_option("--out", st.out, "render: the mp4 to write, her voice as its sound track (the voice also beside it as .wav)");
  cmd->add_option("--size", st.view.size, "render: video size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--fps", st.view.fps, "render: video frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_option("--quality", st.view.quality, "render: drawing quality: fast, full or auto")
      ->check(CLI::IsMember({"auto", "full", "fast"}))->capture_default_str();
  cmd->add_option("--framing", st.view.framing, "render: camera preset: full, upper or face")
      ->check(CLI::IsMember({"full", "upper", "face"}))->capture_default_str();
  cmd->add_option("--camera", st.cameras, "inputs, perception live: a camera (repeatable; as `dubravka run --camera`)");
  cmd->add_option("--mic", st.mics, "inputs, asr live: a microphone AREA=DEVICE (repeatable; as `dubravka run --mic`)");
  cmd->add_option("--areas", st.areas, "inputs, perception live: the first camera's user areas");
  cmd->add_option("--config", st.config, "inputs live: the cameras and microphones of this kiosk configuration");
  cmd->add_option("--health-interval", st.health_interval_s, "inputs live: seconds between kiosk.health reports (default: the configuration's, 5)")
      ->check(CLI::Range(0.5, 3600.0));
  cmd->add_flag("--live", st.live, "dialogue, realizer, render: a live kiosk's (the wall clock; no recorded session)");
  cmd->add_flag("--no-audio", st.no_audio, "realizer live: do not play her voice");
  cmd->add_option("--audio-device", st.audio_device, "realizer live: the loudspeaker (PortAudio name or index)");
  cmd->add_flag("--window", st.window, "render live: draw her in a window instead of --out");
  cmd->add_flag("--fullscreen", st.fullscreen, "render live: the window full screen");
  cmd->add_option("--wait", st.wait_s, "Seconds to wait for the other components (start, each step)")->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] { exit_code = args->name == "log" ? run_log_component(*args) : run_component(*args); });
}

}  // namespace dubravka::app
