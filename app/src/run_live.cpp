// `dubravka run` live: cameras and microphones -> perception and ASR -> dialogue -> realizer ->
// loudspeaker and screen, with the event log, health reports and a script that may change under it.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <tuple>

#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/kiosk/recorder.hpp"
#include "dubravka/kiosk/script_watch.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/asr/audio_source.hpp"
#include "dubravka/asr/capture.hpp"
#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/perception/camera.hpp"
#include "bus_option.hpp"
#include "live_devices.hpp"
#include "run_args.hpp"

namespace dubravka::app {

using kiosk::Kiosk;
using kiosk::KioskInputs;
using kiosk::KioskInputOptions;
using kiosk::KioskOptions;
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }  // C++ linkage: stays local to this file

// <folder>/kiosk-20261214T100000Z-events.jsonl: one log per run, named by when it started.
std::filesystem::path log_in(const std::filesystem::path& folder, TimePoint start) {
  std::string stamp = format_iso8601(start).substr(0, 19);
  stamp.erase(std::remove(stamp.begin(), stamp.end(), '-'), stamp.end());
  stamp.erase(std::remove(stamp.begin(), stamp.end(), ':'), stamp.end());
  return folder / ("kiosk-" + stamp + "Z-events.jsonl");
}

// --log FILE takes everything. The log folder of a kiosk that runs for months takes what happened
// (users, speech, dialogue, behaviour, device states, health and faults), not every frame and audio
// block (about 15 GB a day): kiosk.health says how the devices were.
void attach_log(EventLogWriter& log, Bus& bus, bool folder) {
  if (!folder) return log.attach(bus);
  for (const char* pattern : {"input.users", "input.speech.*", "input.source.*", "dialogue.*", "output.bml", "realizer.feedback", "kiosk.*"})
    log.attach(bus, pattern);
}

// The event log's trouble (disk full, folder read-only) as a kiosk.fault when it starts and when it ends;
// while it lasts the fault is in the journal only, since the log cannot take it.
void report_log_state(const EventLogWriter& log, bool& failing, Bus& bus, const Clock& clock) {
  const EventLogWriter::Status s = log.status();
  if (s.failing == failing) return;
  failing = s.failing;
  kiosk::report_fault(bus, clock, "event log", s.failing,
                      s.failing ? s.reason : "writing again; " + std::to_string(s.lost) + " messages lost");
}

}  // namespace

