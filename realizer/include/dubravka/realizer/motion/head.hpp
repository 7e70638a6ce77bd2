#pragma once
// Head movements (thesis 3.5, after Brkic et al.): nod, shake and tilt with an amount and repetitions
// (each repetition smaller than the one before; the planner already lengthens the behaviour by 75% of one
// execution per repetition), peaking at the behaviour's stroke points, and head orientation
// (headDirectionShift / head action="orientation": LEFT, RIGHT, UP, DOWN, FRONT) that stays until changed.
// Output is added on top of gaze and posture, split between neck and head.
#include <vector>

#include "dubravka/realizer/motion/skeleton.hpp"
#include "dubravka/realizer/motion/timeline.hpp"

namespace dubravka::realizer::motion {

struct HeadAmplitudes {
  float nod = 22.0f, shake = 30.0f, tilt = 18.0f, orientation = 25.0f;  // degrees at amount 1
  float repeat_decay = 0.65f;                                            // amplitude factor per repetition
};

class HeadController {
 public:
  explicit HeadController(HeadAmplitudes amplitudes = {}) : amp_(amplitudes) {}
  void evaluate(double t, std::vector<Behaviour*>& live, StandardPose& pose);
  // Pitch (down +), yaw (left +), roll of the last frame's head movement, degrees.
  glm::vec3 last_offset() const { return last_; }

 private:
  HeadAmplitudes amp_;
  glm::vec3 orientation_from_{0.0f}, orientation_to_{0.0f};
  double orientation_start_ = 0, orientation_end_ = 0;
  glm::vec3 last_{0.0f};
};

}  // namespace dubravka::realizer::motion
