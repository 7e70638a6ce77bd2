// `dubravka bml realize FILE[@SECONDS]...`: runs BML files through the realizer on a virtual clock and
// prints every feedback element, one per line. `dubravka bml plan FILE`: the resolved timeline.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/motion/engine.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech/mouth_channels.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"
#include "dubravka/realizer/sync_ref.hpp"
#include "offline_realization.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::realizer;

// "file.xml@2.5" -> ("file.xml", 2.5); a suffix that is not a number is part of the name.
TimedBml split_time(const std::string& arg) {
  TimedBml f{arg, 0, {}};
  std::size_t at = arg.rfind('@');
  if (at != std::string::npos) {
    if (auto seconds = parse_number(std::string_view(arg).substr(at + 1)); seconds && *seconds >= 0) {
      f.path = arg.substr(0, at);
      f.at = *seconds;
    }
  }
  return f;
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return !in.bad();
}

// --pose-out FILE --fps N --rig PROFILE (issue 4): one pose per frame, frames being extra clock stops.
struct PoseOutOptions {
  std::string path;
  double fps = 30;
  std::string rig = "dubravka";
};
constexpr double kPoseTail = 1.0;  // seconds of poses after the last event, so decays settle

// --audio-out FILE.wav --timing MODE (issue 5): speech is synthesized when it starts and mixed into one
// WAV on the realizer's time base. MODE: exact, predicted, predicted+corrected or estimated (the default
// without --audio-out; with it, exact).
struct SpeechOutOptions {
  std::string audio_out;
  std::string timing;
  std::string voice = "en+f3";
};
SpeechOutOptions& speech_out() {
  static SpeechOutOptions options;
  return options;
}

int run_realize(const std::vector<std::string>& args, const PoseOutOptions& pose_out) {
  int status = 0;
  std::vector<TimedBml> files;
  for (const std::string& arg : args) {
    TimedBml f = split_time(arg);
    if (!read_file(f.path, f.text)) {
      std::cerr << "dubravka bml realize: cannot read " << f.path << "\n";
      status = 1;
      continue;
    }
    files.push_back(std::move(f));
  }
  std::stable_sort(files.begin(), files.end(), [](const TimedBml& a, const TimedBml& b) { return a.at < b.at; });

  VirtualClock clock{TimePoint{}};
  const SpeechOutOptions& speech_options = speech_out();
  // Sound or lips need the real synthesis: exact timing unless asked otherwise.
  const bool speaks = !speech_options.audio_out.empty() || !pose_out.path.empty();
  std::string mode_name = !speech_options.timing.empty() ? speech_options.timing : speaks ? "exact" : "estimated";
  std::optional<speech::TimingMode> mode = speech::parse_timing_mode(mode_name);
  if (!mode) {
    std::cerr << "dubravka bml realize: unknown --timing '" << mode_name << "' (exact, predicted, predicted+corrected, estimated)\n";
    return 2;
  }
  speech::Voice voice;
  voice.name = speech_options.voice;
  auto speech_cache = std::make_shared<speech::SpeechCache>();
  std::vector<std::string> speech_warnings;
  std::unique_ptr<SpeechTiming> speech_timing = speech::make_speech_timing(*mode, voice, speech_cache, &speech_warnings);
  for (const std::string& w : speech_warnings) std::cerr << "dubravka bml realize: " << w << "\n";
  const SpeechTiming& speech = *speech_timing;
  // Gesture durations from the same lexicon the motion engine plays.
  std::string lexicon_error;
  std::shared_ptr<const motion::GestureLexicon> lexicon = load_gesture_lexicon(&lexicon_error);
  if (!lexicon) std::cerr << "dubravka bml realize: " << lexicon_error << " (gesture durations from the built-in table)\n";
  Realizer realizer(clock, speech, offline_options(lexicon.get()));
  realizer.add_observer([](const Feedback& f) { std::cout << f.xml << "\n"; });
  std::unique_ptr<speech::SpeechPlayer> speaker;
  if (*mode != speech::TimingMode::Estimated || speaks)
    speaker = std::make_unique<speech::SpeechPlayer>(realizer, speech::SpeechPlayer::Options{voice, *mode, !speech_options.audio_out.empty()}, speech_cache);

  std::unique_ptr<motion::PoseRecorder> poses;
  if (!pose_out.path.empty()) {
    try {
      if (!lexicon) throw std::runtime_error(lexicon_error);
      poses = std::make_unique<motion::PoseRecorder>(pose_out.rig, lexicon, pose_out.path, pose_out.fps);
      if (speaker) poses->set_channel_source(speech::mouth_channels(*speaker));
    } catch (const std::exception& e) {
      std::cerr << "dubravka bml realize: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    run_offline(realizer, clock, files, Frames{poses ? pose_out.fps : 0, kPoseTail},
                [&](double) { poses->record(realizer.active_behaviours()); });
  } catch (const std::exception& e) {
    std::cerr << "dubravka bml realize: " << e.what() << "\n";
    return 1;
  }
  std::cout.flush();
  if (speaker) {
    for (const std::string& w : speaker->warnings()) std::cerr << "dubravka bml realize: " << w << "\n";
    std::string error;
    if (!speech_options.audio_out.empty() && !speech::write_wav(speech_options.audio_out, speaker->timeline(), &error)) {
      std::cerr << "dubravka bml realize: " << error << "\n";
      status = 1;
    }
  }
  return status;
}

