#pragma once
// Evaluating a dubravka::CharacterPose on a Model: node world transforms, skin joint matrices, morph weights;
// and small helpers to build poses by hand (tests, demos, the visitor renderer). None of this knows BML.
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "dubravka/core/pose.hpp"
#include "dubravka/render/model.hpp"

namespace dubravka::render {

glm::quat to_glm(const Quat& q);
Quat from_glm(const glm::quat& q);
glm::vec3 to_glm(const Vec3& v);

// The pose's root transform (applied above the model's scene roots).
glm::mat4 root_matrix(const CharacterPose& pose);

// The rest rotations with the pose's joint rotations substituted (nodes named in the pose and present in the
// model; unknown names are ignored). Index = node.
std::vector<glm::quat> local_rotations(const Model& model, const CharacterPose& pose);

// World matrices of every node (root transform included), from local rotations as above.
void world_transforms(const Model& model, const CharacterPose& pose, std::vector<glm::mat4>& out);
void world_transforms(const Model& model, const glm::mat4& root, const std::vector<glm::quat>& rotations,
                      std::vector<glm::mat4>& out);

// Morph weights per mesh (index = mesh, then target), all 0 except those the pose names.
void morph_weights(const Model& model, const CharacterPose& pose, std::vector<std::vector<float>>& out);

// --- building poses -------------------------------------------------------------------------------------
// Sets (or replaces) a morph weight by target name.
void set_morph(CharacterPose& pose, std::string_view target, float weight);
// Sets (or replaces) a node's local rotation.
void set_joint(CharacterPose& pose, std::string_view node, const glm::quat& local);
// Turns a node by `delta`, a rotation expressed in character space (the model's axes: y up, facing +z,
// +x is the character's left), on top of what the pose already does to it and its parents. Returns false
// when the model has no such node.
bool rotate_joint(const Model& model, CharacterPose& pose, std::string_view node, const glm::quat& delta);
// A rotation of `degrees` about a character-space axis.
glm::quat axis_angle(const glm::vec3& axis, float degrees);

// Arms lowered from the bind T-pose to the sides, elbows slightly bent: a standing pose for demos and tests
// (joints LeftArm/RightArm/LeftForeArm/RightForeArm; nothing happens on a rig without them).
CharacterPose relaxed_pose(const Model& model, std::string character = {});
// Head turned by yaw (degrees, + towards the character's left) and pitch (+ up), shared 30/70 between Neck and
// Head when both exist.
void turn_head(const Model& model, CharacterPose& pose, float yaw_deg, float pitch_deg);
// Both eyes (LeftEye/RightEye) turned by yaw (+ towards the character's left) and pitch (+ up).
void turn_eyes(const Model& model, CharacterPose& pose, float yaw_deg, float pitch_deg);

}  // namespace dubravka::render
