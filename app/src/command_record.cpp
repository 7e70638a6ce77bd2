// `dubravka record DIR`: stores what the live cameras and microphones deliver as a recorded session
// (docs/recording-format.md), so that a day at the kiosk can become test sessions. Nothing is stored
// unless this command (or the configuration's recording policy) asks for it.
#include <atomic>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/kiosk/recorder.hpp"
#include "live_devices.hpp"

namespace dubravka::app {
namespace {

struct RecordArgs {
  std::string dir;
  DeviceArgs devices;
  std::string config;
  double seconds = 0;
  double max_minutes = 0;
  std::string name;
};

std::atomic<bool> g_stop_recording{false};
void on_record_signal(int) { g_stop_recording = true; }

int record(const RecordArgs& args) {
  kiosk::KioskConfig config;
  try {
    if (!args.config.empty()) {
      if (!args.devices.cameras.empty() || !args.devices.mics.empty()) {
        std::cerr << "dubravka record: --config names the cameras and microphones; leave out --camera and --mic\n";
        return 2;
      }
      config = kiosk::load_kiosk_config(args.config);
    } else {
      std::string error;
      if (!devices_from_args(args.devices, config, error)) {
        std::cerr << "dubravka record: " << error << "\n";
        return 2;
      }
    }
  } catch (const InputError& e) {
    std::cerr << "dubravka record: the configuration cannot be used:\n";
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return 2;
  }
  SystemClock clock;
  LocalBus bus;
  std::unique_ptr<LiveDevices> devices;
  std::unique_ptr<kiosk::SessionRecorder> recorder;
  try {
    devices = std::make_unique<LiveDevices>(config, bus, clock);
    kiosk::RecorderOptions options;
    options.name = args.name;
    const double minutes = args.max_minutes > 0 ? args.max_minutes : config.record_max_minutes;
    if (minutes > 0 && !args.config.empty()) options.max_duration = from_seconds(60 * minutes);
    if (args.max_minutes > 0) options.max_duration = from_seconds(60 * args.max_minutes);
    recorder = std::make_unique<kiosk::SessionRecorder>(bus, clock, args.dir, devices->cameras(), devices->microphones(), options);
  } catch (const std::exception& e) {
    std::cerr << "dubravka record: " << e.what() << "\n";
    return 2;
  }
  // Every device that ends (a file that is played out) ends the recording when it is the last.
  std::mutex mutex;
  std::map<std::string, bool> ended;
  for (const auto& c : devices->cameras()) ended["camera." + c.id] = false;
  for (const auto& m : devices->microphones()) ended["mic." + m.id] = false;
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  auto sub = bus.subscribe(std::string(SourceStatus::kType), [&](const Message& m) {
    const auto* s = m.get<SourceStatus>();
    if (!s) return;
    std::lock_guard lock(mutex);
    if (ended.count(s->device)) ended[s->device] = s->state == SourceStatus::State::Ended;
  }, o);
  auto all_ended = [&] {
    std::lock_guard lock(mutex);
    for (const auto& [device, done] : ended)
      if (!done) return false;
    return true;
  };
  std::signal(SIGINT, on_record_signal);
  std::signal(SIGTERM, on_record_signal);
  std::cerr << "dubravka record: recording " << devices->cameras().size() << " camera(s) and " << devices->microphones().size()
            << " microphone(s) into " << args.dir << "; Ctrl-C ends\n";
  const TimePoint start = clock.now();
  devices->start();
  while (!g_stop_recording && !recorder->stopped() && !all_ended() &&
         (args.seconds <= 0 || to_seconds(clock.now() - start) < args.seconds))
    clock.sleep_until(clock.now() + std::chrono::milliseconds(50));
  devices->stop();
  const kiosk::RecordingResult r = recorder->finish();
  bus.shutdown();
  std::cout << "recorded " << r.seconds << " s into " << r.dir.string() << ":";
  for (std::size_t i = 0; i < r.frames.size(); ++i) std::cout << " camera " << devices->cameras()[i].id << " " << r.frames[i] << " frames;";
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    std::cout << " mic " << devices->microphones()[i].id << " " << static_cast<double>(r.samples[i]) / 16000 << " s;";
  std::cout << "\n";
  if (r.stopped_early) {
    std::cerr << "dubravka record: stopped early: " << r.reason << " (what was recorded is kept and usable)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_record_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = root.add_subcommand("record", "Record the live cameras and microphones into a session folder (opt-in; owner-only files)");
  cmd->add_option("dir", args->dir, "Session folder to create (refused when it exists and is not empty)")->required();
  cmd->add_option("--camera", args->devices.cameras, "Camera (repeatable), as for dubravka run: v4l2:/dev/v4l/by-id/..., file:clip.mp4 (at its own rate), loop:clip.mp4");
  cmd->add_option("--mic", args->devices.mics, "Microphone per user area (repeatable): AREA=DEVICE[:CHANNEL] or AREA=file:F.wav (in real time)");
  cmd->add_option("--areas", args->devices.areas, "User areas of the first camera (see dubravka perceive --help)");
  cmd->add_option("--config", args->config, "Kiosk configuration file: its cameras and microphones");
  cmd->add_option("--seconds", args->seconds, "Stop after this many seconds (default: Ctrl-C, or when every file source has ended)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-minutes", args->max_minutes, "Stop when the recording is this long")->check(CLI::NonNegativeNumber);
  cmd->add_option("--name", args->name, "The session's name (default: the folder's)");
  cmd->callback([args, &exit_code] { exit_code = record(*args); });
}

}  // namespace dubravka::app
