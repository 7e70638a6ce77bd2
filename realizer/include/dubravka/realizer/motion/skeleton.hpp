#pragma once
// The character-independent humanoid: a standard joint set and a standard face channel set.
//
// Every standard joint has a frame aligned with the character's axes in its T-pose (x = the character's
// left, y = up, z = forward, as glTF places a character facing +z). A StandardPose holds each joint's
// rotation relative to its standard parent in those frames, so identity everywhere is the T-pose on every
// rig, and "turn the head 20 degrees left" is the same rotation on every rig. A rig profile (rig.hpp)
// maps the joints and channels onto one glTF character.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace dubravka::realizer::motion {

enum class Joint : std::uint8_t {
  Hips, Spine, Spine1, Spine2, Neck, Head, LeftEye, RightEye,
  LeftShoulder, LeftUpperArm, LeftForeArm, LeftHand,
  LeftThumb1, LeftThumb2, LeftThumb3, LeftIndex1, LeftIndex2, LeftIndex3, LeftMiddle1, LeftMiddle2, LeftMiddle3,
  LeftRing1, LeftRing2, LeftRing3, LeftPinky1, LeftPinky2, LeftPinky3,
  RightShoulder, RightUpperArm, RightForeArm, RightHand,
  RightThumb1, RightThumb2, RightThumb3, RightIndex1, RightIndex2, RightIndex3, RightMiddle1, RightMiddle2, RightMiddle3,
  RightRing1, RightRing2, RightRing3, RightPinky1, RightPinky2, RightPinky3,
  LeftUpLeg, LeftLeg, LeftFoot, LeftToe, RightUpLeg, RightLeg, RightFoot, RightToe,
  Count
};
inline constexpr std::size_t kJointCount = static_cast<std::size_t>(Joint::Count);
constexpr std::size_t index(Joint j) { return static_cast<std::size_t>(j); }

std::string_view joint_name(Joint j);
std::optional<Joint> joint_by_name(std::string_view name);
// The standard parent (Hips has none: returns Joint::Count).
Joint joint_parent(Joint j);
// Largest rotation angle (degrees) of the joint's local rotation that a pose may use.
float joint_limit_degrees(Joint j);

enum class Side : std::uint8_t { Left, Right };
// The arm and finger joints of one side: shoulder (clavicle), upper arm, forearm, hand.
struct ArmJoints {
  Joint clavicle, upper, fore, hand;
  Joint fingers[5][3];  // thumb, index, middle, ring, pinky; base to tip
};
const ArmJoints& arm_joints(Side side);
struct LegJoints {
  Joint up, leg, foot, toe;
};
const LegJoints& leg_joints(Side side);
inline float side_sign(Side s) { return s == Side::Left ? 1.0f : -1.0f; }  // +x is the character's left

// Standard face channels: FACS action units AU1..AU46 (the thesis's set and the rest of 1-46) and visemes.
// Channel ids are dense indices; channel_name / channel_by_name convert ("AU12", "viseme_PP").
inline constexpr std::size_t kAuCount = 46;  // AU1..AU46 at ids 0..45
inline constexpr std::size_t kVisemeBase = kAuCount;
inline constexpr std::size_t kChannelCount = kAuCount + 15;
inline constexpr std::size_t au_channel(int au) { return static_cast<std::size_t>(au - 1); }
std::string_view channel_name(std::size_t channel);
std::optional<std::size_t> channel_by_name(std::string_view name);
// The AUs the face model realises (thesis: AU1, 2, 4-32, 38, 39, 43, 45, 46).
bool supported_au(int au);

struct StandardPose {
  std::array<glm::quat, kJointCount> rotation;  // local, in standard frames
  glm::vec3 root_position{0.0f};                 // character units, world (glTF) axes
  glm::quat root_rotation{1, 0, 0, 0};
  std::array<float, kChannelCount> channels{};   // 0..1

  StandardPose() { rotation.fill(glm::quat(1, 0, 0, 0)); }
  glm::quat& operator[](Joint j) { return rotation[index(j)]; }
  const glm::quat& operator[](Joint j) const { return rotation[index(j)]; }
};

// Small rotation helpers (angles in degrees; axes in the standard frame).
glm::quat rot_x(float degrees);  // pitch: positive tips the face down
glm::quat rot_y(float degrees);  // yaw: positive turns toward the character's left
glm::quat rot_z(float degrees);  // roll: positive tips the top toward the character's right
float angle_degrees(const glm::quat& q);  // total rotation angle, 0..180

}  // namespace dubravka::realizer::motion
