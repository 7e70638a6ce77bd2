#include "character_gpu.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "dubravka/render/rig.hpp"
#include "gl_texture.hpp"

namespace dubravka::render {
namespace {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;
  glm::vec4 tangent;
};
struct SkinVertex {
  glm::u16vec4 joints;
  glm::vec4 weights;
};

GpuPrimitive upload_primitive(const Primitive& p) {
  GpuPrimitive gp;
  std::vector<Vertex> v(p.positions.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    v[k].position = p.positions[k];
    v[k].normal = p.normals[k];
    v[k].uv = p.uvs[k];
    v[k].tangent = p.tangents.empty() ? glm::vec4(1, 0, 0, 1) : p.tangents[k];
  }
  gp.has_tangents = !p.tangents.empty();
  glGenBuffers(1, &gp.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gp.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
  if (!p.joints.empty()) {
    std::vector<SkinVertex> s(p.joints.size());
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = {p.joints[k], p.weights[k]};
    glGenBuffers(1, &gp.skin_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, gp.skin_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(s.size() * sizeof(SkinVertex)), s.data(), GL_STATIC_DRAW);
  }
  // Every level of detail in one index buffer, the full list first.
  std::vector<std::uint32_t> all = p.indices;
  gp.lods.push_back({0, GLsizei(p.indices.size()), 0.0f});
  for (const Lod& lod : p.lods) {
    gp.lods.push_back({all.size() * sizeof(std::uint32_t), GLsizei(lod.indices.size()), lod.error_m, lod.shadow_only});
    all.insert(all.end(), lod.indices.begin(), lod.indices.end());
  }
  glGenBuffers(1, &gp.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(all.size() * sizeof(std::uint32_t)), all.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  gp.has_targets = !p.targets.empty();
  return gp;
}

// Binds a primitive's attributes (and the instance's morph buffer) to the character vertex shader's locations.
GLuint make_vao(const GpuPrimitive& gp, GLuint morph_vbo) {
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, gp.vbo);
  auto attrib = [](GLuint loc, GLint n, std::size_t stride, std::size_t offset) {
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, GLsizei(stride), reinterpret_cast<const void*>(offset));
  };
  attrib(0, 3, sizeof(Vertex), offsetof(Vertex, position));
  attrib(1, 3, sizeof(Vertex), offsetof(Vertex, normal));
  attrib(2, 2, sizeof(Vertex), offsetof(Vertex, uv));
  attrib(3, 4, sizeof(Vertex), offsetof(Vertex, tangent));
  if (gp.skin_vbo) {
    glBindBuffer(GL_ARRAY_BUFFER, gp.skin_vbo);
    glEnableVertexAttribArray(4);
    glVertexAttribIPointer(4, 4, GL_UNSIGNED_SHORT, sizeof(SkinVertex), reinterpret_cast<const void*>(offsetof(SkinVertex, joints)));
    attrib(5, 4, sizeof(SkinVertex), offsetof(SkinVertex, weights));
  } else {
    glVertexAttribI4ui(4, 0, 0, 0, 0);
    glVertexAttrib4f(5, 1, 0, 0, 0);
  }
  if (morph_vbo) {
    glBindBuffer(GL_ARRAY_BUFFER, morph_vbo);
    attrib(6, 3, sizeof(glm::vec3), 0);
  } else {
    glDisableVertexAttribArray(6);
    glVertexAttrib3f(6, 0, 0, 0);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.ebo);
  glBindVertexArray(0);
  return vao;
}

}  // namespace

std::shared_ptr<GpuModel> upload_model(const Model& model, GLuint white, GLuint flat_normal) {
  auto g = std::make_shared<GpuModel>();
  g->meshes.resize(model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    for (const auto& p : model.meshes[m].primitives) g->meshes[m].push_back(upload_primitive(p));
  for (std::size_t s = 0; s < model.skins.size(); ++s) {
    int alias = int(s);
    for (std::size_t o = 0; o < s; ++o)
      if (model.skins[o].joints == model.skins[s].joints && model.skins[o].inverse_bind == model.skins[s].inverse_bind) {
        alias = int(o);
        break;
      }
    g->skin_alias.push_back(alias);
  }
  // Textures up front, so that the first frame does not pay for them; one GL texture per (texture, sRGB).
  std::map<std::pair<int, bool>, GLuint> made;
  auto texture = [&](int index, bool srgb) {
    GLuint fallback = srgb ? white : flat_normal;
    if (index < 0 || index >= int(model.textures.size())) return fallback;
    if (auto it = made.find({index, srgb}); it != made.end()) return it->second;
    const Texture& t = model.textures[index];
    GLuint tex = fallback;
    if (t.image >= 0 && !model.images[t.image].rgba.empty()) {
      tex = make_texture(model.images[t.image], t, srgb);
      g->owned_textures.push_back(tex);
    }
    made.emplace(std::make_pair(index, srgb), tex);
    return tex;
  };
  g->no_material = {white, flat_normal, false};
  for (const auto& mat : model.materials)
    g->materials.push_back({texture(mat.base_color_texture, true), texture(mat.normal_texture, false), mat.normal_texture >= 0});
  return g;
}

void release(GpuModel& g) {
  for (auto& mesh : g.meshes)
    for (auto& p : mesh) {
      GLuint b[] = {p.vbo, p.skin_vbo, p.ebo};
      glDeleteBuffers(3, b);
      p = GpuPrimitive{};
    }
  if (!g.owned_textures.empty()) glDeleteTextures(GLsizei(g.owned_textures.size()), g.owned_textures.data());
  g.owned_textures.clear();
  g.materials.clear();
}

CharacterInstance make_instance(std::shared_ptr<const Model> model, std::shared_ptr<GpuModel> gpu) {
  CharacterInstance inst;
  inst.model = std::move(model);
  inst.gpu = std::move(gpu);
  const Model& m = *inst.model;
  inst.vaos.resize(m.meshes.size());
  inst.morphs.resize(m.meshes.size());
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const Primitive& p = m.meshes[mi].primitives[pi];
      const GpuPrimitive& gp = inst.gpu->meshes[mi][pi];
      MorphState ms;
      if (gp.has_targets) {
        ms.offsets.assign(p.positions.size(), glm::vec3(0.0f));
        ms.weights.assign(p.targets.size(), 0.0f);
        glGenBuffers(1, &ms.vbo);
        glBindBuffer(GL_ARRAY_BUFFER, ms.vbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(ms.offsets.size() * sizeof(glm::vec3)), ms.offsets.data(), GL_DYNAMIC_DRAW);
      }
      inst.vaos[mi].push_back(make_vao(gp, ms.vbo));
      inst.morphs[mi].push_back(std::move(ms));
    }
  }
  inst.skin_ubos.assign(m.skins.size(), 0);
  for (std::size_t s = 0; s < m.skins.size(); ++s) {
    int alias = inst.gpu->skin_alias[s];
    if (alias != int(s)) {
      inst.skin_ubos[s] = inst.skin_ubos[alias];
      continue;
    }
    glGenBuffers(1, &inst.skin_ubos[s]);
    glBindBuffer(GL_UNIFORM_BUFFER, inst.skin_ubos[s]);
    glBufferData(GL_UNIFORM_BUFFER, 256 * sizeof(glm::mat4), nullptr, GL_DYNAMIC_DRAW);
  }
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return inst;
}

