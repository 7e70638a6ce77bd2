#include "dubravka/realizer/motion/ik.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace dubravka::realizer::motion {
namespace {

glm::vec3 any_perpendicular(const glm::vec3& v) {
  glm::vec3 a = std::abs(v.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  return glm::normalize(glm::cross(v, a));
}

// Shoulder (or hip) position and the global rotation of the joint above the chain, at the current pose.
void chain_base(const Rig& rig, const StandardPose& pose, Joint first, glm::vec3& base, glm::quat& parent_rotation) {
  std::array<glm::vec3, kJointCount> p;
  std::array<glm::quat, kJointCount> r;
  rig.forward(pose, p, r);
  base = p[index(first)];
  Joint parent = joint_parent(first);
  parent_rotation = parent == Joint::Count ? glm::quat(1, 0, 0, 0) : r[index(parent)];
}

struct TwoBone {
  glm::vec3 upper_dir, lower_dir, hinge;
  float bend;  // radians
};

TwoBone two_bone(const glm::vec3& base, glm::vec3 target, float a, float b, glm::vec3 hint, float max_bend) {
  glm::vec3 to = target - base;
  float d = glm::length(to);
  glm::vec3 w = d > 1e-6f ? to / d : glm::vec3(0, -1, 0);
  d = std::clamp(d, std::abs(a - b) + 1e-4f, (a + b) * 0.9995f);
  glm::vec3 p = hint - glm::dot(hint, w) * w;
  p = glm::length(p) > 1e-5f ? glm::normalize(p) : any_perpendicular(w);
  float cos_alpha = std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0f, 1.0f);
  float alpha = std::acos(cos_alpha);
  glm::vec3 u = std::cos(alpha) * w + std::sin(alpha) * p;
  glm::vec3 elbow = base + a * u;
  glm::vec3 f = glm::normalize(base + d * w - elbow);
  float bend = std::acos(std::clamp(glm::dot(u, f), -1.0f, 1.0f));
  if (bend > max_bend) {  // beyond the hinge's range: keep the limit (the wrist falls short)
    bend = max_bend;
  }
  glm::vec3 h = glm::cross(u, f);
  h = glm::length(h) > 1e-5f ? glm::normalize(h) : glm::normalize(glm::cross(u, p));
  return {u, f, h, bend};
}

}  // namespace

glm::quat frame_rotation(const glm::vec3& x0, const glm::vec3& y0, const glm::vec3& x1, const glm::vec3& y1) {
  auto basis = [](glm::vec3 x, glm::vec3 y) {
    x = glm::normalize(x);
    y = y - glm::dot(y, x) * x;
    y = glm::length(y) > 1e-6f ? glm::normalize(y) : any_perpendicular(x);
    return glm::mat3(x, y, glm::cross(x, y));
  };
  glm::mat3 m = basis(x1, y1) * glm::transpose(basis(x0, y0));
  return glm::normalize(glm::quat_cast(m));
}

glm::quat limit_angle(const glm::quat& q, float degrees) {
  float angle = angle_degrees(q);
  if (angle <= degrees || angle < 1e-4f) return q;
  glm::quat qq = q.w < 0 ? -q : q;
  return glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), qq, degrees / angle));
}

void solve_arm(const Rig& rig, Side side, const ArmGoal& goal, StandardPose& pose) {
  const ArmJoints& arm = arm_joints(side);
  float s = side_sign(side);
  glm::vec3 shoulder;
  glm::quat clavicle;
  chain_base(rig, pose, arm.upper, shoulder, clavicle);
  float a = glm::distance(rig.rest_position(arm.upper), rig.rest_position(arm.fore));
  float b = glm::distance(rig.rest_position(arm.fore), rig.rest_position(arm.hand));
  float max_bend = glm::radians(joint_limit_degrees(arm.fore) - 1.0f);
  TwoBone sol = two_bone(shoulder, goal.wrist, a, b, goal.elbow_hint, max_bend);
  glm::vec3 b0(s, 0, 0), h0(0, -s, 0);
  glm::quat upper_global = frame_rotation(b0, h0, sol.upper_dir, sol.hinge);
  glm::quat upper_local = limit_angle(glm::inverse(clavicle) * upper_global, joint_limit_degrees(arm.upper) - 1.0f);
  pose[arm.upper] = upper_local;
  pose[arm.fore] = glm::angleAxis(sol.bend, h0);
  if (goal.orient) {
    glm::quat fore_global = clavicle * upper_local * pose[arm.fore];
    glm::quat hand_global = frame_rotation(glm::vec3(s, 0, 0), glm::vec3(0, -1, 0), goal.fingers, goal.palm);
    pose[arm.hand] = limit_angle(glm::inverse(fore_global) * hand_global, joint_limit_degrees(arm.hand) - 1.0f);
  }
}

