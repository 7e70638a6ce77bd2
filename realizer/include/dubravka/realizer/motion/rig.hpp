#pragma once
// A rig: one glTF character with its rig profile (assets/rigs/<name>.json), which maps the standard
// skeleton and face channels (skeleton.hpp) onto the character's own nodes and morph targets.
//
// The profile names, for each standard joint, the glTF node that plays it; optional rest-pose
// corrections ("auto" swings a limb of a non-T-pose bind pose onto the standard T-pose direction, or
// Euler degrees); for each face channel, a weighted list of morph targets or node rotations; the body
// capsules used to keep the hands out of the body; and the eye centre when the rig has no eye joints.
// A new character needs only a new profile. See realizer/motion/README.md for the format.
#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/core/pose.hpp"
#include "dubravka/realizer/motion/skeleton.hpp"

namespace dubravka::realizer::motion {

// A bad profile or glTF file: the message names the file and the reason.
struct RigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Capsule {
  std::string name;
  Joint a = Joint::Hips, b = Joint::Hips;
  glm::vec3 offset_a{0.0f}, offset_b{0.0f};  // character axes at rest, carried by the joint
  float radius = 0.1f;
};

// Body dimensions measured on the rest pose (character units, glTF metres).
struct BodyMeasures {
  float upper_arm = 0.28f, fore_arm = 0.25f, arm = 0.53f;  // arm = upper + fore (shoulder to wrist)
  float hand = 0.18f;        // wrist to finger tips
  float hand_radius = 0.045f;
  float shoulder_width = 0.32f;
  float height = 1.7f;
  float leg = 0.9f;          // hip joint to ankle
};

struct GltfNode {
  std::string name;
  int parent = -1;
  glm::vec3 translation{0.0f};
  glm::quat rotation{1, 0, 0, 0};  // rest local rotation (after the profile's corrections)
  glm::vec3 scale{1.0f};
  bool skin_joint = false;
};

class Rig {
 public:
  // Reads a profile and the glTF file it names (relative paths: against the profile's folder, then
  // shared_assets_dir()). Throws RigError naming the file and the reason.
  static Rig load(const std::filesystem::path& profile);
  // The same from profile text; `glb` overrides the character file the profile names when not empty.
  static Rig from_profile_text(std::string_view profile_json, const std::filesystem::path& base_dir,
                               const std::string& source_name, const std::filesystem::path& glb = {});
  // Resolves "dubravka" to <project>/assets/rigs/dubravka.json; a path is used as it is.
  static std::filesystem::path profile_path(const std::string& name_or_path);

  const std::string& character() const { return character_; }
  const std::vector<GltfNode>& nodes() const { return nodes_; }
  int node_of(Joint j) const { return std_node_[index(j)]; }
  bool has(Joint j) const { return node_of(j) >= 0; }
  const std::vector<std::string>& morph_names() const { return morph_names_; }
  const BodyMeasures& measures() const { return measures_; }
  const std::vector<Capsule>& capsules() const { return capsules_; }
  // The relaxed standing pose: how far the arms hang down from the T-pose and the elbows bend (degrees).
  float arm_down() const { return arm_down_; }
  float elbow_bend() const { return elbow_bend_; }
  // Rest (T-pose) position of a standard joint in character space; unmapped joints sit on their parent.
  glm::vec3 rest_position(Joint j) const { return std_rest_pos_[index(j)]; }
  // Midpoint between the eyes at rest, carried by the head.
  glm::vec3 eye_centre_offset() const { return eye_offset_; }  // from the head joint
  // Weight of `morph` that channel `c` contributes at full strength (0 when it does not).
  float channel_morph_weight(std::size_t channel, std::string_view morph) const;
  bool channel_mapped(std::size_t channel) const;

  // Global (character space, root not applied) positions and rotations of every standard joint.
  void forward(const StandardPose& pose, std::array<glm::vec3, kJointCount>& position,
               std::array<glm::quat, kJointCount>& rotation) const;
  // The pose as glTF node rotations and morph weights for the renderer.
  void to_character_pose(const StandardPose& pose, double time, CharacterPose& out) const;

 private:
  struct MorphTerm {
    std::size_t channel;
    float weight;
  };
  struct NodeTerm {
    int node;
    std::size_t channel;
    glm::quat full;  // character-space rotation at weight 1
  };
  static Rig parse(std::string_view text, const std::filesystem::path& base_dir, const std::string& source,
                   const std::filesystem::path& glb);
  void finish(const std::string& source);
  void compute_rest_globals();

  std::string character_;
  std::vector<GltfNode> nodes_;
  std::vector<int> order_;  // parents before children
  std::vector<glm::quat> rest_rot_;  // global rest rotations of nodes
  std::vector<glm::vec3> rest_pos_;
  std::vector<int> std_ancestor_;    // nearest standard joint at or above each node, as Joint index; -1 none
  std::array<int, kJointCount> std_node_{};
  std::vector<std::pair<int, Joint>> followers_;  // extra nodes that turn with a standard joint
  std::array<glm::vec3, kJointCount> std_rest_pos_{};
  std::array<glm::vec3, kJointCount> std_offset_{};  // from the standard parent, character axes
  std::vector<std::string> morph_names_;
  std::vector<std::vector<MorphTerm>> morph_terms_;  // per morph
  std::vector<NodeTerm> node_terms_;
  std::array<bool, kChannelCount> channel_mapped_{};
  std::vector<Capsule> capsules_;
  BodyMeasures measures_;
  glm::vec3 eye_offset_{0, 0.08f, 0.09f};
  float arm_down_ = 76.0f, elbow_bend_ = 14.0f;
};

}  // namespace dubravka::realizer::motion
