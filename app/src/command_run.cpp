// `dubravka run`: the kiosk. With cameras (given, or any /dev/video* found) it runs live: cameras and
// microphones -> perception and ASR -> dialogue -> realizer -> loudspeaker, until Ctrl-C or --seconds.
// Without a camera it replays a recorded session through the same pipeline (the bundled one by
// default), so the kiosk can be seen working on any machine. With a display Dubravka is drawn in a
// window; without one a replay is drawn into build/kiosk.mp4 with her voice.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "dubravka/app/commands.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/perception/user_areas.hpp"
#include "bus_option.hpp"
#include "live_devices.hpp"
#include "replay.hpp"
#include "run_args.hpp"
#include "split_live_run.hpp"

namespace dubravka::app {

namespace {

// build/kiosk-events.jsonl -> build/kiosk-timeline.html (any other log: kiosk-timeline.html beside it).
std::string timeline_beside(const std::string& log) {
  const std::filesystem::path p(log);
  std::string name = p.filename().string();
  const std::string suffix = "-events.jsonl";
  name = name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0
             ? name.substr(0, name.size() - suffix.size()) + "-timeline.html"
             : "kiosk-timeline.html";
  return (p.parent_path() / name).string();
}

std::vector<std::filesystem::path> video_devices() {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec))
    if (entry.path().filename().string().rfind("video", 0) == 0) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

// The command-line options as a configuration (the one path a kiosk is set up by). False and `error`
// for a bad option.
bool config_from_args(const RunArgs& args, const std::vector<std::string>& camera_specs, kiosk::KioskConfig& config, std::string& error) {
  if (!devices_from_args({camera_specs, args.mics, args.areas}, config, error)) return false;
  if (!args.replay.view.monitor.empty() && !kiosk::valid_monitor(args.replay.view.monitor)) {
    error = "--monitor '" + args.replay.view.monitor + "': must be primary, a number from 1 (1: the primary) or a part of the monitor's name";
    return false;
  }
  config.loudspeaker = !args.no_audio;
  config.loudspeaker_device = args.audio_device;
  config.screen = args.headless ? "none" : args.replay.fullscreen ? "fullscreen" : "window";
  config.size = args.replay.view.size;
  config.inset = args.replay.view.inset;
  config.health_overlay = args.replay.view.health_overlay;
  if (!args.replay.view.monitor.empty()) config.monitor = args.replay.view.monitor;
  config.voice = args.replay.voice;
  config.health_interval_s = args.health_interval;
  config.script = args.replay.script.empty() ? project_dir() / "scripts/dubrovnik.aiml" : std::filesystem::path(args.replay.script);
  return true;
}

}  // namespace

bool window_wanted(const RunArgs& args) {
  if (args.replay.window) return true;
  if (args.headless || !args.replay.video_out.empty()) return false;
  static const bool display = kiosk::display_available();  // opens a hidden window once
  return display;
}

namespace {

// --split with devices: the components as processes, each the part it is in `run_live`.
int split_live_kiosk(const RunArgs& args, const kiosk::KioskConfig& config, std::vector<std::string> devices) {
  LiveSplitArgs split;
  split.bus = args.replay.bus;
  split.devices = std::move(devices);
  split.script = config.script.string();
  split.voice = config.voice;
  split.no_audio = !config.loudspeaker;
  split.audio_device = config.loudspeaker_device;
  split.seconds = args.seconds;
  split.log = args.replay.log;
  split.health_interval = config.health_interval_s;  // --health-interval, or the configuration's
  split.window = config.screen != "none" && window_wanted(args);
  split.fullscreen = config.screen == "fullscreen";
  split.view = args.replay.view;
  split.video_out = args.replay.video_out.empty() ? (project_dir() / "build/kiosk.mp4").string() : args.replay.video_out;
  const int status = run_live_split(split);
  if (!split.window && std::filesystem::exists(split.video_out)) std::cout << "Dubravka seen and heard: " << split.video_out << std::endl;
  return status;
}

int run_with_config(const RunArgs& args) {
  if (!args.cameras.empty() || !args.mics.empty() || !args.replay.session.empty()) {
    std::cerr << "dubravka run: --config names the cameras and microphones; leave out --camera, --mic and --session\n";
    return 2;
  }
  kiosk::KioskConfig config;
  try {
    config = kiosk::load_kiosk_config(args.config);
  } catch (const InputError& e) {
    std::cerr << "dubravka run: the configuration cannot be used:\n";
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  }
  if (args.check_config) {
    std::cout << kiosk::describe(config);
    const auto problems = kiosk::check_machine(config);
    for (const auto& p : problems) std::cout << "warning: " << p << "\n";
    std::cout << (problems.empty() ? "configuration ok\n" : "configuration ok; " + std::to_string(problems.size()) + " warning(s) about this machine\n");
    return 0;
  }
  if (args.replay.split) return split_live_kiosk(args, config, {"--config", args.config});
  return run_live(args, config);
}

int run_kiosk(const RunArgs& args) {
  if (!args.config.empty()) return run_with_config(args);
  std::vector<std::string> cameras = args.cameras;
  if (cameras.empty() && args.replay.session.empty())
    for (const auto& d : video_devices()) {
      cameras.push_back(d.string());
      if (cameras.size() == 2) break;  // the kiosk has two cameras at most
    }
  if ((!cameras.empty() && args.replay.session.empty()) || args.check_config) {
    kiosk::KioskConfig config;
    std::string error;
    if (!config_from_args(args, cameras, config, error)) {
      std::cerr << "dubravka run: " << error << "\n";
      return 2;
    }
    if (args.check_config) {
      std::cout << (cameras.empty() ? "no camera: the bundled session would be replayed\n" : kiosk::describe(config));
      return 0;
    }
    if (args.replay.split) {
      std::vector<std::string> devices;
      for (const auto& c : cameras) devices.insert(devices.end(), {"--camera", c});
      for (const auto& m : args.mics) devices.insert(devices.end(), {"--mic", m});
      if (!args.areas.empty()) devices.insert(devices.end(), {"--areas", args.areas});
      return split_live_kiosk(args, config, devices);
    }
    return run_live(args, config);
  }
  ReplayArgs replay = args.replay;
  if (args.replay.session.empty()) {
    replay.session = (project_dir() / "tests/recorded_sessions/welcome_second_visitor").string();
    std::cerr << "dubravka run: no camera found: replaying the bundled session " << replay.session << "\n";
  }
  if (replay.timeline.empty() && !replay.log.empty()) replay.timeline = timeline_beside(replay.log);
  replay.check = true;
  // Seen and heard: in a window when there is a display, else offscreen into build/kiosk.mp4.
  replay.window = window_wanted(args);
  if (!replay.window && replay.video_out.empty()) replay.video_out = (project_dir() / "build/kiosk.mp4").string();
  const int status = run_replay(replay);
  if (!replay.video_out.empty() && std::filesystem::exists(replay.video_out))
    std::cout << "Dubravka seen and heard: " << replay.video_out << std::endl;
  return status;
}

}  // namespace

