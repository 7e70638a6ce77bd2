#include "dubravka/realizer/motion/skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dubravka/core/face_channels.hpp"

namespace dubravka::realizer::motion {
namespace {

constexpr std::array<std::string_view, kJointCount> kNames = {
    "Hips", "Spine", "Spine1", "Spine2", "Neck", "Head", "LeftEye", "RightEye",
    "LeftShoulder", "LeftUpperArm", "LeftForeArm", "LeftHand",
    "LeftThumb1", "LeftThumb2", "LeftThumb3", "LeftIndex1", "LeftIndex2", "LeftIndex3", "LeftMiddle1", "LeftMiddle2",
    "LeftMiddle3", "LeftRing1", "LeftRing2", "LeftRing3", "LeftPinky1", "LeftPinky2", "LeftPinky3",
    "RightShoulder", "RightUpperArm", "RightForeArm", "RightHand",
    "RightThumb1", "RightThumb2", "RightThumb3", "RightIndex1", "RightIndex2", "RightIndex3", "RightMiddle1",
    "RightMiddle2", "RightMiddle3", "RightRing1", "RightRing2", "RightRing3", "RightPinky1", "RightPinky2", "RightPinky3",
    "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe", "RightUpLeg", "RightLeg", "RightFoot", "RightToe"};

constexpr Joint J(std::size_t i) { return static_cast<Joint>(i); }

std::array<Joint, kJointCount> make_parents() {
  std::array<Joint, kJointCount> p{};
  p.fill(Joint::Count);
  auto set = [&](Joint c, Joint parent) { p[index(c)] = parent; };
  set(Joint::Spine, Joint::Hips);
  set(Joint::Spine1, Joint::Spine);
  set(Joint::Spine2, Joint::Spine1);
  set(Joint::Neck, Joint::Spine2);
  set(Joint::Head, Joint::Neck);
  set(Joint::LeftEye, Joint::Head);
  set(Joint::RightEye, Joint::Head);
  for (Side s : {Side::Left, Side::Right}) {
    const ArmJoints& a = arm_joints(s);
    set(a.clavicle, Joint::Spine2);
    set(a.upper, a.clavicle);
    set(a.fore, a.upper);
    set(a.hand, a.fore);
    for (auto& finger : a.fingers) {
      set(finger[0], a.hand);
      set(finger[1], finger[0]);
      set(finger[2], finger[1]);
    }
    const LegJoints& l = leg_joints(s);
    set(l.up, Joint::Hips);
    set(l.leg, l.up);
    set(l.foot, l.leg);
    set(l.toe, l.foot);
  }
  return p;
}

ArmJoints make_arm(std::size_t base) {
  ArmJoints a{J(base), J(base + 1), J(base + 2), J(base + 3), {}};
  for (std::size_t f = 0; f < 5; ++f)
    for (std::size_t k = 0; k < 3; ++k) a.fingers[f][k] = J(base + 4 + f * 3 + k);
  return a;
}

}  // namespace

std::string_view joint_name(Joint j) { return j == Joint::Count ? "" : kNames[index(j)]; }

std::optional<Joint> joint_by_name(std::string_view name) {
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (kNames[i] == name) return J(i);
  return std::nullopt;
}

Joint joint_parent(Joint j) {
  static const std::array<Joint, kJointCount> parents = make_parents();
  return j == Joint::Count ? Joint::Count : parents[index(j)];
}

float joint_limit_degrees(Joint j) {
  switch (j) {
    case Joint::Hips: return 45;
    case Joint::Spine: case Joint::Spine1: case Joint::Spine2: return 30;
    case Joint::Neck: return 45;
    case Joint::Head: return 60;
    case Joint::LeftEye: case Joint::RightEye: return 45;
    case Joint::LeftShoulder: case Joint::RightShoulder: return 30;
    case Joint::LeftUpperArm: case Joint::RightUpperArm: return 170;
    case Joint::LeftForeArm: case Joint::RightForeArm: return 150;
    case Joint::LeftHand: case Joint::RightHand: return 95;
    case Joint::LeftUpLeg: case Joint::RightUpLeg: return 110;
    case Joint::LeftLeg: case Joint::RightLeg: return 140;
    case Joint::LeftFoot: case Joint::RightFoot: return 50;
    case Joint::LeftToe: case Joint::RightToe: return 50;
    default: return 110;  // finger joints
  }
}

const ArmJoints& arm_joints(Side side) {
  static const ArmJoints left = make_arm(index(Joint::LeftShoulder));
  static const ArmJoints right = make_arm(index(Joint::RightShoulder));
  return side == Side::Left ? left : right;
}

const LegJoints& leg_joints(Side side) {
  static const LegJoints left{Joint::LeftUpLeg, Joint::LeftLeg, Joint::LeftFoot, Joint::LeftToe};
  static const LegJoints right{Joint::RightUpLeg, Joint::RightLeg, Joint::RightFoot, Joint::RightToe};
  return side == Side::Left ? left : right;
}

std::string_view channel_name(std::size_t channel) {
  static const std::array<std::string, kAuCount> au_names = [] {
    std::array<std::string, kAuCount> n;
    for (std::size_t i = 0; i < kAuCount; ++i) n[i] = "AU" + std::to_string(i + 1);
    return n;
  }();
  if (channel < kAuCount) return au_names[channel];
  if (channel < kChannelCount) return face::kVisemes[channel - kVisemeBase];
  return "";
}

std::optional<std::size_t> channel_by_name(std::string_view name) {
  for (std::size_t i = 0; i < kChannelCount; ++i)
    if (channel_name(i) == name) return i;
  return std::nullopt;
}

bool supported_au(int au) {
  return au == 1 || au == 2 || (au >= 4 && au <= 32) || au == 38 || au == 39 || au == 43 || au == 45 || au == 46;
}

glm::quat rot_x(float d) { return glm::angleAxis(glm::radians(d), glm::vec3(1, 0, 0)); }
glm::quat rot_y(float d) { return glm::angleAxis(glm::radians(d), glm::vec3(0, 1, 0)); }
glm::quat rot_z(float d) { return glm::angleAxis(glm::radians(d), glm::vec3(0, 0, 1)); }

float angle_degrees(const glm::quat& q) {
  float w = std::clamp(std::abs(q.w) / std::max(glm::length(q), 1e-12f), 0.0f, 1.0f);
  return glm::degrees(2.0f * std::acos(w));
}

}  // namespace dubravka::realizer::motion
