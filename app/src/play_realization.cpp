// `bml realize`'s realization (offline_realization.hpp) with the poses kept in memory: the motion engine
// fed the running behaviours and the lips at every frame.
#include "play_realization.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dubravka/core/clock.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/motion/engine.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech/mouth_channels.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"
#include "offline_realization.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::realizer;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PlayError(path + ": cannot read the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Refuses what the realizer would only answer with warnings: nothing to play.
void check_document(const std::string& path, const std::string& text) {
  ParseResult parsed = parse_bml(text, path);
  if (!parsed.malformed && !parsed.blocks.empty()) return;
  std::string why = parsed.malformed ? "not well-formed XML" : "no BML block";
  for (const Warning& w : parsed.warnings) why += "; " + w.text;
  throw PlayError(path + ": " + why);
}

// The glTF file a rig profile names: relative to the profile's folder, else to the shared assets.
std::string character_file(const std::filesystem::path& profile) {
  std::ifstream in(profile);
  if (!in) throw PlayError(profile.string() + ": cannot read the rig profile");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("gltf") || !j["gltf"].is_string())
    throw PlayError(profile.string() + ": the rig profile names no \"gltf\" character file");
  std::filesystem::path file = j["gltf"].get<std::string>();
  if (file.is_absolute()) return file.string();
  if (std::filesystem::exists(profile.parent_path() / file)) return (profile.parent_path() / file).string();
  return (shared_assets_dir() / file).string();
}

}  // namespace

Realization realize_for_playback(const std::string& bml_file, const PlayOptions& options) {
  const std::string text = read_text(bml_file);
  check_document(bml_file, text);

  Realization out;
  out.source = bml_file;
  out.fps = options.fps > 0 ? options.fps : 25;
  const std::filesystem::path profile = motion::Rig::profile_path(options.rig);
  out.character_file = character_file(profile);

  std::unique_ptr<motion::Rig> rig;
  try {
    rig = std::make_unique<motion::Rig>(motion::Rig::load(profile));
  } catch (const std::exception& e) {
    throw PlayError(e.what());
  }
  std::string lexicon_error;
  std::shared_ptr<const motion::GestureLexicon> lexicon = load_gesture_lexicon(&lexicon_error);
  if (!lexicon) throw PlayError(lexicon_error);
  motion::GazeTargets targets;
  motion::add_default_targets(targets);
  motion::MotionEngine engine(*rig, *lexicon, targets);

  VirtualClock clock{TimePoint{}};
  speech::Voice voice;
  voice.name = options.voice;
  auto cache = std::make_shared<speech::SpeechCache>();
  std::unique_ptr<SpeechTiming> timing = speech::make_speech_timing(speech::TimingMode::Exact, voice, cache, &out.warnings);
  // Gesture durations from the lexicon the engine plays, as `bml realize` plans them.
  Realizer realizer(clock, *timing, offline_options(lexicon.get()));
  realizer.add_observer([&out](const Feedback& f) {
    ++out.feedback_count;
    if (f.kind == "warningFeedback") out.warnings.push_back(f.xml);
  });
  speech::SpeechPlayer speaker(realizer, speech::SpeechPlayer::Options{voice, speech::TimingMode::Exact, true}, cache);
  engine.set_channel_source(speech::mouth_channels(speaker));

  std::map<std::string, std::size_t> span_of;  // "block:id" -> index in out.spans
  const double frame_step = 1.0 / out.fps;
  run_offline(realizer, clock, {TimedBml{bml_file, 0, text}}, Frames{out.fps, options.tail}, [&](double frame_time) {
    const std::vector<ActiveBehaviour> active = realizer.active_behaviours();
    for (const ActiveBehaviour& b : active) {
      auto [it, added] = span_of.emplace(b.block + ":" + b.id, out.spans.size());
      if (added) out.spans.push_back({b.block, b.id, std::string(type_name(b.type)), frame_time, frame_time + frame_step});
      out.spans[it->second].end = frame_time + frame_step;
    }
    engine.update(frame_time, active);
    CharacterPose pose;
    engine.to_character_pose(pose);
    out.poses.push_back(std::move(pose));
  });
  for (const std::string& w : speaker.warnings()) out.warnings.push_back(w);
  out.audio = speaker.timeline();
  return out;
}

}  // namespace dubravka::app
