#include "dubravka/render/rig.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace dubravka::render {

glm::quat to_glm(const Quat& q) {
  glm::quat r(q.w, q.x, q.y, q.z);
  float len = glm::length(r);
  return len > 1e-6f && std::isfinite(len) ? r / len : glm::quat(1, 0, 0, 0);
}
Quat from_glm(const glm::quat& q) { return Quat{q.w, q.x, q.y, q.z}; }
glm::vec3 to_glm(const Vec3& v) {
  glm::vec3 r(v.x, v.y, v.z);
  return std::isfinite(r.x + r.y + r.z) ? r : glm::vec3(0.0f);
}

glm::mat4 root_matrix(const CharacterPose& pose) {
  return glm::translate(glm::mat4(1.0f), to_glm(pose.root_position)) * glm::mat4_cast(to_glm(pose.root_rotation));
}

std::vector<glm::quat> local_rotations(const Model& model, const CharacterPose& pose) {
  std::vector<glm::quat> r(model.nodes.size());
  for (std::size_t i = 0; i < model.nodes.size(); ++i) r[i] = model.nodes[i].rotation;
  for (const auto& j : pose.joints) {
    int n = model.find_node(j.node);
    if (n >= 0) r[n] = to_glm(j.rotation);
  }
  return r;
}

void world_transforms(const Model& model, const glm::mat4& root, const std::vector<glm::quat>& rotations,
                      std::vector<glm::mat4>& out) {
  out.assign(model.nodes.size(), root);
  for (int n : model.order) {
    const Node& node = model.nodes[n];
    glm::mat4 local = glm::translate(glm::mat4(1.0f), node.translation) * glm::mat4_cast(rotations[n]);
    local = glm::scale(local, node.scale);
    out[n] = (node.parent >= 0 ? out[node.parent] : root) * local;
  }
}

void world_transforms(const Model& model, const CharacterPose& pose, std::vector<glm::mat4>& out) {
  world_transforms(model, root_matrix(pose), local_rotations(model, pose), out);
}

void morph_weights(const Model& model, const CharacterPose& pose, std::vector<std::vector<float>>& out) {
  out.resize(model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) out[m].assign(model.meshes[m].target_names.size(), 0.0f);
  for (const auto& w : pose.morphs) {
    auto it = model.morph_index.find(w.target);
    if (it == model.morph_index.end() || !std::isfinite(w.weight)) continue;
    for (auto [mesh, target] : it->second) out[mesh][target] = w.weight;
  }
}

void set_morph(CharacterPose& pose, std::string_view target, float weight) {
  for (auto& m : pose.morphs)
    if (m.target == target) {
      m.weight = weight;
      return;
    }
  pose.morphs.push_back({std::string(target), weight});
}

void set_joint(CharacterPose& pose, std::string_view node, const glm::quat& local) {
  for (auto& j : pose.joints)
    if (j.node == node) {
      j.rotation = from_glm(local);
      return;
    }
  pose.joints.push_back({std::string(node), from_glm(local)});
}

glm::quat axis_angle(const glm::vec3& axis, float degrees) {
  return glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
}

bool rotate_joint(const Model& model, CharacterPose& pose, std::string_view name, const glm::quat& delta) {
  int n = model.find_node(name);
  if (n < 0) return false;
  std::vector<glm::quat> rot = local_rotations(model, pose);
  // The parent's rotation in character space, along the chain of (posed) ancestors.
  glm::quat parent(1, 0, 0, 0);
  std::vector<int> chain;
  for (int p = model.nodes[n].parent; p >= 0; p = model.nodes[p].parent) chain.push_back(p);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) parent = parent * rot[*it];
  glm::quat local = glm::normalize(glm::inverse(parent) * delta * parent * rot[n]);
  set_joint(pose, name, local);
  return true;
}

CharacterPose relaxed_pose(const Model& model, std::string character) {
  CharacterPose pose;
  pose.character = std::move(character);
  // Bind pose is a T-pose: the left arm points to +x, the right arm to -x.
  rotate_joint(model, pose, "LeftArm", axis_angle({0, 0, 1}, -78.0f));
  rotate_joint(model, pose, "RightArm", axis_angle({0, 0, 1}, 78.0f));
  rotate_joint(model, pose, "LeftForeArm", axis_angle({1, 0, 0}, -18.0f));
  rotate_joint(model, pose, "RightForeArm", axis_angle({1, 0, 0}, -18.0f));
  return pose;
}

namespace {
// Yaw about +y (towards the character's left), then pitch up about the yawed side axis.
glm::quat yaw_pitch(float yaw_deg, float pitch_deg) {
  return axis_angle({0, 1, 0}, yaw_deg) * axis_angle({-1, 0, 0}, pitch_deg);
}
}  // namespace

void turn_head(const Model& model, CharacterPose& pose, float yaw_deg, float pitch_deg) {
  glm::quat total = yaw_pitch(yaw_deg, pitch_deg);
  glm::quat neck(1, 0, 0, 0);
  if (model.find_node("Neck") >= 0 && model.find_node("Head") >= 0) {
    neck = glm::slerp(glm::quat(1, 0, 0, 0), total, 0.3f);
    rotate_joint(model, pose, "Neck", neck);
  }
  rotate_joint(model, pose, "Head", total * glm::inverse(neck));
}

void turn_eyes(const Model& model, CharacterPose& pose, float yaw_deg, float pitch_deg) {
  for (const char* eye : {"LeftEye", "RightEye"}) rotate_joint(model, pose, eye, yaw_pitch(yaw_deg, pitch_deg));
}

}  // namespace dubravka::render
