// A loaded rig at work: rest-pose globals, the order its joints are posed in, face channels to morph
// weights, and a standard pose turned into the character's own node transforms.
#include "dubravka/realizer/motion/rig.hpp"

#include <algorithm>
#include <string>

namespace dubravka::realizer::motion {

void Rig::compute_rest_globals() {
  rest_rot_.assign(nodes_.size(), glm::quat(1, 0, 0, 0));
  rest_pos_.assign(nodes_.size(), glm::vec3(0));
  std::vector<glm::vec3> scale(nodes_.size(), glm::vec3(1));
  for (int n : order_) {
    const GltfNode& node = nodes_[n];
    if (node.parent < 0) {
      rest_rot_[n] = node.rotation;
      rest_pos_[n] = node.translation;
      scale[n] = node.scale;
    } else {
      rest_rot_[n] = rest_rot_[node.parent] * node.rotation;
      rest_pos_[n] = rest_pos_[node.parent] + rest_rot_[node.parent] * (scale[node.parent] * node.translation);
      scale[n] = scale[node.parent] * node.scale;
    }
  }
}

void Rig::finish(const std::string& source) {
  (void)source;
  std_ancestor_.assign(nodes_.size(), -1);
  std::vector<int> joint_at(nodes_.size(), -1);
  for (std::size_t j = 0; j < kJointCount; ++j)
    if (std_node_[j] >= 0) joint_at[std_node_[j]] = static_cast<int>(j);
  for (auto& [node, joint] : followers_) joint_at[node] = static_cast<int>(index(joint));
  for (int n : order_) {
    int parent = nodes_[n].parent;
    std_ancestor_[n] = joint_at[n] >= 0 ? joint_at[n] : parent >= 0 ? std_ancestor_[parent] : -1;
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    Joint joint = static_cast<Joint>(j);
    Joint parent = joint_parent(joint);
    if (std_node_[j] >= 0) std_rest_pos_[j] = rest_pos_[std_node_[j]];
    else std_rest_pos_[j] = parent == Joint::Count ? glm::vec3(0) : std_rest_pos_[index(parent)];
    std_offset_[j] = parent == Joint::Count ? std_rest_pos_[j] : std_rest_pos_[j] - std_rest_pos_[index(parent)];
  }
  if (has(Joint::LeftEye) && has(Joint::RightEye))
    eye_offset_ = 0.5f * (rest_position(Joint::LeftEye) + rest_position(Joint::RightEye)) - rest_position(Joint::Head);
  BodyMeasures& m = measures_;
  auto d = [&](Joint a, Joint b) { return glm::distance(rest_position(a), rest_position(b)); };
  m.upper_arm = 0.5f * (d(Joint::LeftUpperArm, Joint::LeftForeArm) + d(Joint::RightUpperArm, Joint::RightForeArm));
  m.fore_arm = 0.5f * (d(Joint::LeftForeArm, Joint::LeftHand) + d(Joint::RightForeArm, Joint::RightHand));
  m.arm = m.upper_arm + m.fore_arm;
  m.hand = has(Joint::LeftMiddle1) ? 1.9f * d(Joint::LeftHand, Joint::LeftMiddle1) : 0.35f * m.arm;
  m.hand_radius = 0.25f * m.hand;
  m.shoulder_width = d(Joint::LeftUpperArm, Joint::RightUpperArm);
  float top = rest_position(Joint::Head).y + 1.5f * eye_offset_.y;
  m.height = top;
  m.leg = has(Joint::LeftUpLeg) && has(Joint::LeftFoot) ? d(Joint::LeftUpLeg, Joint::LeftLeg) + d(Joint::LeftLeg, Joint::LeftFoot)
                                                        : 0.5f * top;
}

float Rig::channel_morph_weight(std::size_t channel, std::string_view morph) const {
  for (std::size_t m = 0; m < morph_names_.size(); ++m)
    if (morph_names_[m] == morph)
      for (const MorphTerm& t : morph_terms_[m])
        if (t.channel == channel) return t.weight;
  return 0;
}

bool Rig::channel_mapped(std::size_t channel) const { return channel < kChannelCount && channel_mapped_[channel]; }

void Rig::forward(const StandardPose& pose, std::array<glm::vec3, kJointCount>& position,
                  std::array<glm::quat, kJointCount>& rotation) const {
  for (std::size_t j = 0; j < kJointCount; ++j) {  // enum order lists parents before children
    Joint parent = joint_parent(static_cast<Joint>(j));
    if (parent == Joint::Count) {
      rotation[j] = pose.rotation[j];
      position[j] = std_rest_pos_[j];
    } else {
      std::size_t p = index(parent);
      rotation[j] = rotation[p] * pose.rotation[j];
      position[j] = position[p] + rotation[p] * std_offset_[j];
    }
  }
}

void Rig::to_character_pose(const StandardPose& pose, double time, CharacterPose& out) const {
  std::array<glm::quat, kJointCount> global;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    Joint parent = joint_parent(static_cast<Joint>(j));
    global[j] = parent == Joint::Count ? pose.rotation[j] : global[index(parent)] * pose.rotation[j];
  }
  auto carried = [&](int node) {  // the standard rotation that carries a node
    int a = node >= 0 ? std_ancestor_[node] : -1;
    return a >= 0 ? global[a] : glm::quat(1, 0, 0, 0);
  };
  out.character = character_;
  out.time = time;
  out.root_position = {pose.root_position.x, pose.root_position.y, pose.root_position.z};
  out.root_rotation = {pose.root_rotation.w, pose.root_rotation.x, pose.root_rotation.y, pose.root_rotation.z};
  out.joints.resize(0);
  auto emit = [&](int n, const glm::quat& g) {
    int parent = nodes_[n].parent;
    glm::quat gp = parent >= 0 ? carried(parent) * rest_rot_[parent] : glm::quat(1, 0, 0, 0);
    glm::quat local = glm::normalize(glm::inverse(gp) * g);
    out.joints.push_back({nodes_[n].name, {local.w, local.x, local.y, local.z}});
  };
  for (std::size_t j = 0; j < kJointCount; ++j)
    if (std_node_[j] >= 0) emit(std_node_[j], global[j] * rest_rot_[std_node_[j]]);
  for (auto& [node, joint] : followers_) emit(node, global[index(joint)] * rest_rot_[node]);
  for (const NodeTerm& t : node_terms_) {
    float w = std::clamp(pose.channels[t.channel], 0.0f, 1.0f);
    if (w <= 0) continue;
    glm::quat delta = glm::slerp(glm::quat(1, 0, 0, 0), t.full, w);
    emit(t.node, carried(t.node) * delta * rest_rot_[t.node]);
  }
  out.morphs.resize(0);
  for (std::size_t m = 0; m < morph_names_.size(); ++m) {
    float keep = 1.0f;  // 1 - prod(1 - c): overlapping channels saturate smoothly instead of overshooting
    for (const MorphTerm& t : morph_terms_[m]) keep *= 1.0f - std::clamp(t.weight * pose.channels[t.channel], 0.0f, 1.0f);
    float w = 1.0f - keep;
    if (w > 1e-4f) out.morphs.push_back({morph_names_[m], w});
  }
  out.channels.resize(0);
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (pose.channels[c] > 1e-4f) out.channels.push_back({std::string(channel_name(c)), pose.channels[c]});
}

}  // namespace dubravka::realizer::motion
