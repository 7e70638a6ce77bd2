#pragma once
// Inverse kinematics on the standard skeleton (own small code over GLM): analytic two-bone solutions for
// arms (shoulder-elbow-wrist, the elbow hinge and the wrist within their joint limits) and legs, plus
// the body capsules that keep hands out of the body.
#include <array>

#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/realizer/motion/skeleton.hpp"

namespace dubravka::realizer::motion {

struct ArmGoal {
  glm::vec3 wrist{0.0f};        // character space
  glm::vec3 elbow_hint{0, -1, -0.3f};  // where the elbow should point, character space
  bool orient = false;          // also set the hand's orientation:
  glm::vec3 fingers{1, 0, 0};   //   finger direction
  glm::vec3 palm{0, -1, 0};     //   palm normal (the way the palm faces)
};

// Sets the upper arm, forearm (and hand when goal.orient) local rotations so the wrist reaches the goal
// (or the nearest reachable point on the line to it), given the rotations already in `pose` above the arm.
void solve_arm(const Rig& rig, Side side, const ArmGoal& goal, StandardPose& pose);
// Sets thigh, shin and foot so the ankle reaches `ankle` (character space) with the knee toward `knee_hint`
// and the foot level.
void solve_leg(const Rig& rig, Side side, const glm::vec3& ankle, const glm::vec3& knee_hint, StandardPose& pose);

// Body capsules at a pose, and pushing a point out of them.
struct PosedCapsule {
  glm::vec3 a, b;
  float radius;
};
std::vector<PosedCapsule> posed_capsules(const Rig& rig, const std::array<glm::vec3, kJointCount>& position,
                                         const std::array<glm::quat, kJointCount>& rotation);
// Distance from p to the capsule's surface (negative inside).
float capsule_distance(const PosedCapsule& c, const glm::vec3& p);
// Moves p until it is at least `clearance` outside every capsule.
glm::vec3 push_out(const std::vector<PosedCapsule>& capsules, glm::vec3 p, float clearance);

// A rotation taking frame (x0, y0) to (x1, y1): both pairs orthonormalised, x exact.
glm::quat frame_rotation(const glm::vec3& x0, const glm::vec3& y0, const glm::vec3& x1, const glm::vec3& y1);
// Limits a rotation's angle to `degrees`.
glm::quat limit_angle(const glm::quat& q, float degrees);

}  // namespace dubravka::realizer::motion
