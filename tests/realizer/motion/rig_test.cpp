// Rig profiles: both characters load, the standard skeleton sits on their T-pose, the output is glTF node
// rotations and morph weights, and bad profiles are reported with file and reason.
#include <filesystem>
#include <fstream>

#include "dubravka/core/paths.hpp"
#include "motion_test_support.hpp"

namespace dubravka::realizer::motion::test {
namespace {

TEST(Rig, BothProfilesMapTheStandardSkeleton) {
  for (const char* name : {"dubravka", "robot_expressive"}) {
    const Rig& r = rig(name);
    EXPECT_EQ(r.character(), name);
    for (Joint j : {Joint::Hips, Joint::Spine, Joint::Neck, Joint::Head, Joint::LeftUpperArm, Joint::LeftForeArm, Joint::LeftHand,
                    Joint::RightUpperArm, Joint::RightForeArm, Joint::RightHand, Joint::LeftUpLeg, Joint::RightLeg})
      EXPECT_TRUE(r.has(j)) << name << " " << joint_name(j);
    // The corrected rest is a T-pose: arms point sideways, legs down.
    for (Side s : {Side::Left, Side::Right}) {
      const ArmJoints& a = arm_joints(s);
      glm::vec3 upper = glm::normalize(r.rest_position(a.fore) - r.rest_position(a.upper));
      glm::vec3 fore = glm::normalize(r.rest_position(a.hand) - r.rest_position(a.fore));
      EXPECT_GT(upper.x * side_sign(s), 0.999f) << name;
      EXPECT_GT(fore.x * side_sign(s), 0.999f) << name;
    }
    EXPECT_GT(r.measures().arm, 0.1f * r.measures().height) << name;
  }
  EXPECT_TRUE(rig("dubravka").has(Joint::LeftEye));
  EXPECT_FALSE(rig("robot_expressive").has(Joint::LeftEye));
}

TEST(Rig, IdentityPoseKeepsRestAndTurningTheHeadTurnsItsNode) {
  const Rig& r = rig("dubravka");
  StandardPose pose;
  std::array<glm::vec3, kJointCount> p;
  std::array<glm::quat, kJointCount> q;
  r.forward(pose, p, q);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_LT(glm::distance(p[j], r.rest_position(static_cast<Joint>(j))), 1e-5f);
  CharacterPose rest, turned;
  r.to_character_pose(pose, 0, rest);
  pose[Joint::Head] = rot_y(30);
  r.to_character_pose(pose, 0, turned);
  ASSERT_EQ(rest.joints.size(), turned.joints.size());
  int changed = 0;
  for (std::size_t i = 0; i < rest.joints.size(); ++i) {
    const Quat& a = rest.joints[i].rotation;
    const Quat& b = turned.joints[i].rotation;
    float dot = std::abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
    if (dot < 0.999f) {
      ++changed;
      EXPECT_NEAR(glm::degrees(2 * std::acos(std::min(dot, 1.0f))), 30.0f, 0.1f) << rest.joints[i].node;
      EXPECT_EQ(rest.joints[i].node, "Head");
    }
  }
  EXPECT_EQ(changed, 1);
  // The eyes are children of the head: their local rotations do not change, so they turn with it.
}

TEST(Rig, ChannelsBecomeMorphWeightsThatSaturate) {
  const Rig& r = rig("dubravka");
  StandardPose pose;
  pose.channels[au_channel(12)] = 0.5f;
  CharacterPose out;
  r.to_character_pose(pose, 0, out);
  float w = 0;
  for (const MorphWeight& m : out.morphs)
    if (m.target == "h_expressions.LsmileClose_h") w = m.weight;
  EXPECT_NEAR(w, 0.5f * r.channel_morph_weight(au_channel(12), "h_expressions.LsmileClose_h"), 1e-5f);
  // Two channels on one morph never exceed 1.
  pose.channels[au_channel(43)] = 1.0f;
  pose.channels[au_channel(45)] = 1.0f;
  r.to_character_pose(pose, 0, out);
  for (const MorphWeight& m : out.morphs) EXPECT_LE(m.weight, 1.0f);
  nlohmann::json j = out;
  CharacterPose back = j.get<CharacterPose>();
  EXPECT_EQ(back.morphs.size(), out.morphs.size());
  EXPECT_EQ(back.joints.size(), out.joints.size());
}

TEST(Rig, BadProfilesNameTheFileAndTheReason) {
  auto expect_error = [](const std::string& text, const std::string& part) {
    try {
      Rig::from_profile_text(text, project_dir() / "assets" / "rigs", "test.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const RigError& e) {
      EXPECT_NE(std::string(e.what()).find("test.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  std::string glb = "\"gltf\": \"characters/dubravka/dubravka.glb\"";
  expect_error("{", "not a JSON object");
  expect_error("{\"character\": \"x\"}", "gltf");
  expect_error("{\"character\": \"x\", \"gltf\": \"nowhere.glb\", \"joints\": {}}", "nowhere.glb");
  expect_error("{\"character\": \"x\", " + glb + ", \"joints\": {\"Elbow\": \"Hips\"}}", "not a standard joint");
  expect_error("{\"character\": \"x\", " + glb + ", \"joints\": {\"Hips\": \"NoSuchNode\"}}", "NoSuchNode");
  expect_error("{\"character\": \"x\", " + glb + ", \"joints\": {\"Hips\": \"Hips\"}}", "must be mapped");
  std::ifstream in(Rig::profile_path("dubravka"));
  std::string good((std::istreambuf_iterator<char>(in)), {});
  std::string bad = good;
  bad.replace(bad.find("h_expressions.RsmileClose_h"), 27, "h_expressions.NoSmile_h");
  expect_error(bad, "NoSmile");
  bad = good;
  bad.replace(bad.find("\"AU12\""), 6, "\"AU99x\"");
  expect_error(bad, "AU99x");
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
