// `dubravka replay SESSION`: plays a recorded session through the bus on a virtual clock.
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>

#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"
#include "bus_option.hpp"
#include "replay.hpp"
#include "dubravka/kiosk/gaze_share.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "dubravka/kiosk/kiosk_inputs.hpp"
#include "dubravka/kiosk/session_check.hpp"
#include "dubravka/kiosk/timeline.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/session_reader.hpp"
#include "dubravka/realizer/speech/audio.hpp"

namespace dubravka::app {

using kiosk::Kiosk;
using kiosk::KioskInputs;
using kiosk::KioskInputOptions;
using kiosk::KioskInputStats;
using kiosk::KioskOptions;
using kiosk::SessionCheck;
using kiosk::TimelineRecorder;
using kiosk::print_check;
namespace {



void print_problems(const std::vector<Diagnostic>& problems) {
  for (const auto& d : problems) std::cerr << d.to_string() << "\n";
}

}  // namespace

int run_replay(const ReplayArgs& args) {
  if (args.split) return run_replay_split(args);
  SessionLoadOptions load;
  load.decode_all_frames = !args.quick;
  std::optional<Session> loaded = load_session_or_say(args.session, load, "dubravka replay");
  if (!loaded) return 2;
  Session& session = *loaded;
  print_problems(session.warnings);

  VirtualClock clock(session.start);
  SystemClock wall;
  std::unique_ptr<Bus> bus_holder = make_bus_or_say(args.bus, true, "dubravka replay");
  if (!bus_holder) return 2;
  Bus& bus = *bus_holder;
  std::unique_ptr<EventLogWriter> log;
  if (!args.log.empty()) {
    log = std::make_unique<EventLogWriter>(args.log == "-" ? "/dev/stdout" : args.log);
    log->attach(bus);
  }
  // The input stages first: the ASR must hear the grammar the dialogue publishes when it starts, and
  // each frame is perceived before the kiosk ticks on it.
  std::unique_ptr<KioskInputs> inputs;
  if (!args.no_perception || !args.no_asr) {
    KioskInputOptions input_options;
    input_options.perception = !args.no_perception;
    input_options.faces = !args.no_faces;
    input_options.asr = !args.no_asr;
    try {
      inputs = std::make_unique<KioskInputs>(bus, clock, session.cameras, session.microphones, input_options);
    } catch (const std::exception& e) {
      std::cerr << "dubravka replay: cannot start the input stages: " << e.what() << "\n";
      return 2;
    }
  }
  std::unique_ptr<SessionCheck> check;
  if (args.check) {
    if (!session.expected) {
      std::cerr << "dubravka replay: --check: session " << session.name << " has no expected.json\n";
      return 2;
    }
  }
  // The timeline shows the verdicts too, so it checks whenever the session has expectations.
  if (session.expected && (args.check || !args.timeline.empty())) check = std::make_unique<SessionCheck>(bus, session.start);
  std::unique_ptr<TimelineRecorder> timeline;
  if (!args.timeline.empty()) timeline = std::make_unique<TimelineRecorder>(bus, session.start);
  // The stages after the inputs: dialogue and realizer, ticking on the session's camera frames.
  std::unique_ptr<Kiosk> kiosk;
  if (!args.no_dialogue) {
    KioskOptions kiosk_options;
    kiosk_options.script = args.script.empty() ? project_dir() / "scripts/dubrovnik.aiml" : std::filesystem::path(args.script);
    kiosk_options.voice = args.voice;
    kiosk_options.timing = args.timing;
    kiosk_options.fail_utterances = args.fail_utterances;
    kiosk_options.keep_audio = !args.audio_out.empty() || !args.video_out.empty();
    kiosk_options.play_audio = args.window;  // in a window she is heard through the loudspeaker
    try {
      kiosk = std::make_unique<Kiosk>(bus, clock, kiosk_options);
    } catch (const InputError& e) {
      std::cerr << "dubravka replay: the dialogue script cannot be used:\n";
      print_problems(e.diagnostics());
      return 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "dubravka replay: " << e.what() << "\n";
      return 2;
    }
    for (const std::string& w : kiosk->warnings()) std::cerr << "dubravka replay: " << w << "\n";
    kiosk->tick_on_frames();
  }
  // What a pipeline receives from the recording (perception and ASR subscribe to the same messages).
  std::int64_t seen = 0;
  SubscribeOptions count_options;
  count_options.name = "replay counter";
  count_options.delivery = Delivery::Inline;
  auto counter = bus.subscribe("input.*", [&](const Message&) { ++seen; }, count_options);

  kiosk::ViewOptions view = args.view;
  view.cameras = session.cameras;
  std::unique_ptr<kiosk::VideoView> video;
  if (!args.video_out.empty() && kiosk) {
    try {
      video = std::make_unique<kiosk::VideoView>(bus, session.start, args.video_out, view);
    } catch (const std::exception& e) {
      std::cerr << "dubravka replay: --out " << args.video_out << ": " << e.what() << "\n";
      return 2;
    }
  }
  // Where her gaze is while she speaks to one visitor (the pose stream), reported for every session.
  std::mutex gaze_mutex;
  std::vector<Message> gaze_messages;
  std::vector<Subscription> gaze_subscriptions;
  if (kiosk) {
    SubscribeOptions inline_options;
    inline_options.name = "replay gaze";
    inline_options.delivery = Delivery::Inline;
    for (auto type : {types::kPose, types::kUtterance, types::kRealizerFeedback})
      gaze_subscriptions.push_back(bus.subscribe(std::string(type), [&](const Message& m) {
        std::lock_guard lock(gaze_mutex);
        gaze_messages.push_back(m);
      }, inline_options));
  }
  ReplayOptions options;
  options.reader.audio_block = std::chrono::milliseconds(args.block_ms);
  options.speed = args.window && args.speed == 0 ? 1 : args.speed;  // a window shows it in real time
  options.wall = &wall;
  ReplayStats stats;
  auto play = [&] { stats = replay_session(session, bus, clock, options); };
  if (args.window && kiosk) {
    try {
      const kiosk::WindowResult w = kiosk::show_in_window(bus, view, args.fullscreen, play, nullptr, args.screenshot);
      std::cerr << "window: " << w.frames << " frames drawn in " << w.seconds << " s\n";
    } catch (const std::exception& e) {
      std::cerr << "dubravka replay: --window: " << e.what() << "\n";
      return 2;
    }
  } else {
    play();
  }
  if (inputs) inputs->finish();
  if (kiosk) kiosk->tick();  // what the last recognition caused
  bus.shutdown();
  if (log) log->close();
  const BusStats bus_stats = bus.stats();

  std::ostream& out = args.log == "-" ? std::cerr : std::cout;
  out << "session " << session.name << ": " << to_seconds(session.duration) << " s, " << session.cameras.size()
      << " camera(s), " << session.microphones.size() << " microphone(s) (" << session.dir.string() << ")\n";
  out << "replayed " << stats.frames << " frames and " << stats.audio_blocks << " audio blocks ("
      << stats.audio_samples << " samples) over " << to_seconds(stats.played) << " s of session time\n";
  out << "bus: " << bus_stats.published << " messages published, " << seen << " input messages delivered, "
      << bus_stats.total_dropped() << " dropped\n";
  print_bus_transport(bus, out);
  if (session.expected)
    out << "expected: " << session.expected->situations.size() << " situations, " << session.expected->actions.size()
        << " agent actions (" << session.expected->file.filename().string() << ")\n";
  if (inputs) {
    const KioskInputStats in = inputs->stats();
    out << "inputs: " << in.frames << " frames perceived, " << in.utterances << " utterance(s) (" << in.recognized
        << " recognized, " << in.unrecognized << " unrecognized), " << in.collisions << " collision(s)\n";
  }
  if (kiosk) {
    const auto lines = kiosk->spoken();
    out << "agent: " << lines.size() << " utterance(s), dialogue state " << kiosk->dialogue_state() << "\n";
    if (args.transcript)
      for (const auto& line : lines)
        out << "  [" << to_seconds(line.time - session.start) << " s] to " << line.utterance.addressee << ": "
            << line.utterance.text << "\n";
    std::lock_guard lock(gaze_mutex);
    const kiosk::SpeakingGaze gaze = kiosk::speaking_gaze(gaze_messages);
    report_speaking_gaze(gaze, out);
  }
  if (log) out << "event log: " << log->written() << " messages in " << args.log << "\n";
  int status = 0;
  if (kiosk && !args.audio_out.empty()) {
    realizer::speech::AudioBuffer audio;
    audio.samples = kiosk->agent_audio(&audio.sample_rate);
    std::string error;
    if (!realizer::speech::write_wav(args.audio_out, audio, &error)) {
      std::cerr << "dubravka replay: " << error << "\n";
      status = 1;
    } else {
      out << "agent audio: " << audio.duration() << " s in " << args.audio_out << "\n";
    }
  }
  if (video) {
    try {
      int rate = 0;
      const std::vector<std::int16_t> voice = kiosk->agent_audio(&rate);
      const kiosk::VideoResult v = video->finish(session.start + session.duration, voice, rate);
      out << "video: " << v.frames << " frames drawn in " << v.draw_seconds << " s ("
          << (v.draw_seconds > 0 ? v.frames / v.draw_seconds : 0.0) << " frames/s), " << v.video
          << (v.muxed ? " with her voice" : "") << "\n";
      if (!v.muxed) {
        std::cerr << "dubravka replay: " << v.warning << "\n";
        status = 1;
      }
    } catch (const std::exception& e) {
      std::cerr << "dubravka replay: --out " << args.video_out << ": " << e.what() << "\n";
      status = 1;
    }
  }
  const int unmet = report_check_and_timeline(session, args, check.get(), timeline.get(), out, status);
  print_problems(stats.problems);
  return stats.problems.empty() && bus_stats.total_dropped() == 0 && unmet == 0 && status == 0 ? 0 : 1;
}

std::optional<Session> load_session_or_say(const std::string& path, const SessionLoadOptions& options, const std::string& who) {
  try {
    return load_session(path, options);
  } catch (const InputError& e) {
    std::cerr << who << ": cannot use the session:\n";
    print_problems(e.diagnostics());
    return std::nullopt;
  }
}

void report_speaking_gaze(const kiosk::SpeakingGaze& gaze, std::ostream& out) {
  if (gaze.utterances > 0)
    out << "gaze: on the addressee " << std::round(1000 * gaze.share()) / 10 << " % of "
        << std::round(10 * gaze.speaking_s) / 10 << " s spoken to one visitor (" << gaze.utterances << " line(s))\n";
}

int report_check_and_timeline(const Session& session, const ReplayArgs& args, kiosk::SessionCheck* check,
                              kiosk::TimelineRecorder* timeline, std::ostream& out, int& status) {
  int unmet = 0;
  std::vector<kiosk::CheckResult> results;
  if (check) results = check->check(*session.expected);
  if (check && args.check) {
    out << "check against " << session.expected->file.filename().string() << ":\n";
    unmet = print_check(results, out);
    out << (unmet == 0 ? "all expectations met\n" : std::to_string(unmet) + " expectation(s) not met\n");
  }
  if (timeline) {
    kiosk::TimelinePage page{session.name, to_seconds(session.duration), results};
    std::string error;
    if (timeline->write(args.timeline, page, &error)) {
      out << "timeline: " << args.timeline << "\n";
    } else {
      std::cerr << "dubravka replay: " << error << "\n";
      status = 1;
    }
  }
  return unmet;
}

void add_replay_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = root.add_subcommand("replay", "Play a recorded session (tests/recorded_sessions/<name>) through the pipeline");
  cmd->add_option("session", args->session, "Session folder (or its session.json)")->required();
  cmd->add_option("--log", args->log, "Write the bus traffic as JSON lines to this file ('-': standard output)");
  cmd->add_option("--bus", args->bus, kBusOptionHelp)->capture_default_str();
  cmd->add_option("--speed", args->speed, "0: as fast as possible; 1: real time; 2: twice as fast ...")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--block-ms", args->block_ms, "Audio block length in milliseconds")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Skip decoding every frame when checking the videos");
  cmd->add_option("--script", args->script, "Dialogue script (default: scripts/dubrovnik.aiml of the project)");
  cmd->add_flag("--no-dialogue", args->no_dialogue, "Only replay the inputs: no dialogue, no realizer");
  cmd->add_flag("--transcript", args->transcript, "Print what the agent said, with session times");
  cmd->add_flag("--no-perception", args->no_perception, "Do not analyse the camera frames");
  cmd->add_flag("--no-faces", args->no_faces, "Perceive motion only (no face detection or head pose)");
  cmd->add_flag("--no-asr", args->no_asr, "Do not recognize the microphones' speech");
  cmd->add_option("--audio-out", args->audio_out, "Write the agent's voice to FILE.wav (realizer time base, from the session start)");
  cmd->add_option("--voice", args->voice, "espeak-ng voice of the agent")->capture_default_str();
  cmd->add_option("--timing", args->timing, "Speech timing: exact, predicted, predicted+corrected, estimated")->capture_default_str();
  cmd->add_option("--timeline", args->timeline, "Write the session timeline (one self-contained HTML page) to FILE");
  cmd->add_option("--fail-utterance", args->fail_utterances,
                  "Fault drill (repeatable): the speech synthesis of the agent's Nth utterance fails (1: the first); she goes on with the next")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--check", args->check, "Compare what happened with the session's expected.json (exit 1 when not met)");
  cmd->add_flag("--split", args->split,
                "The components (inputs, dialogue, realizer) as separate processes on the broker of --bus, or on a "
                "private mosquitto on loopback (docs/mqtt.md); decides as one process does");
  add_view_options(*cmd, *args);
  cmd->callback([args, &exit_code] { exit_code = run_replay(*args); });
}

}  // namespace dubravka::app
