#pragma once
// realizer.pose: one character's pose at one moment, the value the realizer makes and render draws.
// Joints and morph targets are named as in the character's own glTF file (the realizer's rig profile has
// already mapped its standard skeleton and face channels onto them), so render needs to know nothing of
// BML, FACS or rig profiles.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace dubravka {

struct Vec3 {
  float x = 0, y = 0, z = 0;
};
struct Quat {  // unit quaternion, w first
  float w = 1, x = 0, y = 0, z = 0;
};

// The local rotation of one glTF node, replacing its rest rotation. Nodes not listed keep their rest pose.
struct JointRotation {
  std::string node;
  Quat rotation;
};
// The weight of one morph target, by its name in the mesh's targetNames (all meshes that have a target of
// that name get the weight). Targets not listed are 0.
struct MorphWeight {
  std::string target;
  float weight = 0;
};
// A standard face channel (FACS action unit such as "AU12", or a viseme such as "viseme_PP") before the rig
// mapping; carried for inspection and tests, render ignores it.
struct ChannelWeight {
  std::string channel;
  float weight = 0;
};

struct CharacterPose {
  static constexpr std::string_view kType = "realizer.pose";
  std::string character;         // character id, e.g. "dubravka"
  double time = 0.0;             // seconds on the realizer's timeline
  Vec3 root_position;            // metres, glTF axes (y up, the character faces +z at rest)
  Quat root_rotation;
  std::vector<JointRotation> joints;
  std::vector<MorphWeight> morphs;
  std::vector<ChannelWeight> channels;
};
void to_json(nlohmann::json& j, const Vec3& v);
void from_json(const nlohmann::json& j, Vec3& v);
void to_json(nlohmann::json& j, const Quat& q);
void from_json(const nlohmann::json& j, Quat& q);
void to_json(nlohmann::json& j, const CharacterPose& p);
void from_json(const nlohmann::json& j, CharacterPose& p);

}  // namespace dubravka
