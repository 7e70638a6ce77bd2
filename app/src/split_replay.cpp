// `dubravka replay SESSION --split` (and `dubravka run --split` without a camera): the session replayed
// through the kiosk's components as separate processes on one broker (a private one on loopback when
// --bus gives none), supervised; this process only watches the broker and reports as `replay` does.
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <condition_variable>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include <spdlog/spdlog.h>

#include "bus_option.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/kiosk/gaze_share.hpp"
#include "dubravka/kiosk/session_check.hpp"
#include "dubravka/kiosk/timeline.hpp"
#include "dubravka/mqtt/mqtt_bus.hpp"
#include "dubravka/mqtt/split_messages.hpp"
#include "replay.hpp"
#include "split_component.hpp"
#include "split_processes.hpp"

namespace dubravka::app {

int run_replay_split(const ReplayArgs& args) {
  const std::string who = "dubravka replay --split";
  SessionLoadOptions load;
  load.decode_all_frames = !args.quick;
  std::optional<Session> loaded = load_session_or_say(args.session, load, "dubravka replay");
  if (!loaded) return 2;
  Session& session = *loaded;
  // --out: the render component draws her poses and voice into the video (--window: in a window, as the
  // replay goes); the inputs wait for its ready.
  const bool render = (!args.video_out.empty() || args.window) && !args.no_dialogue;
  if (args.check && !session.expected) {
    std::cerr << "dubravka replay: --check: session " << session.name << " has no expected.json\n";
    return 2;
  }
  // A log that cannot be written is refused before anything starts, as `run --split` does.
  std::unique_ptr<EventLogWriter> log;
  if (!args.log.empty()) {
    try {
      log = std::make_unique<EventLogWriter>(args.log == "-" ? "/dev/stdout" : args.log);
    } catch (const InputError& e) {
      std::cerr << who << ": " << e.diagnostics().front().to_string() << "\n";
      return 2;
    }
  }
  std::optional<SplitBus> split = open_split_bus_or_say(args.bus, "split-" + std::to_string(::getpid()), "replay", who);
  if (!split) return 2;
  const std::string& url = split->url;
  std::unique_ptr<mqtt::MqttBus>& bus = split->bus;
  if (log) log->attach(*bus);
  std::unique_ptr<kiosk::SessionCheck> check;
  if (session.expected && (args.check || !args.timeline.empty())) check = std::make_unique<kiosk::SessionCheck>(*bus, session.start);
  std::unique_ptr<kiosk::TimelineRecorder> timeline;
  if (!args.timeline.empty()) timeline = std::make_unique<kiosk::TimelineRecorder>(*bus, session.start);

  SplitEnds ends;
  ends.watch(*bus);
  std::mutex& mutex = ends.mutex;  // the watched messages too
  std::vector<Message> gaze_messages;
  std::vector<std::pair<TimePoint, Utterance>> spoken;
  std::vector<Subscription> subs;
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "split watch";
  for (auto type : {types::kPose, types::kUtterance, types::kRealizerFeedback})
    subs.push_back(bus->subscribe(std::string(type), [&](const Message& m) {
      std::lock_guard lock(mutex);
      gaze_messages.push_back(m);
      if (const auto* u = m.get<Utterance>()) spoken.emplace_back(m.origin, *u);
    }, now));

  const std::string exe = self_executable();
  const std::string inputs_role = args.no_perception ? "asr" : args.no_asr ? "perception" : "inputs";
  const std::string last = args.no_dialogue ? inputs_role : "realizer";
  Supervisor supervisor;
  if (!args.no_dialogue) {
    const std::string script =
        args.script.empty() ? (project_dir() / "scripts/dubrovnik.aiml").string() : args.script;
    supervisor.start("dialogue", {exe, "component", "dialogue", "--bus", url, "--script", script, "--timing", args.timing});
    supervisor.start("realizer", {exe, "component", "realizer", "--bus", url, "--voice", args.voice, "--timing", args.timing});
  }
  std::vector<std::string> in = {exe, "component", inputs_role, "--bus", url, "--session", session.dir.string(),
                                 "--speed", plain_number(args.speed), "--block-ms", std::to_string(args.block_ms)};
  if (render) {
    supervisor.start("render", render_command(exe, url, args.view, args.window, args.fullscreen, args.video_out, false));
    in.insert(in.end(), {"--await", "render"});
  }
  if (!args.no_dialogue) in.push_back("--lockstep");
  if (args.no_faces) in.push_back("--no-faces");
  supervisor.start(inputs_role, in);
  std::cerr << who << ": components " << (args.no_dialogue ? "" : "dialogue, realizer, ") << (render ? "render, " : "") << inputs_role
            << " as processes on " << url << "\n";
  // Ctrl-C or SIGTERM: the children are stopped, then this process reports and ends.
  std::signal(SIGINT, [](int) { g_component_stop = true; });
  std::signal(SIGTERM, [](int) { g_component_stop = true; });
  bool complete = false;
  {
    std::unique_lock lock(mutex);
    while (!(complete = ends.ends.count(last) != 0 && (!render || ends.ends.count("render") != 0))) {
      if (!supervisor.given_up().empty() || supervisor.all_finished() || g_component_stop) break;
      ends.changed.wait_for(lock, std::chrono::milliseconds(200));
    }
  }
  supervisor.stop();
  bus->shutdown();
  for (auto& s : subs) s.unsubscribe();
  ends.subscription.unsubscribe();
  if (log) log->close();

  std::ostream& out = args.log == "-" ? std::cerr : std::cout;
  std::lock_guard lock(mutex);
  const nlohmann::json input = ends.of(inputs_role);
  const nlohmann::json dialogue = ends.of("dialogue");
  const BusStats bus_stats = bus->stats();
  out << "session " << session.name << ": " << to_seconds(session.duration) << " s, " << session.cameras.size()
      << " camera(s), " << session.microphones.size() << " microphone(s) (" << session.dir.string() << ")\n";
  out << "replayed " << input.value("frames", 0) << " frames and " << input.value("audio_blocks", 0) << " audio blocks ("
      << input.value("audio_samples", 0) << " samples) over " << to_seconds(Duration(input.value("played_ns", std::int64_t{0})))
      << " s of session time\n";
  out << "bus: " << bus_stats.published << " messages seen here, " << bus_stats.total_dropped() << " dropped\n";
  print_bus_transport(*bus, out);
  out << "split: " << (args.no_dialogue ? "" : "dialogue, realizer, ") << inputs_role << " as processes, "
      << input.value("steps", 0) << " lockstep steps, restarts: dialogue " << supervisor.restarts("dialogue")
      << ", realizer " << supervisor.restarts("realizer") << ", " << inputs_role << " " << supervisor.restarts(inputs_role)
      << "\n";
  // The components' clock offsets to each other (wall clocks, by round-trip probes over the broker).
  std::string skews;
  for (const auto& [from, detail] : ends.ends) {
    if (!detail.contains("clock")) continue;
    const auto c = detail["clock"].get<mqtt::ClockSkew>();
    for (const auto& [peer, e] : c.peers) {
      std::ostringstream one;
      one.precision(3);
      one << std::fixed << from << "->" << peer << " " << std::showpos << e.offset_ms << std::noshowpos << " ms (rtt "
          << e.rtt_ms << " ms)";
      skews += (skews.empty() ? "" : ", ") + one.str();
    }
  }
  if (!skews.empty()) out << "clock offsets: " << skews << "\n";
  if (session.expected)
    out << "expected: " << session.expected->situations.size() << " situations, " << session.expected->actions.size()
        << " agent actions (" << session.expected->file.filename().string() << ")\n";
  out << "inputs: " << input.value("perceived", 0) << " frames perceived, " << input.value("utterances", 0) << " utterance(s) ("
      << input.value("recognized", 0) << " recognized, " << input.value("unrecognized", 0) << " unrecognized), "
      << input.value("collisions", 0) << " collision(s)\n";
  if (!args.no_dialogue) {
    out << "agent: " << spoken.size() << " utterance(s), dialogue state " << dialogue.value("state", std::string("?")) << "\n";
    if (args.transcript)
      for (const auto& [time, u] : spoken)
        out << "  [" << to_seconds(time - session.start) << " s] to " << u.addressee << ": " << u.text << "\n";
    const kiosk::SpeakingGaze gaze = kiosk::speaking_gaze(gaze_messages);
    report_speaking_gaze(gaze, out);
  }
  if (log) out << "event log: " << log->written() << " messages in " << args.log << "\n";
  int status = 0;
  if (render && args.window && ends.ends.count("render")) {
    const nlohmann::json v = ends.of("render");
    out << "window: " << v.value("frames", 0) << " frames drawn\n";
    if (!v.value("window", false)) status = 1;
  } else if (render && ends.ends.count("render")) {
    const nlohmann::json v = ends.of("render");
    const double drawn = v.value("draw_seconds", 0.0);
    const int frames = v.value("frames", 0);
    if (v.contains("error")) {
      std::cerr << "dubravka replay: --out " << args.video_out << ": " << v.value("error", std::string()) << "\n";
      status = 1;
    } else {
      out << "video: " << frames << " frames drawn in " << drawn << " s (" << (drawn > 0 ? frames / drawn : 0.0)
          << " frames/s), " << v.value("video", std::string()) << (v.value("muxed", false) ? " with her voice" : "") << "\n";
      if (!v.value("muxed", false)) status = 1;
    }
  }
  if (!complete) {
    std::cerr << who << ": the components did not finish (" << (supervisor.given_up().empty() ? "they exited" : supervisor.given_up() + " kept failing") << ")\n";
    status = 1;
  }
  const int unmet = report_check_and_timeline(session, args, check.get(), timeline.get(), out, status);
  return status == 0 && input.value("problems", 0) == 0 && bus_stats.total_dropped() == 0 && unmet == 0 ? 0 : 1;
}

}  // namespace dubravka::app