void release(CharacterInstance& inst) {
  for (auto& m : inst.vaos) glDeleteVertexArrays(GLsizei(m.size()), m.data());
  for (auto& m : inst.morphs)
    for (auto& s : m)
      if (s.vbo) glDeleteBuffers(1, &s.vbo);
  std::vector<GLuint> ubos;
  for (GLuint u : inst.skin_ubos)
    if (u && std::find(ubos.begin(), ubos.end(), u) == ubos.end()) ubos.push_back(u);
  if (!ubos.empty()) glDeleteBuffers(GLsizei(ubos.size()), ubos.data());
  inst.vaos.clear();
  inst.morphs.clear();
  inst.skin_ubos.clear();
}

namespace {

// Clears what the previous weights touched, adds the deltas of every non-zero weight, uploads the union of
// the old and new ranges.
void update_morphs(const Primitive& p, const std::vector<float>& w, MorphState& ms, std::size_t& morph_vertices) {
  std::uint32_t old_lo = ms.lo, old_hi = ms.hi;
  bool had = ms.dirty_range;
  if (had) std::fill(ms.offsets.begin() + old_lo, ms.offsets.begin() + old_hi, glm::vec3(0.0f));
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
  for (std::size_t t = 0; t < p.targets.size(); ++t) {
    float wt = t < w.size() ? w[t] : 0.0f;
    if (wt == 0.0f) continue;
    const MorphTarget& target = p.targets[t];
    for (std::size_t k = 0; k < target.vertices.size(); ++k) ms.offsets[target.vertices[k]] += wt * target.deltas[k];
    if (!target.vertices.empty()) {
      lo = std::min(lo, target.vertices.front());
      hi = std::max(hi, target.vertices.back() + 1);
    }
    morph_vertices += target.vertices.size();
  }
  bool has = hi > lo;
  std::uint32_t up_lo = has ? lo : old_lo, up_hi = has ? hi : old_hi;
  if (had && has) up_lo = std::min(lo, old_lo), up_hi = std::max(hi, old_hi);
  if (had || has) {
    glBindBuffer(GL_ARRAY_BUFFER, ms.vbo);
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(up_lo * sizeof(glm::vec3)), GLsizeiptr((up_hi - up_lo) * sizeof(glm::vec3)),
                    ms.offsets.data() + up_lo);
  }
  ms.lo = has ? lo : 0;
  ms.hi = has ? hi : 0;
  ms.dirty_range = has;
  ms.weights.assign(w.begin(), w.end());
}

}  // namespace

void update(CharacterInstance& inst, std::size_t& morph_vertices) {
  if (!inst.pose_dirty && !inst.world.empty()) return;
  const Model& m = *inst.model;
  world_transforms(m, inst.pose, inst.world);
  for (std::size_t s = 0; s < m.skins.size(); ++s) {
    if (inst.gpu->skin_alias[s] != int(s)) continue;
    const Skin& skin = m.skins[s];
    inst.joint_scratch.resize(skin.joints.size());
    for (std::size_t j = 0; j < skin.joints.size(); ++j) inst.joint_scratch[j] = inst.world[skin.joints[j]] * skin.inverse_bind[j];
    glBindBuffer(GL_UNIFORM_BUFFER, inst.skin_ubos[s]);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, GLsizeiptr(inst.joint_scratch.size() * sizeof(glm::mat4)), inst.joint_scratch.data());
  }
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
  morph_weights(m, inst.pose, inst.mesh_weights);
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      MorphState& ms = inst.morphs[mi][pi];
      const auto& w = inst.mesh_weights[mi];
      if (!ms.vbo || std::equal(w.begin(), w.end(), ms.weights.begin(), ms.weights.end())) continue;
      update_morphs(m.meshes[mi].primitives[pi], w, ms, morph_vertices);
    }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  inst.pose_dirty = false;
}

}  // namespace dubravka::render
