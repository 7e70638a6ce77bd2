#include "pose_stream.hpp"

#include "dubravka/core/pose.hpp"
#include "dubravka/realizer/motion/engine.hpp"
#include "dubravka/realizer/realizer.hpp"
#include "dubravka/realizer/speech/mouth_channels.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"

namespace dubravka::kiosk {

using namespace dubravka::realizer;

struct PoseStream::Impl {
  Impl(Bus& bus, Clock& clock, const Realizer& realizer, const std::string& rig_name, double fps)
      : bus(bus),
        clock(clock),
        realizer(realizer),
        rig(motion::Rig::load(motion::Rig::profile_path(rig_name))),
        lexicon(motion::GestureLexicon::load(motion::GestureLexicon::default_path())),
        fps(fps > 0 ? fps : 25) {
    motion::add_default_targets(targets);
    // Where she walks: her place at the city gate, and a step toward each visitor (not onto them).
    targets.set("city.gate", {0.0f, 0.0f, 0.0f});
    targets.set("near.user.left", {0.35f, 0.0f, 0.45f});
    targets.set("near.user.right", {-0.35f, 0.0f, 0.45f});
    targets.set("near.user.both", {0.0f, 0.0f, 0.45f});
    engine = std::make_unique<motion::MotionEngine>(rig, lexicon, targets);
    // The realizer's global time 0, on the clock: where frame 0 is.
    const TimePoint now = clock.now();
    epoch = now - from_seconds(realizer.global_seconds(now));
  }

  Bus& bus;
  Clock& clock;
  const Realizer& realizer;
  motion::Rig rig;
  motion::GestureLexicon lexicon;
  motion::GazeTargets targets;
  std::unique_ptr<motion::MotionEngine> engine;
  double fps;
  TimePoint epoch;
  long frame = 0;
};

PoseStream::PoseStream(Bus& bus, Clock& clock, const Realizer& realizer, const speech::SpeechPlayer* player,
                       const std::string& rig, double fps)
    : impl_(std::make_unique<Impl>(bus, clock, realizer, rig, fps)) {
  if (player) impl_->engine->set_channel_source(speech::mouth_channels(*player));
}

PoseStream::~PoseStream() = default;

void PoseStream::advance() {
  Impl& s = *impl_;
  const double now = s.realizer.global_seconds(s.clock.now());
  if (double(s.frame) / s.fps > now) return;
  // Every frame since the last tick sees the behaviours running now: the engine evaluates each at its own
  // time, and a behaviour that ended meanwhile has already faded by its own timing.
  const std::vector<ActiveBehaviour> active = s.realizer.active_behaviours();
  for (; double(s.frame) / s.fps <= now; ++s.frame) {
    const double t = double(s.frame) / s.fps;
    s.engine->update(t, active);
    CharacterPose pose;
    s.engine->to_character_pose(pose);
    s.bus.publish(make_message(std::move(pose), "realizer", s.epoch + from_seconds(t), s.clock));
  }
}

}  // namespace dubravka::kiosk
