#pragma once
// Runs BML through the real realizer on a virtual clock and the motion engine on one rig, keeping every
// frame's standard pose, forward kinematics and rig pose.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/motion/engine.hpp"
#include "dubravka/realizer/realizer.hpp"

namespace dubravka::realizer::motion::test {

inline const Rig& rig(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Rig>> cache;
  auto& slot = cache[name];
  if (!slot) slot = std::make_unique<Rig>(Rig::load(Rig::profile_path(name)));
  return *slot;
}
inline const GestureLexicon& lexicon() {
  static const GestureLexicon lex = GestureLexicon::load(GestureLexicon::default_path());
  return lex;
}

struct Frame {
  double t = 0;
  StandardPose pose;
  std::array<glm::vec3, kJointCount> pos;  // world (root applied)
  std::array<glm::quat, kJointCount> rot;  // character space
  std::array<glm::vec3, kJointCount> local_pos;  // character space
  std::vector<ActiveBehaviour> active;
  glm::vec3 p(Joint j) const { return pos[index(j)]; }
};

inline std::string bml(const std::string& body, const std::string& id = "bml1") {
  return "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\">" + body + "</bml>";
}

class Harness {
 public:
  explicit Harness(const std::string& rig_name, bool idle = false)
      : rig_(rig(rig_name)), realizer_(clock_, speech_, options()), engine_(rig_, lexicon(), targets_) {
    add_default_targets(targets_);
    engine_.set_idle(idle);
  }
  GazeTargets& targets() { return targets_; }
  MotionEngine& engine() { return engine_; }
  Realizer& realizer() { return realizer_; }
  const Rig& rig_ref() const { return rig_; }

  void submit(const std::string& xml) { ASSERT_FALSE(realizer_.submit(xml).empty()) << xml; }
  // Steps the clock from its current time to `until` by `dt`, one frame per step.
  std::vector<Frame> run(double until, double dt) {
    std::vector<Frame> frames;
    for (; t_ <= until + 1e-9; t_ += dt) frames.push_back(step(t_));
    return frames;
  }
  Frame step(double t) {
    clock_.set(TimePoint{} + from_seconds(t));
    realizer_.update();
    Frame f;
    f.t = t;
    f.active = realizer_.active_behaviours();
    f.pose = engine_.update(t, f.active);
    rig_.forward(f.pose, f.local_pos, f.rot);
    for (std::size_t j = 0; j < kJointCount; ++j) f.pos[j] = f.pose.root_position + f.pose.root_rotation * f.local_pos[j];
    return f;
  }

 private:
  static RealizerOptions options() {
    RealizerOptions o;
    o.epoch = TimePoint{};
    return o;
  }
  const Rig& rig_;
  VirtualClock clock_{TimePoint{}};
  EstimatedSpeechTiming speech_;
  Realizer realizer_;
  GazeTargets targets_;
  MotionEngine engine_;
  double t_ = 0;
};

// Sync time of a behaviour as the realizer scheduled it (global seconds), from any frame that lists it.
inline double sync_time(const std::vector<Frame>& frames, const std::string& id, const std::string& sync) {
  for (const Frame& f : frames)
    for (const ActiveBehaviour& a : f.active)
      if (a.id == id)
        for (const PlannedSync& s : a.syncs)
          if (s.name == sync) return s.time;
  ADD_FAILURE() << "no sync " << id << ":" << sync;
  return 0;
}

// Where a joint's forward axis (+z of the standard frame) points, as yaw (left +) and pitch (down +), degrees.
inline glm::vec2 forward_angles(const glm::quat& global) {
  glm::vec3 f = global * glm::vec3(0, 0, 1);
  return {glm::degrees(std::atan2(f.x, f.z)), -glm::degrees(std::atan2(f.y, std::hypot(f.x, f.z)))};
}

}  // namespace dubravka::realizer::motion::test
