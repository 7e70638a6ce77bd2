#include "character_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "dubravka/render/rig.hpp"
#include "shaders.hpp"

namespace dubravka::render {
namespace {

// The geometric error (metres) below `pixel_error` pixels at the part of `inst` nearest the camera.
float invisible_error(const CharacterInstance& inst, const Camera& camera, float pixel_error, int height) {
  if (pixel_error <= 0.0f) return 0.0f;
  const Model& m = *inst.model;
  glm::vec3 centre(root_matrix(inst.pose) * glm::vec4(0.5f * (m.rest_min + m.rest_max), 1.0f));
  float radius = 0.5f * glm::length(m.rest_max - m.rest_min);
  float nearest = std::max(glm::length(camera.position - centre) - radius, 0.02f);
  float metres_per_pixel = 2.0f * nearest * std::tan(glm::radians(camera.fov_y_deg) * 0.5f) / float(std::max(height, 1));
  return pixel_error * metres_per_pixel;
}

void bind_joints_block(GlProgram& p) {
  GLuint block = glGetUniformBlockIndex(p.id(), "Joints");
  if (block != GL_INVALID_INDEX) glUniformBlockBinding(p.id(), block, 0);
}

}  // namespace

CharacterPass::CharacterPass() {
  std::string head = "#version 330 core\n";
  lit_ = GlProgram(shaders::kCharacterVertex, head + shaders::kLighting + shaders::kCharacterFragment, "character");
  lit_normal_mapped_ = GlProgram(shaders::kCharacterVertex,
                                 head + "#define NORMAL_MAP\n" + shaders::kLighting + shaders::kCharacterFragment,
                                 "normal-mapped character");
  depth_ = GlProgram(shaders::kCharacterVertex, shaders::kShadowFragment, "shadow");
  for (GlProgram* p : {&lit_, &lit_normal_mapped_, &depth_}) bind_joints_block(*p);
}

CharacterPass::~CharacterPass() {
  lit_.destroy();
  lit_normal_mapped_.destroy();
  depth_.destroy();
}

void CharacterPass::draw_lit(std::vector<CharacterInstance>& instances, const Camera& camera, const glm::mat4& view_proj,
                             const Lighting& lighting, const ShadowMapView& shadow, float lod_pixel_error, int height,
                             FrameStats& stats) {
  use_lit_program(lit_normal_mapped_, lighting, camera.position, view_proj, shadow);
  glUniform1i(lit_normal_mapped_["u_base_tex"], 0);
  glUniform1i(lit_normal_mapped_["u_normal_tex"], 1);
  use_lit_program(lit_, lighting, camera.position, view_proj, shadow);
  glUniform1i(lit_["u_base_tex"], 0);
  for (auto& inst : instances)
    if (inst.visible) draw(inst, true, invisible_error(inst, camera, lod_pixel_error, height), stats);
  glDisable(GL_CULL_FACE);
}

void CharacterPass::draw_depth(std::vector<CharacterInstance>& instances, const glm::mat4& view_proj, float max_error_m,
                               FrameStats& stats) {
  glUseProgram(depth_.id());
  glUniformMatrix4fv(depth_["u_view_proj"], 1, GL_FALSE, glm::value_ptr(view_proj));
  for (auto& inst : instances)
    if (inst.visible) draw(inst, false, max_error_m, stats);
  glDisable(GL_CULL_FACE);
}

void CharacterPass::draw(CharacterInstance& inst, bool lit, float max_error_m, FrameStats& stats) {
  const Model& m = *inst.model;
  GLuint current = lit ? lit_.id() : depth_.id();
  glUseProgram(current);
  for (int n : m.order) {
    const Node& node = m.nodes[n];
    if (node.mesh < 0) continue;
    bool skinned = node.skin >= 0;
    if (skinned) glBindBufferBase(GL_UNIFORM_BUFFER, 0, inst.skin_ubos[node.skin]);
    glm::mat3 normal_matrix = skinned ? glm::mat3(1.0f) : glm::transpose(glm::inverse(glm::mat3(inst.world[n])));
    const auto& prims = m.meshes[node.mesh].primitives;
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const Primitive& p = prims[pi];
      const GpuPrimitive& gp = inst.gpu->meshes[node.mesh][pi];
      if (skinned && !gp.skin_vbo) continue;
      Material mat;
      if (p.material >= 0) mat = m.materials[p.material];
      const MaterialTextures& tex = p.material >= 0 ? inst.gpu->materials[p.material] : inst.gpu->no_material;
      bool normal_mapped = lit && tex.has_normal && gp.has_tangents;
      GlProgram& prog = !lit ? depth_ : normal_mapped ? lit_normal_mapped_ : lit_;
      if (prog.id() != current) glUseProgram(current = prog.id());
      glUniform1i(prog["u_skinned"], skinned ? 1 : 0);
      if (!skinned) {
        glUniformMatrix4fv(prog["u_model"], 1, GL_FALSE, glm::value_ptr(inst.world[n]));
        glUniformMatrix3fv(prog["u_normal_matrix"], 1, GL_FALSE, glm::value_ptr(normal_matrix));
      }
      if (mat.double_sided) glDisable(GL_CULL_FACE);
      else glEnable(GL_CULL_FACE);
      if (lit) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, tex.base);
        if (normal_mapped) {
          glActiveTexture(GL_TEXTURE1);
          glBindTexture(GL_TEXTURE_2D, tex.normal);
          glUniform1f(prog["u_normal_scale"], mat.normal_scale);
        }
        glUniform4fv(prog["u_base_color"], 1, glm::value_ptr(mat.base_color));
        glUniform1f(prog["u_roughness"], mat.roughness);
        glUniform1f(prog["u_metallic"], mat.metallic);
        glUniform3fv(prog["u_emissive"], 1, glm::value_ptr(mat.emissive));
        glUniform1i(prog["u_alpha_mode"], mat.alpha_mode == AlphaMode::Mask ? 1 : mat.alpha_mode == AlphaMode::Blend ? 2 : 0);
        glUniform1f(prog["u_alpha_cutoff"], mat.alpha_cutoff);
        glUniform1f(prog["u_wrap"], mat.metallic < 0.5f ? 0.25f : 0.0f);
        if (mat.alpha_mode == AlphaMode::Blend) {
          glEnable(GL_BLEND);
          glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        } else {
          glDisable(GL_BLEND);
        }
      }
      glBindVertexArray(inst.vaos[node.mesh][pi]);
      const GpuLod* lod = &gp.lods.front();
      for (const GpuLod& l : gp.lods)  // fewer triangles along the list: the last that fits
        if (l.error_m <= max_error_m && !(lit && l.shadow_only)) lod = &l;
      glDrawElements(GL_TRIANGLES, lod->count, GL_UNSIGNED_INT, reinterpret_cast<const void*>(lod->offset));
      stats.triangles += std::size_t(lod->count / 3);
    }
  }
  glBindVertexArray(0);
  glDisable(GL_BLEND);
}

}  // namespace dubravka::render
