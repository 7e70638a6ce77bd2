// `dubravka run --split` live: inputs (cameras and microphones), dialogue, realizer and render as child
// processes, supervised (a component that dies is restarted, split_processes.hpp). The dialogue prints
// the transcript; this process watches the broker, keeps the event log, and reports how each ended.
#include "split_live_run.hpp"

#include <unistd.h>

#include <condition_variable>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "dubravka/core/event_log.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"
#include "dubravka/mqtt/split_messages.hpp"
#include "split_component.hpp"
#include "split_processes.hpp"

namespace dubravka::app {

int run_live_split(const LiveSplitArgs& args) {
  const std::string who = "dubravka run --split";
  std::optional<SplitBus> split = open_split_bus_or_say(args.bus, "kiosk", "run-" + std::to_string(::getpid()), who);
  if (!split) return 2;
  const std::string& url = split->url;
  std::unique_ptr<mqtt::MqttBus>& bus = split->bus;
  std::unique_ptr<EventLogWriter> log;
  if (!args.log.empty()) {
    try {
      log = std::make_unique<EventLogWriter>(args.log);
    } catch (const InputError& e) {
      std::cerr << who << ": " << e.diagnostics().front().to_string() << "\n";
      return 2;
    }
    log->keep_going();
    log->attach(*bus);
  }
  SplitEnds ends;
  ends.watch(*bus);

  const std::string exe = self_executable();
  Supervisor supervisor;
  const std::vector<std::string> render =
      render_command(exe, url, args.view, args.window, args.fullscreen, args.video_out, true);
  supervisor.start("render", render);
  std::vector<std::string> realizer = {exe, "component", "realizer", "--bus", url, "--live", "--voice", args.voice};
  if (args.no_audio) realizer.push_back("--no-audio");
  if (!args.no_audio && !args.audio_device.empty()) realizer.insert(realizer.end(), {"--audio-device", args.audio_device});
  supervisor.start("realizer", realizer);
  supervisor.start("dialogue", {exe, "component", "dialogue", "--bus", url, "--live", "--script", args.script});
  std::vector<std::string> inputs = {exe, "component", "inputs", "--bus", url, "--await", "render",
                                     "--health-interval", plain_number(args.health_interval)};
  inputs.insert(inputs.end(), args.devices.begin(), args.devices.end());
  if (args.seconds > 0) inputs.insert(inputs.end(), {"--seconds", plain_number(args.seconds)});
  supervisor.start("inputs", inputs);
  std::cerr << who << ": live; inputs, dialogue, realizer and render as processes on " << url << "; "
            << (args.seconds > 0 ? "stops after " + plain_number(args.seconds) + " s or " : std::string()) << "Ctrl-C ends\n";
  std::signal(SIGINT, [](int) { g_component_stop = true; });
  std::signal(SIGTERM, [](int) { g_component_stop = true; });
  // Each ends after the one before it (inputs, dialogue, realizer, render): the video is closed last.
  // A component that never hears the one before it end (restarted just after that end) is stopped once
  // the inputs have been done for 30 s: SIGTERM ends each cleanly, the render closing its video.
  {
    std::unique_lock lock(ends.mutex);
    std::optional<std::chrono::steady_clock::time_point> inputs_done;
    while (!ends.ends.count("render") && supervisor.given_up().empty() && !supervisor.all_finished() && !g_component_stop) {
      if (ends.ends.count("inputs") && !inputs_done) inputs_done = std::chrono::steady_clock::now();
      if (inputs_done && std::chrono::steady_clock::now() - *inputs_done > std::chrono::seconds(30)) {
        std::cerr << who << ": the inputs ended 30 s ago and the others have not: stopping them\n";
        break;
      }
      ends.changed.wait_for(lock, std::chrono::milliseconds(200));
    }
  }
  const bool interrupted = g_component_stop;
  supervisor.stop(std::chrono::seconds(60));  // the render may still be drawing the last frames
  ends.subscription.unsubscribe();
  bus->shutdown();
  if (log) log->close();
  std::lock_guard lock(ends.mutex);
  const nlohmann::json in = ends.of("inputs");
  const nlohmann::json dialogue = ends.of("dialogue");
  std::cerr << who << ": inputs: " << in.value("perceived", 0) << " frames perceived, " << in.value("utterances", 0)
            << " utterance(s) (" << in.value("recognized", 0) << " recognized); agent: " << dialogue.value("utterances", 0)
            << " utterance(s), dialogue state " << dialogue.value("state", std::string("?")) << "; restarts: inputs "
            << supervisor.restarts("inputs") << ", dialogue " << supervisor.restarts("dialogue") << ", realizer "
            << supervisor.restarts("realizer") << ", render " << supervisor.restarts("render") << "\n";
  if (log) std::cerr << who << ": event log: " << log->written() << " messages in " << args.log << "\n";
  int status = 0;
  if (!supervisor.given_up().empty()) {
    std::cerr << who << ": " << supervisor.given_up() << " kept failing\n";
    status = 1;
  }
  if (ends.ends.count("render") && !args.window) {
    const nlohmann::json v = ends.of("render");
    if (v.contains("error")) {
      std::cerr << who << ": --out " << args.video_out << ": " << v.value("error", std::string()) << "\n";
      status = 1;
    } else {
      std::cerr << who << ": video: " << v.value("frames", 0) << " frames, " << v.value("video", std::string())
                << (v.value("muxed", false) ? " with her voice" : "") << "\n";
    }
  } else if (!interrupted && status == 0 && !args.window) {
    std::cerr << who << ": the render component did not finish its video\n";
    status = 1;
  }
  return status;
}

}  // namespace dubravka::app