void add_run_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = root.add_subcommand("run", "Run the kiosk: live with cameras and microphones, else replay a recorded session");
  cmd->add_option("--camera", args->cameras, "Camera (repeatable): /dev/video0, v4l2:/dev/video0, libcamera:, device:0, file:clip.mp4 (a video file as a camera, at its own rate), loop:clip.mp4 (the same, looping)");
  cmd->add_option("--mic", args->mics, "Microphone per user area (repeatable): AREA=DEVICE[:CHANNEL] (default left=default:0, right=default:1); AREA=file:F.wav or AREA=loop:F.wav: a WAV file as the microphone, in real time");
  cmd->add_option("--areas", args->areas, "User areas of the first camera (see dubravka perceive --help)");
  cmd->add_option("--session", args->replay.session, "Replay this recorded session instead of using devices");
  cmd->add_option("--seconds", args->seconds, "Live: stop after this many seconds (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--speed", args->replay.speed, "Replay speed: 1 real time (default), 0 as fast as possible")->check(CLI::NonNegativeNumber);
  cmd->add_option("--script", args->replay.script, "Dialogue script (default scripts/dubrovnik.aiml)");
  cmd->add_option("--audio-device", args->audio_device, "Loudspeaker: PortAudio device name or index (default device)");
  cmd->add_flag("--no-audio", args->no_audio, "Live: do not play the agent's voice");
  cmd->add_option("--log", args->replay.log, "Write the bus traffic as JSON lines to FILE");
  cmd->add_option("--bus", args->replay.bus, kBusOptionHelp)->capture_default_str();
  cmd->add_flag("--split", args->replay.split,
                "The components (inputs, dialogue, realizer) as supervised processes on the broker of --bus, or on a "
                "private mosquitto on loopback (docs/mqtt.md), live or replaying");
  cmd->add_option("--voice", args->replay.voice, "espeak-ng voice of the agent")->capture_default_str();
  cmd->add_option("--audio-out", args->replay.audio_out, "Replay: write the agent's voice to FILE.wav");
  cmd->add_option("--timeline", args->replay.timeline, "Replay: write the session timeline page to FILE (default: beside --log, e.g. build/kiosk-timeline.html)");
  cmd->add_flag("--headless", args->headless, "Never open a window: a replay is drawn into --out (default build/kiosk.mp4)");
  cmd->add_option("--config", args->config, "Kiosk configuration file (JSON, see config/kiosk.example.json): devices, screen, script, logs, recording");
  cmd->add_option("--health-interval", args->health_interval, "Live (also --split): seconds between kiosk.health reports")->check(CLI::Range(0.5, 3600.0))->capture_default_str();
  cmd->add_flag("--check-config", args->check_config, "Check the configuration (or the options), print what would be opened, and exit");
  cmd->add_option("--fail-utterance", args->replay.fail_utterances,
                  "Fault drill (repeatable): the speech synthesis of the agent's Nth utterance fails (1: the first); she goes on with the next")
      ->check(CLI::PositiveNumber);
  add_view_options(*cmd, args->replay);
  cmd->callback([args, &exit_code] { exit_code = run_kiosk(*args); });
}

}  // namespace dubravka::app
