// Pose evaluation: joint rotations replace rest rotations, character-space turns, morph weights by name.
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

glm::vec3 position(const std::vector<glm::mat4>& w, int node) { return glm::vec3(w[node][3]); }

// The direction a head points: from the Head joint to the midpoint between the eyes, flattened.
glm::vec3 face_direction(const Model& m, const CharacterPose& pose) {
  std::vector<glm::mat4> w;
  world_transforms(m, pose, w);
  glm::vec3 eyes = 0.5f * (position(w, m.find_node("LeftEye")) + position(w, m.find_node("RightEye")));
  return glm::normalize(eyes - position(w, m.find_node("Head")));
}

TEST(RenderRig, RestPoseWithoutJoints) {
  auto m = test::dubravka();
  CharacterPose empty;
  std::vector<glm::quat> r = local_rotations(*m, empty);
  for (std::size_t i = 0; i < m->nodes.size(); ++i) EXPECT_EQ(r[i], m->nodes[i].rotation);
  // Unknown names are ignored.
  empty.joints.push_back({"NoSuchJoint", Quat{0, 1, 0, 0}});
  EXPECT_EQ(local_rotations(*m, empty), r);
}

TEST(RenderRig, RootTransformMovesEverything) {
  auto m = test::dubravka();
  CharacterPose a, b;
  b.root_position = Vec3{1, 0, -2};
  std::vector<glm::mat4> wa, wb;
  world_transforms(*m, a, wa);
  world_transforms(*m, b, wb);
  int head = m->find_node("Head");
  glm::vec3 d = position(wb, head) - position(wa, head);
  EXPECT_NEAR(d.x, 1, 1e-4);
  EXPECT_NEAR(d.z, -2, 1e-4);
}

TEST(RenderRig, HeadYawTurnsTowardsTheCharactersLeft) {
  auto m = test::dubravka();
  CharacterPose pose;
  glm::vec3 rest = face_direction(*m, pose);
  EXPECT_GT(rest.z, 0.5f);  // facing +z
  turn_head(*m, pose, 40.0f, 0.0f);
  glm::vec3 turned = face_direction(*m, pose);
  float yaw_rest = std::atan2(rest.x, rest.z), yaw = std::atan2(turned.x, turned.z);
  EXPECT_NEAR(glm::degrees(yaw - yaw_rest), 40.0f, 1.0f);
  CharacterPose up;
  turn_head(*m, up, 0.0f, 20.0f);
  glm::vec3 pitched = face_direction(*m, up);
  EXPECT_NEAR(glm::degrees(std::asin(pitched.y) - std::asin(rest.y)), 20.0f, 1.5f);
}

TEST(RenderRig, EyesTurnAboutTheirOwnCentres) {
  auto m = test::dubravka();
  CharacterPose pose;
  std::vector<glm::mat4> before, after;
  world_transforms(*m, pose, before);
  turn_eyes(*m, pose, 25.0f, 0.0f);
  world_transforms(*m, pose, after);
  int eye = m->find_node("LeftEye"), tip = m->find_node("LeftEye_end");
  ASSERT_GE(tip, 0);
  EXPECT_LT(glm::length(position(after, eye) - position(before, eye)), 1e-5f);  // the pivot stays
  // The eye bone's direction turns by 25 degrees about the vertical.
  glm::vec3 d0 = position(before, tip) - position(before, eye), d1 = position(after, tip) - position(after, eye);
  EXPECT_NEAR(glm::degrees(std::atan2(d1.x, d1.z) - std::atan2(d0.x, d0.z)), 25.0f, 0.5f);
  EXPECT_NEAR(d1.y, d0.y, 1e-5f);
}

TEST(RenderRig, MorphWeightsByName) {
  auto m = test::dubravka();
  CharacterPose pose;
  set_morph(pose, "h_expressions.RsmileOpen_h", 0.7f);
  set_morph(pose, "h_expressions.RsmileOpen_h", 0.8f);  // replaces
  set_morph(pose, "not_a_morph", 1.0f);
  std::vector<std::vector<float>> w;
  morph_weights(*m, pose, w);
  auto hit = m->morph_index.at("h_expressions.RsmileOpen_h")[0];
  EXPECT_FLOAT_EQ(w[hit.first][hit.second], 0.8f);
  float total = 0;
  for (const auto& mesh : w)
    for (float x : mesh) total += x;
  EXPECT_FLOAT_EQ(total, 0.8f);
}

TEST(RenderRig, FramingPresetsNest) {
  auto m = test::dubravka();
  CharacterPose pose = test::neutral_pose(*m);
  Camera full = frame_character(*m, pose, Framing::FullBody, 16.0f / 9.0f);
  Camera upper = frame_character(*m, pose, Framing::UpperBody, 16.0f / 9.0f);
  Camera face = frame_character(*m, pose, Framing::Face, 16.0f / 9.0f);
  EXPECT_GT(full.position.z, upper.position.z);
  EXPECT_GT(upper.position.z, face.position.z);
  EXPECT_GT(face.target.y, 1.45f);  // at eye height
  EXPECT_EQ(parse_framing("upper"), Framing::UpperBody);
  EXPECT_FALSE(parse_framing("sideways"));
}

}  // namespace
}  // namespace dubravka::render