int run_plan(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) {
    std::cerr << "dubravka bml plan: cannot read " << path << "\n";
    return 1;
  }
  EstimatedSpeechTiming speech;
  ParseResult parsed = parse_bml(text, path);
  for (const Warning& w : parsed.warnings) std::cout << "warning " << w.type << " " << w.id << ": " << w.text << "\n";
  char line[512];
  for (BlockSpec& spec : parsed.blocks) {
    PlannedBlock plan = plan_block(std::move(spec), speech);
    std::snprintf(line, sizeof line, "%-12s %-20s %-18s %9s %9s  %s\n", "block", "behaviour", "type", "start", "end", "sync points");
    std::cout << line;
    for (const PlannedBehaviour& b : plan.behaviours) {
      std::string syncs;
      for (const PlannedSync& s : b.syncs)
        if (s.reported) syncs += (syncs.empty() ? "" : " ") + s.name + "=" + format_seconds(s.time);
      std::snprintf(line, sizeof line, "%-12s %-20s %-18s %9s %9s  ", plan.id().c_str(), b.id().c_str(),
                    std::string(type_name(b.type())).c_str(), format_seconds(b.start()).c_str(), format_seconds(b.end()).c_str());
      std::cout << line << syncs << "\n";
    }
    for (const Warning& w : plan.warnings) std::cout << "warning " << w.type << " " << w.id << ": " << w.text << "\n";
    if (plan.failed) std::cout << "block " << plan.id() << " FAILED: " << plan.failure << "\n";
  }
  return 0;
}

}  // namespace

void add_bml_command(CLI::App& root, int& exit_code) {
  CLI::App* bml = root.add_subcommand("bml", "Realize or plan BML 1.0 / RealActor scripts");
  bml->require_subcommand(1);

  auto realize_files = std::make_shared<std::vector<std::string>>();
  CLI::App* realize = bml->add_subcommand("realize", "Run BML files on a virtual clock and print every feedback element, one per line");
  realize->add_option("files", *realize_files, "FILE[@SECONDS]: send FILE's blocks at SECONDS (default 0)")->required();
  realize->add_option("--audio-out", speech_out().audio_out, "Write the speech (espeak-ng, or the recordings) to FILE.wav on the realizer's time base");
  realize->add_option("--timing", speech_out().timing, "Word timing: exact (TTS events), predicted (network), predicted+corrected, estimated");
  realize->add_option("--voice", speech_out().voice, "espeak-ng voice (default en+f3)");
  auto pose_out = std::make_shared<PoseOutOptions>();
  realize->add_option("--pose-out", pose_out->path, "Write one pose per frame (JSON lines: realizer.pose plus standard joints) to FILE");
  realize->add_option("--fps", pose_out->fps, "Frames per second of --pose-out (default 30)")->check(CLI::PositiveNumber);
  realize->add_option("--rig", pose_out->rig, "Rig profile of --pose-out: a name in assets/rigs (dubravka, robot_expressive) or a path");
  realize->callback([realize_files, pose_out, &exit_code] { exit_code = run_realize(*realize_files, *pose_out); });

  auto plan_file = std::make_shared<std::string>();
  CLI::App* plan = bml->add_subcommand("plan", "Print the resolved timeline of a BML file as a table");
  plan->add_option("file", *plan_file, "BML file")->required();
  plan->callback([plan_file, &exit_code] { exit_code = run_plan(*plan_file); });
}

}  // namespace dubravka::app
