#pragma once
// A model's meshes and textures on the GPU, shared by every character drawn with it, and each character's
// own buffers: its joint palettes (a uniform block per distinct skin) and its morph offsets, which update()
// refreshes from its pose (sparse: only the deltas of non-zero weights are added, only the touched vertex
// range is uploaded).
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "dubravka/core/pose.hpp"
#include "dubravka/render/model.hpp"

namespace dubravka::render {

// One level of detail inside a primitive's index buffer.
struct GpuLod {
  std::size_t offset = 0;  // bytes
  GLsizei count = 0;       // indices
  float error_m = 0.0f;
  bool shadow_only = false;  // Lod::shadow_only
};

struct GpuPrimitive {
  GLuint vbo = 0, skin_vbo = 0, ebo = 0;
  std::vector<GpuLod> lods;  // the full list first, then coarser levels
  bool has_tangents = false;
  bool has_targets = false;
};

struct MaterialTextures {
  GLuint base = 0, normal = 0;  // the fallbacks when the material has none
  bool has_normal = false;
};

struct GpuModel {
  std::vector<std::vector<GpuPrimitive>> meshes;  // [mesh][primitive]
  std::vector<MaterialTextures> materials;
  MaterialTextures no_material;  // the fallbacks, for primitives without a material (or without tangents)
  std::vector<int> skin_alias;  // skin -> the first skin with identical joints and matrices
  std::vector<GLuint> owned_textures;
};

// `white` (sRGB) and `flat_normal` stand in for missing textures; they stay the caller's.
std::shared_ptr<GpuModel> upload_model(const Model& model, GLuint white, GLuint flat_normal);
void release(GpuModel& gpu);

struct MorphState {
  GLuint vbo = 0;
  std::vector<glm::vec3> offsets;
  std::vector<float> weights;
  std::uint32_t lo = 0, hi = 0;  // vertex range touched by the uploaded offsets
  bool dirty_range = false;
};

struct CharacterInstance {
  std::shared_ptr<const Model> model;
  std::shared_ptr<GpuModel> gpu;
  CharacterPose pose;
  bool visible = true;
  bool pose_dirty = true;
  std::vector<glm::mat4> world;
  std::vector<std::vector<GLuint>> vaos;        // [mesh][primitive]
  std::vector<std::vector<MorphState>> morphs;  // [mesh][primitive]
  std::vector<GLuint> skin_ubos;                // per skin (aliases share)
  std::vector<std::vector<float>> mesh_weights;
  std::vector<glm::mat4> joint_scratch;
};

CharacterInstance make_instance(std::shared_ptr<const Model> model, std::shared_ptr<GpuModel> gpu);
void release(CharacterInstance& inst);

// CPU side of a frame: world matrices, joint palettes, morph offsets (non-zero weights only). Adds the morph
// deltas applied to `morph_vertices`. Does nothing when the pose did not change.
void update(CharacterInstance& inst, std::size_t& morph_vertices);

}  // namespace dubravka::render
