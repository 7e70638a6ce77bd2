// `dubravka run`: the kiosk. With cameras (given, or any /dev/video* found) it runs live: cameras and
// microphones -> perception and ASR -> dialogue -> realizer -> loudspeaker, until Ctrl-C or --seconds.
// Without a camera it replays a recorded session through the same pipeline (the bundled one by
// default), so the kiosk can be seen working on any machine. With a display Dubravka is drawn in a
// window; without one a replay is drawn into build/kiosk.mp4 with her voice.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/asr/capture.hpp"
#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/perception/camera.hpp"
#include "dubravka/perception/user_areas.hpp"
#include "replay.hpp"

namespace dubravka::app {

using kiosk::Kiosk;
using kiosk::KioskInputs;
using kiosk::KioskInputOptions;
using kiosk::KioskOptions;
namespace {

struct RunArgs {
  std::vector<std::string> cameras;  // camera specs (see perception::make_source)
  std::vector<std::string> mics;     // "left=DEVICE[:CHANNEL]"
  std::string areas;                 // user areas of the (first) camera
  std::string session;               // replay this instead of live devices
  double seconds = 0;                // live: stop after this long (0: until Ctrl-C)
  double speed = 1;                  // replay speed (0: as fast as possible)
  std::string script;
  std::string audio_device;
  bool no_audio = false;
  std::string log;
  bool transcript = true;
  std::string voice = "en+f3";
  std::string audio_out;             // replay: the agent's voice as a WAV
  std::string timeline;              // replay: the timeline page (default: beside the log)
  bool headless = false;             // never a window: replays go into a video
  ReplayArgs drawn;                  // the view: --out, --window, --fullscreen, --inset, --size ...
};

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

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }  // C++ linkage: stays local to this file

std::vector<std::filesystem::path> video_devices() {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec))
    if (entry.path().filename().string().rfind("video", 0) == 0) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

// "left=USB Mic:1" -> microphone left, device "USB Mic", channel 1.
bool parse_mic(const std::string& spec, std::string& area, asr::PortAudioOptions& options, std::string& error) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--mic '" + spec + "': expected AREA=DEVICE[:CHANNEL], e.g. left=default:0";
    return false;
  }
  area = spec.substr(0, eq);
  std::string device = spec.substr(eq + 1);
  const auto colon = device.rfind(':');
  if (colon != std::string::npos && colon + 1 < device.size() &&
      device.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    options.channel = std::stoi(device.substr(colon + 1));
    device = device.substr(0, colon);
  }
  options.device = device.empty() ? "default" : device;
  return true;
}

bool window_wanted(const RunArgs& args) {
  if (args.drawn.window) return true;
  if (args.headless || !args.drawn.video_out.empty()) return false;
  static const bool display = kiosk::display_available();  // opens a hidden window once
  return display;
}

int run_live(const RunArgs& args, std::vector<std::string> camera_specs) {
  SystemClock clock;
  LocalBus bus;
  std::unique_ptr<EventLogWriter> log;
  if (!args.log.empty()) {
    log = std::make_unique<EventLogWriter>(args.log);
    log->attach(bus);
  }
  // Cameras: the first is "front" (its user areas are the kiosk's left and right).
  std::vector<CameraSpec> cameras;
  std::vector<std::unique_ptr<perception::CameraRunner>> runners;
  perception::DeviceOptions device;
  for (std::size_t i = 0; i < camera_specs.size(); ++i) {
    const std::string id = i == 0 ? "front" : "camera" + std::to_string(i);
    CameraSpec spec;
    spec.id = id;
    spec.width = device.width;
    spec.height = device.height;
    spec.fps = device.fps;
    try {
      spec.areas = i == 0 && !args.areas.empty() ? perception::parse_areas(args.areas, device.width, device.height)
                                                 : perception::default_areas(device.width, device.height);
      runners.push_back(std::make_unique<perception::CameraRunner>(perception::make_source(camera_specs[i], id, clock, device), bus, clock));
    } catch (const std::exception& e) {
      std::cerr << "dubravka run: camera '" << camera_specs[i] << "': " << e.what() << "\n";
      return 2;
    }
    cameras.push_back(std::move(spec));
  }
  // Microphones: one per user area.
  std::vector<std::string> mic_specs = args.mics;
  if (mic_specs.empty()) mic_specs = {"left=default:0", "right=default:1"};
  std::vector<MicrophoneSpec> mics;
  asr::Capture capture(bus, clock);
  for (const std::string& m : mic_specs) {
    std::string area, error;
    asr::PortAudioOptions options;
    if (!parse_mic(m, area, options, error)) {
      std::cerr << "dubravka run: " << error << "\n";
      return 2;
    }
    MicrophoneSpec spec;
    spec.id = area;
    spec.area = area;
    mics.push_back(spec);
    capture.add(std::make_unique<asr::PortAudioSource>(asr::SourceSpec{area, area}, options, clock));
  }
  KioskInputOptions input_options;
  input_options.deterministic = false;
  std::unique_ptr<KioskInputs> inputs;
  std::unique_ptr<Kiosk> kiosk;
  try {
    inputs = std::make_unique<KioskInputs>(bus, clock, cameras, mics, input_options);
    KioskOptions options;
    options.script = args.script.empty() ? project_dir() / "scripts/dubrovnik.aiml" : std::filesystem::path(args.script);
    options.voice = args.voice;
    options.play_audio = !args.no_audio;
    options.audio_device = args.audio_device;
    kiosk = std::make_unique<Kiosk>(bus, clock, options);
  } catch (const InputError& e) {
    std::cerr << "dubravka run: the dialogue script cannot be used:\n";
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dubravka run: " << e.what() << "\n";
    return 2;
  }
  for (const std::string& w : kiosk->warnings()) std::cerr << "dubravka run: " << w << "\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  for (auto& r : runners) r->start();
  capture.start();
  std::cerr << "dubravka run: live with " << cameras.size() << " camera(s) and " << mics.size()
            << " microphone(s); Ctrl-C ends\n";
  const TimePoint start = clock.now();
  std::size_t printed = 0;
  auto pipeline = [&] {
    while (!g_stop && (args.seconds <= 0 || to_seconds(clock.now() - start) < args.seconds)) {
      kiosk->tick();
      const auto lines = kiosk->spoken();
      for (; printed < lines.size(); ++printed)
        std::cout << "[" << to_seconds(lines[printed].time - start) << " s] to " << lines[printed].utterance.addressee << ": "
                  << lines[printed].utterance.text << std::endl;
      clock.sleep_until(clock.now() + std::chrono::milliseconds(20));
    }
  };
  // With a display she is drawn at its rate on this thread, the pipeline on its own.
  bool drawn = false;
  if (window_wanted(args)) {
    try {
      kiosk::show_in_window(bus, args.drawn.view, args.drawn.fullscreen, pipeline, [] { g_stop = true; }, args.drawn.screenshot);
      drawn = true;
    } catch (const std::exception& e) {
      std::cerr << "dubravka run: no window (" << e.what() << "): running without a picture\n";
    }
  }
  if (!drawn) pipeline();
  for (auto& r : runners) r->stop();
  capture.stop();
  for (auto& r : runners) r->join();
  inputs->finish();
  bus.shutdown();
  if (log) log->close();
  std::cerr << "dubravka run: stopped after " << to_seconds(clock.now() - start) << " s; dialogue state "
            << kiosk->dialogue_state() << "\n";
  return 0;
}