void solve_leg(const Rig& rig, Side side, const glm::vec3& ankle, const glm::vec3& knee_hint, StandardPose& pose) {
  const LegJoints& leg = leg_joints(side);
  if (!rig.has(leg.up) || !rig.has(leg.leg) || !rig.has(leg.foot)) return;
  glm::vec3 hip;
  glm::quat pelvis;
  chain_base(rig, pose, leg.up, hip, pelvis);
  float a = glm::distance(rig.rest_position(leg.up), rig.rest_position(leg.leg));
  float b = glm::distance(rig.rest_position(leg.leg), rig.rest_position(leg.foot));
  TwoBone sol = two_bone(hip, ankle, a, b, knee_hint, glm::radians(joint_limit_degrees(leg.leg) - 1.0f));
  glm::vec3 b0(0, -1, 0), h0(1, 0, 0);
  glm::quat upper_global = frame_rotation(b0, h0, sol.upper_dir, sol.hinge);
  glm::quat upper_local = limit_angle(glm::inverse(pelvis) * upper_global, joint_limit_degrees(leg.up) - 1.0f);
  pose[leg.up] = upper_local;
  // The knee only flexes backwards: a hinge about +x in the thigh's frame.
  glm::quat shin = glm::angleAxis(sol.bend, h0);
  // frame_rotation mapped h0 onto the bend axis; a bend that goes the other way flips the sign.
  pose[leg.leg] = shin;
  glm::quat shin_global = pelvis * upper_local * shin;
  pose[leg.foot] = limit_angle(glm::inverse(shin_global), joint_limit_degrees(leg.foot) - 1.0f);  // foot level
}

std::vector<PosedCapsule> posed_capsules(const Rig& rig, const std::array<glm::vec3, kJointCount>& position,
                                         const std::array<glm::quat, kJointCount>& rotation) {
  std::vector<PosedCapsule> out;
  out.reserve(rig.capsules().size());
  for (const Capsule& c : rig.capsules())
    out.push_back({position[index(c.a)] + rotation[index(c.a)] * c.offset_a,
                   position[index(c.b)] + rotation[index(c.b)] * c.offset_b, c.radius});
  return out;
}

float capsule_distance(const PosedCapsule& c, const glm::vec3& p) {
  glm::vec3 ab = c.b - c.a;
  float len2 = glm::dot(ab, ab);
  float t = len2 > 1e-12f ? std::clamp(glm::dot(p - c.a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::distance(p, c.a + t * ab) - c.radius;
}

glm::vec3 push_out(const std::vector<PosedCapsule>& capsules, glm::vec3 p, float clearance) {
  for (int pass = 0; pass < 10; ++pass) {
    bool moved = false;
    for (const PosedCapsule& c : capsules) {
      glm::vec3 ab = c.b - c.a;
      float len2 = glm::dot(ab, ab);
      float t = len2 > 1e-12f ? std::clamp(glm::dot(p - c.a, ab) / len2, 0.0f, 1.0f) : 0.0f;
      glm::vec3 closest = c.a + t * ab;
      glm::vec3 d = p - closest;
      float dist = glm::length(d);
      float need = c.radius + clearance;
      if (dist < need) {
        glm::vec3 n = dist > 1e-6f ? d / dist : glm::vec3(0, 0, 1);
        p = closest + n * (need + 1e-4f);
        moved = true;
      }
    }
    if (!moved) break;
  }
  return p;
}

}  // namespace dubravka::realizer::motion