int run_live(const RunArgs& args, const kiosk::KioskConfig& config) {
  SystemClock clock;
  std::unique_ptr<Bus> bus_holder = make_bus_or_say(args.replay.bus, false, "dubravka run");
  if (!bus_holder) return 2;
  Bus& bus = *bus_holder;
  std::unique_ptr<EventLogWriter> log;
  std::string log_file = args.replay.log;
  if (log_file.empty() && !config.log_folder.empty()) log_file = log_in(config.log_folder, clock.now()).string();
  if (!log_file.empty()) {
    try {
      log = std::make_unique<EventLogWriter>(log_file);
    } catch (const InputError& e) {
      std::cerr << "dubravka run: " << e.diagnostics().front().to_string() << "\n";
      return 2;
    }
    log->keep_going();  // a full or read-only log folder must not stop the kiosk: reported below
    attach_log(*log, bus, args.replay.log.empty());
  }
  // Cameras (the first is "front": its user areas are the kiosk's left and right) and microphones.
  std::unique_ptr<LiveDevices> devices;
  try {
    devices = std::make_unique<LiveDevices>(config, bus, clock);
  } catch (const std::exception& e) {
    std::cerr << "dubravka run: " << e.what() << "\n";
    return 2;
  }
  const std::vector<CameraSpec>& cameras = devices->cameras();
  const std::vector<MicrophoneSpec>& mics = devices->microphones();
  // The configuration's recording policy (opt-in): the day's sessions into record_folder/<start time>.
  std::unique_ptr<kiosk::SessionRecorder> recorder;
  if (config.record) {
    kiosk::RecorderOptions options;
    options.max_duration = from_seconds(60 * config.record_max_minutes);
    const auto dir = config.record_folder / log_in({}, clock.now()).filename().string().substr(0, 22);
    try {
      recorder = std::make_unique<kiosk::SessionRecorder>(bus, clock, dir, cameras, mics, options);
      std::cerr << "dubravka run: recording into " << dir.string() << "\n";
    } catch (const std::exception& e) {
      std::cerr << "dubravka run: not recording: " << e.what() << "\n";
    }
  }
  KioskInputOptions input_options;
  input_options.deterministic = false;
  input_options.recognizer_settings = config.recognizer_settings;
  std::unique_ptr<KioskInputs> inputs;
  std::unique_ptr<Kiosk> kiosk;
  try {
    inputs = std::make_unique<KioskInputs>(bus, clock, cameras, mics, input_options);
    KioskOptions options;
    options.script = config.script;
    options.voice = config.voice;
    options.character = config.character;
    options.play_audio = config.loudspeaker;
    options.audio_device = config.loudspeaker_device;
    options.fail_utterances = args.replay.fail_utterances;
    options.keep_lines = 100;  // the transcript is printed as it goes and is in the event log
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
  take_retained(bus);
  // Health every few seconds on the bus (and so in the event log); a stalled stage is named.
  kiosk::HealthOptions health_options;
  health_options.interval = from_seconds(config.health_interval_s);
  for (const auto& c : cameras) health_options.cameras.push_back(c.id);
  for (const auto& m : mics) health_options.microphones.push_back(m.id);
  kiosk::HealthMonitor health(bus, clock, health_options);
  health.start();
  // The author edits the script on site: a good one takes over when nobody is mid-sentence.
  kiosk::ScriptWatcher script_watch(*kiosk, bus, clock, config.script);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  devices->start();
  std::cerr << "dubravka run: live with " << cameras.size() << " camera(s) and " << mics.size() << " microphone(s); ";
  if (args.seconds > 0) std::cerr << "stops after " << args.seconds << " s or ";
  std::cerr << "Ctrl-C ends\n";
  if (log) std::cerr << "dubravka run: event log " << log_file << "\n";
  const TimePoint start = clock.now();
  std::string log_day = format_iso8601(start).substr(0, 10);
  std::size_t printed = 0;
  bool log_failing = false;
  auto pipeline = [&] {
    while (!g_stop && (args.seconds <= 0 || to_seconds(clock.now() - start) < args.seconds)) {
      script_watch.poll();
      kiosk->tick();
      health.heartbeat();
      // A new event log every day (UTC): old days can be compressed and removed (packaging/).
      if (log && args.replay.log.empty() && format_iso8601(clock.now()).substr(0, 10) != log_day) {
        log_day = format_iso8601(clock.now()).substr(0, 10);
        try {
          auto next = std::make_unique<EventLogWriter>(log_in(config.log_folder, clock.now()));
          next->keep_going();
          attach_log(*next, bus, true);
          log->close();
          log = std::move(next);
        } catch (const std::exception& e) {
          kiosk::report_fault(bus, clock, "event log", true, std::string("cannot start the day's event log: ") + e.what());
        }
      }
      if (log) report_log_state(*log, log_failing, bus, clock);
      // Only the new lines (a months-long run must not copy its whole transcript every 20 ms).
      if (kiosk->spoken_count() > printed)
        for (const auto& line : kiosk->spoken_from(printed, &printed))
          std::cout << "[" << to_seconds(line.time - start) << " s] to " << line.utterance.addressee << ": " << line.utterance.text << std::endl;
      clock.sleep_until(clock.now() + std::chrono::milliseconds(20));
    }
  };
  // With a display she is drawn at its rate on this thread, the pipeline on its own.
  bool drawn = false;
  if (config.screen != "none" && window_wanted(args)) {
    kiosk::ViewOptions view = args.replay.view;
    view.size = config.size;
    view.inset = config.inset;
    view.health_overlay = config.health_overlay || args.replay.view.health_overlay;
    view.monitor = args.replay.view.monitor.empty() ? config.monitor : args.replay.view.monitor;
    view.rig = config.character;
    view.cameras = cameras;
    view.on_frame = [&health] { health.frame_drawn(); };  // the render rate in kiosk.health
    try {
      kiosk::show_in_window(bus, view, config.screen == "fullscreen", pipeline, [] { g_stop = true; }, args.replay.screenshot);
      drawn = true;
    } catch (const std::exception& e) {
      std::cerr << "dubravka run: no window (" << e.what() << "): running without a picture\n";
    }
  }
  if (!drawn) pipeline();
  health.stop();
  devices->stop();
  if (recorder) {
    const kiosk::RecordingResult r = recorder->finish();
    std::cerr << "dubravka run: recorded " << r.seconds << " s into " << r.dir.string() << (r.stopped_early ? " (stopped early: " + r.reason + ")" : "") << "\n";
  }
  inputs->finish();
  bus.shutdown();
  if (log) log->close();
  print_bus_transport(bus, std::cerr);
  std::cerr << "dubravka run: stopped after " << to_seconds(clock.now() - start) << " s; dialogue state "
            << kiosk->dialogue_state() << "\n";
  return 0;
}

}  // namespace dubravka::app