int run_kiosk(const RunArgs& args) {
  std::vector<std::string> cameras = args.cameras;
  if (cameras.empty() && args.session.empty())
    for (const auto& d : video_devices()) {
      cameras.push_back(d.string());
      if (cameras.size() == 2) break;  // the kiosk has two cameras at most
    }
  if (!cameras.empty() && args.session.empty()) return run_live(args, cameras);
  ReplayArgs replay;
  replay.session = args.session.empty() ? (project_dir() / "tests/recorded_sessions/welcome_second_visitor").string() : args.session;
  if (args.session.empty())
    std::cerr << "dubravka run: no camera found: replaying the bundled session " << replay.session << "\n";
  replay.speed = args.speed;
  replay.script = args.script;
  replay.transcript = args.transcript;
  replay.log = args.log;
  replay.voice = args.voice;
  replay.audio_out = args.audio_out;
  replay.timeline = !args.timeline.empty() ? args.timeline : args.log.empty() ? "" : timeline_beside(args.log);
  replay.check = true;
  // Seen and heard: in a window when there is a display, else offscreen into build/kiosk.mp4.
  replay.video_out = args.drawn.video_out;
  replay.window = window_wanted(args);
  replay.fullscreen = args.drawn.fullscreen;
  replay.screenshot = args.drawn.screenshot;
  replay.view = args.drawn.view;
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
  cmd->add_option("--camera", args->cameras, "Camera (repeatable): /dev/video0, v4l2:/dev/video0, libcamera:, device:0, file:clip.mp4");
  cmd->add_option("--mic", args->mics, "Microphone per user area (repeatable): AREA=DEVICE[:CHANNEL] (default left=default:0, right=default:1)");
  cmd->add_option("--areas", args->areas, "User areas of the first camera (see dubravka perceive --help)");
  cmd->add_option("--session", args->session, "Replay this recorded session instead of using devices");
  cmd->add_option("--seconds", args->seconds, "Live: stop after this many seconds (default: until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--speed", args->speed, "Replay speed: 1 real time (default), 0 as fast as possible")->check(CLI::NonNegativeNumber);
  cmd->add_option("--script", args->script, "Dialogue script (default scripts/dubrovnik.aiml)");
  cmd->add_option("--audio-device", args->audio_device, "Loudspeaker: PortAudio device name or index (default device)");
  cmd->add_flag("--no-audio", args->no_audio, "Live: do not play the agent's voice");
  cmd->add_option("--log", args->log, "Write the bus traffic as JSON lines to FILE");
  cmd->add_option("--voice", args->voice, "espeak-ng voice of the agent")->capture_default_str();
  cmd->add_option("--audio-out", args->audio_out, "Replay: write the agent's voice to FILE.wav");
  cmd->add_option("--timeline", args->timeline, "Replay: write the session timeline page to FILE (default: beside --log, e.g. build/kiosk-timeline.html)");
  cmd->add_flag("--headless", args->headless, "Never open a window: a replay is drawn into --out (default build/kiosk.mp4)");
  add_view_options(*cmd, args->drawn);
  cmd->callback([args, &exit_code] { exit_code = run_kiosk(*args); });
}

}  // namespace dubravka::app
