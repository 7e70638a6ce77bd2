#include "dubravka/render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <tuple>
#include <stdexcept>
#include <string>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <opencv2/imgproc.hpp>

#include "dubravka/render/rig.hpp"
#include "ground_footprint.hpp"
#include "scene_target.hpp"
#include "shaders.hpp"

namespace dubravka::render {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

GLuint compile(GLenum type, const std::string& source, const char* what) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("render: the ") + what + " shader does not compile: " + log);
  }
  return s;
}

GLuint link(const std::string& vs, const std::string& fs, const char* what) {
  GLuint v = compile(GL_VERTEX_SHADER, vs, what), f = compile(GL_FRAGMENT_SHADER, fs, what);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error(std::string("render: the ") + what + " program does not link: " + log);
  }
  return p;
}

// Uniform locations looked up once per program.
class Program {
 public:
  Program() = default;
  Program(const std::string& vs, const std::string& fs, const char* what) : id_(link(vs, fs, what)) {}
  GLint operator[](const char* name) {
    auto it = loc_.find(name);
    if (it != loc_.end()) return it->second;
    GLint l = glGetUniformLocation(id_, name);
    loc_.emplace(name, l);
    return l;
  }
  GLuint id() const { return id_; }
  void destroy() {
    if (id_) glDeleteProgram(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
  std::map<std::string, GLint, std::less<>> loc_;
};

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

// GPU data of one model, shared by all its instances.
// One level of detail inside a primitive's index buffer.
struct GpuLod {
  std::size_t offset = 0;  // bytes
  GLsizei count = 0;       // indices
  float error_m = 0.0f;
};
struct GpuPrimitive {
  GLuint vbo = 0, skin_vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  std::vector<GpuLod> lods;  // the full list first, then coarser levels
  bool has_tangents = false;
  bool has_targets = false;
};
struct GpuModel {
  std::vector<std::vector<GpuPrimitive>> meshes;
  std::map<std::pair<int, bool>, GLuint> textures;  // (texture, sRGB) -> GL texture
  std::vector<int> skin_alias;                       // skin -> the first skin with identical joints and matrices
};

struct MorphState {
  GLuint vbo = 0;
  std::vector<glm::vec3> offsets;
  std::vector<float> weights;
  std::uint32_t lo = 0, hi = 0;  // vertex range touched by the uploaded offsets
  bool dirty_range = false;
};

struct Instance {
  std::shared_ptr<const Model> model;
  std::shared_ptr<GpuModel> gpu;
  CharacterPose pose;
  bool visible = true;
  bool pose_dirty = true;
  std::vector<glm::mat4> world;
  std::vector<std::vector<GLuint>> vaos;               // [mesh][primitive]
  std::vector<std::vector<MorphState>> morphs;         // [mesh][primitive]
  std::vector<GLuint> skin_ubos;                       // per skin (aliases share)
  std::vector<std::vector<float>> mesh_weights;
  std::vector<glm::mat4> joint_scratch;
};

GLuint make_texture(const Image& img, const Texture& t, bool srgb) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, img.width, img.height, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, img.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  auto wrap = [](bool repeat, bool mirror) { return mirror ? GL_MIRRORED_REPEAT : repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE; };
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap(t.repeat_s, t.mirror_s));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap(t.repeat_t, t.mirror_t));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.nearest ? GL_NEAREST : GL_LINEAR);
  return tex;
}

GLuint make_solid_texture(std::uint8_t r, std::uint8_t g, std::uint8_t b, bool srgb) {
  Image img;
  img.width = img.height = 1;
  img.rgba = {r, g, b, 255};
  return make_texture(img, Texture{}, srgb);
}

// What the cached background was drawn with.
struct BackgroundKey {
  int width = 0, height = 0, samples = 0;
  Camera camera;
  Lighting lighting;
  int backdrop_version = 0;
  bool ground = false;
  float ground_radius = 0.0f;
  glm::vec3 ground_centre{0.0f};
  bool operator==(const BackgroundKey& o) const {
    auto cam = [](const Camera& c) { return std::tie(c.position, c.target, c.up, c.fov_y_deg, c.near_clip, c.far_clip); };
    auto light = [](const Lighting& l) {
      return std::tie(l.level, l.key_direction, l.key_color, l.key, l.fill, l.rim, l.ambient, l.shadows, l.exposure);
    };
    return width == o.width && height == o.height && samples == o.samples && cam(camera) == cam(o.camera) &&
           light(lighting) == light(o.lighting) && backdrop_version == o.backdrop_version && ground == o.ground &&
           ground_radius == o.ground_radius && ground_centre == o.ground_centre;
  }
};

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  Program character, shadow, ground, background, fxaa;
  GLuint empty_vao = 0;
  GLuint white_tex = 0, flat_normal_tex = 0, backdrop_tex = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  SceneTarget scene_buffer;      // the frame is drawn here (multisampled when asked), then blitted to the target
  SceneTarget background_cache;  // backdrop and terrace without the characters' shadows (see ground_footprint.hpp)
  std::optional<BackgroundKey> background_key;  // what the cache shows; empty: nothing yet
  int backdrop_version = 0;                      // counts set_backdrop calls
  float shadow_extent_m = 1.0f;                  // the larger side of the shadow map's coverage, metres
  std::map<const Model*, std::weak_ptr<GpuModel>> gpu_cache;
  std::vector<Instance> instances;
  Camera camera;
  Lighting lighting;
  Backdrop backdrop;
  SceneOptions scene;
  FrameStats stats;

  explicit Impl(const RendererOptions& o) : options(o) {
    if (epoxy_gl_version() < 33 || !epoxy_is_desktop_gl())
      throw std::runtime_error("render: needs a desktop OpenGL 3.3 core context, this one is " +
                               std::to_string(epoxy_gl_version() / 10) + "." + std::to_string(epoxy_gl_version() % 10));
    std::string head = "#version 330 core\n";
    character = Program(shaders::kCharacterVertex, head + shaders::kLighting + shaders::kCharacterFragment, "character");
    shadow = Program(shaders::kCharacterVertex, shaders::kShadowFragment, "shadow");
    ground = Program(shaders::kGroundVertex, head + shaders::kLighting + shaders::kGroundFragment, "ground");
    background = Program(shaders::kBackgroundVertex, shaders::kBackgroundFragment, "background");
    fxaa = Program(shaders::kBackgroundVertex, shaders::kFxaaFragment, "fxaa");
    for (Program* p : {&character, &shadow}) {
      GLuint block = glGetUniformBlockIndex(p->id(), "Joints");
      if (block != GL_INVALID_INDEX) glUniformBlockBinding(p->id(), block, 0);
    }
    glGenVertexArrays(1, &empty_vao);
    white_tex = make_solid_texture(255, 255, 255, true);
    flat_normal_tex = make_solid_texture(128, 128, 255, false);

    options.shadow_map_size = std::clamp(options.shadow_map_size, 256, 8192);
    glGenTextures(1, &shadow_tex);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, options.shadow_map_size, options.shadow_map_size, 0,
                 GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("render: the shadow map framebuffer is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    options.msaa_samples = std::clamp(options.msaa_samples, 0, std::max(0, int(max_samples)));
  }

  ~Impl() {
    for (auto& inst : instances) release(inst);
    for (auto& [model, weak] : gpu_cache)
      if (auto g = weak.lock()) release(*g);
    character.destroy();
    shadow.destroy();
    ground.destroy();
    background.destroy();
    fxaa.destroy();
    GLuint tex[] = {white_tex, flat_normal_tex, backdrop_tex, shadow_tex};
    glDeleteTextures(4, tex);
    glDeleteFramebuffers(1, &shadow_fbo);
    glDeleteVertexArrays(1, &empty_vao);
    scene_buffer.release();
    background_cache.release();
  }

  static void release(GpuModel& g) {
    for (auto& mesh : g.meshes)
      for (auto& p : mesh) {
        GLuint b[] = {p.vbo, p.skin_vbo, p.ebo};
        glDeleteBuffers(3, b);
        p = GpuPrimitive{};
      }
    for (auto& [key, tex] : g.textures) glDeleteTextures(1, &tex);
    g.textures.clear();
  }

  static void release(Instance& inst) {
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

  std::shared_ptr<GpuModel> upload(const Model& model) {
    auto g = std::make_shared<GpuModel>();
    g->meshes.resize(model.meshes.size());
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      for (const auto& p : model.meshes[m].primitives) {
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
          gp.lods.push_back({all.size() * sizeof(std::uint32_t), GLsizei(lod.indices.size()), lod.error_m});
          all.insert(all.end(), lod.indices.begin(), lod.indices.end());
        }
        glGenBuffers(1, &gp.ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(all.size() * sizeof(std::uint32_t)), all.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
        gp.index_count = GLsizei(p.indices.size());
        gp.has_targets = !p.targets.empty();
        g->meshes[m].push_back(gp);
      }
    }
    for (std::size_t s = 0; s < model.skins.size(); ++s) {
      int alias = int(s);
      for (std::size_t o = 0; o < s; ++o)
        if (model.skins[o].joints == model.skins[s].joints && model.skins[o].inverse_bind == model.skins[s].inverse_bind) {
          alias = int(o);
          break;
        }
      g->skin_alias.push_back(alias);
    }
    return g;
  }

  GLuint texture(const Model& model, GpuModel& g, int index, bool srgb) {
    if (index < 0 || index >= int(model.textures.size())) return srgb ? white_tex : flat_normal_tex;
    auto key = std::make_pair(index, srgb);
    if (auto it = g.textures.find(key); it != g.textures.end()) return it->second;
    const Texture& t = model.textures[index];
    GLuint tex = 0;
    if (t.image >= 0 && !model.images[t.image].rgba.empty()) tex = make_texture(model.images[t.image], t, srgb);
    else tex = srgb ? white_tex : flat_normal_tex;
    if (tex != white_tex && tex != flat_normal_tex) g.textures.emplace(key, tex);
    return tex;
  }

  int add(std::shared_ptr<const Model> model) {
    if (!model) throw std::invalid_argument("render: add_character needs a model");
    Instance inst;
    auto& weak = gpu_cache[model.get()];
    inst.gpu = weak.lock();
    if (!inst.gpu) {
      inst.gpu = upload(*model);
      weak = inst.gpu;
    }
    inst.model = model;
    const Model& m = *model;
    inst.vaos.resize(m.meshes.size());
    inst.morphs.resize(m.meshes.size());
    for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
      for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
        const Primitive& p = m.meshes[mi].primitives[pi];
        const GpuPrimitive& gp = inst.gpu->meshes[mi][pi];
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
        MorphState ms;
        if (gp.has_targets) {
          ms.offsets.assign(p.positions.size(), glm::vec3(0.0f));
          ms.weights.assign(p.targets.size(), 0.0f);
          glGenBuffers(1, &ms.vbo);
          glBindBuffer(GL_ARRAY_BUFFER, ms.vbo);
          glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(ms.offsets.size() * sizeof(glm::vec3)), ms.offsets.data(), GL_DYNAMIC_DRAW);
          attrib(6, 3, sizeof(glm::vec3), 0);
        } else {
          glDisableVertexAttribArray(6);
          glVertexAttrib3f(6, 0, 0, 0);
        }
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.ebo);
        glBindVertexArray(0);
        inst.vaos[mi].push_back(vao);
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
    // Textures up front, so that the first frame does not pay for them.
    for (const auto& mat : m.materials) {
      texture(m, *inst.gpu, mat.base_color_texture, true);
      texture(m, *inst.gpu, mat.normal_texture, false);
    }
    instances.push_back(std::move(inst));
    return int(instances.size()) - 1;
  }

  Instance& at(int id) {
    if (id < 0 || id >= int(instances.size())) throw std::out_of_range("render: no character " + std::to_string(id));
    return instances[id];
  }

  // CPU side of a frame: world matrices, joint palettes, morph offsets (non-zero weights only).
  void update(Instance& inst) {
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
    for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
      for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
        MorphState& ms = inst.morphs[mi][pi];
        if (!ms.vbo) continue;
        const Primitive& p = m.meshes[mi].primitives[pi];
        const auto& w = inst.mesh_weights[mi];
        if (std::equal(w.begin(), w.end(), ms.weights.begin(), ms.weights.end())) continue;
        // Clear what the previous weights touched, then add the deltas of every non-zero weight.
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
          stats.morph_vertices += target.vertices.size();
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
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    inst.pose_dirty = false;
  }

  // `max_error_m`: the largest geometric error (metres) that stays invisible at this view; 0 = full detail.
  void draw_character(Instance& inst, Program& prog, bool shading, float max_error_m) {
    const Model& m = *inst.model;
    for (int n : m.order) {
      const Node& node = m.nodes[n];
      if (node.mesh < 0) continue;
      bool skinned = node.skin >= 0;
      glUniform1i(prog["u_skinned"], skinned ? 1 : 0);
      if (skinned) {
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, inst.skin_ubos[node.skin]);
      } else {
        glUniformMatrix4fv(prog["u_model"], 1, GL_FALSE, glm::value_ptr(inst.world[n]));
        glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(inst.world[n])));
        glUniformMatrix3fv(prog["u_normal_matrix"], 1, GL_FALSE, glm::value_ptr(nm));
      }
      const auto& prims = m.meshes[node.mesh].primitives;
      for (std::size_t pi = 0; pi < prims.size(); ++pi) {
        const Primitive& p = prims[pi];
        const GpuPrimitive& gp = inst.gpu->meshes[node.mesh][pi];
        if (skinned && !gp.skin_vbo) continue;
        Material mat;
        if (p.material >= 0) mat = m.materials[p.material];
        if (mat.double_sided) glDisable(GL_CULL_FACE);
        else glEnable(GL_CULL_FACE);
        if (shading) {
          glActiveTexture(GL_TEXTURE0);
          glBindTexture(GL_TEXTURE_2D, texture(m, *inst.gpu, mat.base_color_texture, true));
          glActiveTexture(GL_TEXTURE1);
          bool use_normal = mat.normal_texture >= 0 && gp.has_tangents;
          glBindTexture(GL_TEXTURE_2D, texture(m, *inst.gpu, use_normal ? mat.normal_texture : -1, false));
          glUniform1i(prog["u_use_normal_tex"], use_normal ? 1 : 0);
          glUniform4fv(prog["u_base_color"], 1, glm::value_ptr(mat.base_color));
          glUniform1f(prog["u_normal_scale"], mat.normal_scale);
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
        for (const GpuLod& l : gp.lods)
          if (l.error_m <= max_error_m) lod = &l;
        glDrawElements(GL_TRIANGLES, lod->count, GL_UNSIGNED_INT, reinterpret_cast<const void*>(lod->offset));
        stats.triangles += std::size_t(lod->count / 3);
      }
    }
    glBindVertexArray(0);
    glDisable(GL_BLEND);
  }

  // The geometric error (metres) below options.lod_pixel_error pixels at the part of `inst` nearest the camera.
  float invisible_error(const Instance& inst, int height) const {
    if (options.lod_pixel_error <= 0.0f) return 0.0f;
    const Model& m = *inst.model;
    glm::vec3 centre(root_matrix(inst.pose) * glm::vec4(0.5f * (m.rest_min + m.rest_max), 1.0f));
    float radius = 0.5f * glm::length(m.rest_max - m.rest_min);
    float nearest = std::max(glm::length(camera.position - centre) - radius, 0.02f);
    float metres_per_pixel = 2.0f * nearest * std::tan(glm::radians(camera.fov_y_deg) * 0.5f) / float(std::max(height, 1));
    return options.lod_pixel_error * metres_per_pixel;
  }

  // The characters' bounding sphere (world space) from their posed boxes.
  static bool bounds(const std::vector<glm::vec3>& los, const std::vector<glm::vec3>& his, glm::vec3& centre, float& radius) {
    if (los.empty()) return false;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (std::size_t i = 0; i < los.size(); ++i) {
      lo = glm::min(lo, los[i]);
      hi = glm::max(hi, his[i]);
    }
    centre = 0.5f * (lo + hi);
    radius = std::max(0.5f * glm::length(hi - lo), 0.05f);
    return true;
  }

  // Makes `p` (the terrace or the characters) current with the camera, the lights and the shadow map bound.
  void use_lit_program(Program& p, const glm::mat4& view_proj, const glm::mat4& shadow_matrix, bool shadow_on) {
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, shadow_tex);
    glUseProgram(p.id());
    set_light_uniforms(p, shadow_matrix, shadow_on);
    glUniformMatrix4fv(p["u_view_proj"], 1, GL_FALSE, glm::value_ptr(view_proj));
  }

  void set_light_uniforms(Program& p, const glm::mat4& shadow_matrix, bool shadow_on) {
    float level = std::max(lighting.level, 0.0f);
    glm::vec3 key = glm::normalize(lighting.key_direction);
    // Fill from the camera's other side, rim from behind the character.
    glm::vec3 fill = glm::normalize(glm::vec3(-key.x * 0.8f, 0.25f, std::abs(key.z) + 0.3f));
    glm::vec3 rim = glm::normalize(glm::vec3(-key.x * 0.6f, 0.55f, -0.9f));
    glUniform3fv(p["u_camera_pos"], 1, glm::value_ptr(camera.position));
    glUniform3fv(p["u_key_dir"], 1, glm::value_ptr(key));
    glm::vec3 kc = lighting.key_color * lighting.key * level;
    glUniform3fv(p["u_key_color"], 1, glm::value_ptr(kc));
    glUniform3fv(p["u_fill_dir"], 1, glm::value_ptr(fill));
    glm::vec3 fc = glm::vec3(0.85f, 0.9f, 1.0f) * lighting.fill * level;
    glUniform3fv(p["u_fill_color"], 1, glm::value_ptr(fc));
    glUniform3fv(p["u_rim_dir"], 1, glm::value_ptr(rim));
    glm::vec3 rc = glm::vec3(1.0f, 0.95f, 0.9f) * lighting.rim * level;
    glUniform3fv(p["u_rim_color"], 1, glm::value_ptr(rc));
    glm::vec3 sky = glm::vec3(0.55f, 0.65f, 0.8f) * lighting.ambient * level;
    glm::vec3 bounce = glm::vec3(0.45f, 0.38f, 0.3f) * lighting.ambient * level;
    glUniform3fv(p["u_sky_color"], 1, glm::value_ptr(sky));
    glUniform3fv(p["u_bounce_color"], 1, glm::value_ptr(bounce));
    glUniform1f(p["u_exposure"], lighting.exposure);
    glUniformMatrix4fv(p["u_shadow_matrix"], 1, GL_FALSE, glm::value_ptr(shadow_matrix));
    glUniform1i(p["u_shadow_on"], shadow_on ? 1 : 0);
    glm::vec2 texel(1.0f / float(options.shadow_map_size));
    glUniform2fv(p["u_shadow_texel"], 1, glm::value_ptr(texel));
    glUniform1i(p["u_shadow_map"], 2);
  }

  // Bounds of each visible character as posed: its joints' reach spheres (after update()), or for a rigid model
  // its rest bounds placed by its root.
  void character_boxes(std::vector<glm::vec3>& lo, std::vector<glm::vec3>& hi) const {
    for (const auto& inst : instances) {
      if (!inst.visible) continue;
      if (posed_box(inst, lo, hi)) continue;
      glm::mat4 root = root_matrix(inst.pose);
      const Model& m = *inst.model;
      glm::vec3 a(1e30f), b(-1e30f);
      for (int c = 0; c < 8; ++c) {
        glm::vec3 w(root * glm::vec4(box_corner(m.rest_min, m.rest_max, c), 1));
        a = glm::min(a, w);
        b = glm::max(b, w);
      }
      lo.push_back(a);
      hi.push_back(b);
    }
  }

  static bool posed_box(const Instance& inst, std::vector<glm::vec3>& lo, std::vector<glm::vec3>& hi) {
    const Model& m = *inst.model;
    constexpr float kMargin = 0.03f;  // skinning blends between joints a little beyond each one's own box
    glm::vec3 a(1e30f), b(-1e30f);
    bool any = false;
    for (std::size_t n = 0; n < m.joint_boxes.size() && n < inst.world.size(); ++n) {
      const Model::JointBox& box = m.joint_boxes[n];
      if (box.empty()) continue;
      for (int c = 0; c < 8; ++c) {
        glm::vec3 w(inst.world[n] * glm::vec4(box_corner(box.min, box.max, c), 1.0f));
        a = glm::min(a, w);
        b = glm::max(b, w);
      }
      any = true;
    }
    if (!any) return false;
    lo.push_back(a - glm::vec3(kMargin));
    hi.push_back(b + glm::vec3(kMargin));
    return true;
  }

  // The middle of the characters' footprints as their roots place them (it moves only when they walk, so
  // the background cache lasts while they gesture).
  glm::vec3 terrace_centre() const {
    glm::vec3 lo(1e30f), hi(-1e30f);
    bool any = false;
    for (const auto& inst : instances) {
      if (!inst.visible) continue;
      const Model& m = *inst.model;
      glm::vec3 c(root_matrix(inst.pose) * glm::vec4(0.5f * (m.rest_min + m.rest_max), 1));
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
      any = true;
    }
    if (!any) return glm::vec3(0.0f);
    return glm::vec3(0.5f * (lo.x + hi.x), 0.0f, 0.5f * (lo.z + hi.z));
  }

  // Each visible character's contact shadow on the terrace: xz centre, xz radii (at most four).
  std::vector<glm::vec4> contact_shadows() const {
    std::vector<glm::vec4> contacts;
    for (const auto& inst : instances) {
      if (!inst.visible || contacts.size() == 4) continue;
      glm::mat4 root = root_matrix(inst.pose);
      const Model& m = *inst.model;
      glm::vec3 c(root * glm::vec4(0.5f * (m.rest_min + m.rest_max), 1));
      float h = m.rest_max.y - m.rest_min.y;
      contacts.emplace_back(c.x, c.z, 0.16f * h, 0.12f * h);
    }
    return contacts;
  }

  // Everything the static background cache holds must be in this key.
  BackgroundKey background_key_for(int width, int height, int samples, glm::vec3 ground_centre, bool have) const {
    BackgroundKey k;
    k.width = width;
    k.height = height;
    k.samples = samples;
    k.camera = camera;
    k.lighting = lighting;
    k.backdrop_version = backdrop_version;
    k.ground = scene.ground && have;
    k.ground_radius = scene.ground_radius;
    k.ground_centre = ground_centre;
    return k;
  }

  // The backdrop, then the terrace over it (into the bound framebuffer, through any scissor set). `clear`:
  // start from an empty colour and depth buffer.
  void draw_background(const glm::mat4& view_proj, glm::vec3 ground_centre, bool have, const glm::mat4& shadow_matrix,
                       bool shadow_on, const std::vector<glm::vec4>& contacts, bool clear = true) {
    if (clear) {
      glClearColor(0.5f, 0.6f, 0.7f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glUseProgram(background.id());
    glm::mat4 inv = glm::inverse(view_proj);
    glUniformMatrix4fv(background["u_inv_view_proj"], 1, GL_FALSE, glm::value_ptr(inv));
    glUniform3fv(background["u_camera_pos"], 1, glm::value_ptr(camera.position));
    int mode = backdrop_tex ? (backdrop.mode == BackdropMode::Screen ? 2 : 1) : 0;
    glUniform1i(background["u_mode"], mode);
    float hfov = glm::radians(std::clamp(backdrop.horizontal_fov_deg, 5.0f, 360.0f));
    float vfov = backdrop.image.empty() ? hfov : hfov * float(backdrop.image.rows) / float(backdrop.image.cols);
    glUniform1f(background["u_hfov"], hfov);
    glUniform1f(background["u_vfov"], vfov);
    glUniform1f(background["u_horizon"], backdrop.horizon);
    // A narrow field magnifies the backdrop: blur it like a lens focused on the guide would.
    float blur = backdrop.depth_of_field * std::clamp(std::log2(32.0f / std::max(camera.fov_y_deg, 1.0f)) * 1.4f + 0.6f, 0.0f, 4.0f);
    glUniform1f(background["u_blur"], blur);
    glm::vec3 key = glm::normalize(lighting.key_direction);
    glUniform3fv(background["u_sun_dir"], 1, glm::value_ptr(key));
    glUniform1i(background["u_backdrop"], 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, backdrop_tex ? backdrop_tex : white_tex);
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    if (!(scene.ground && have)) return;

    // The terrace is the first thing with depth: it always passes (its depth may already be there).
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_ALWAYS);
    use_lit_program(ground, view_proj, shadow_matrix, shadow_on);
    glUniform3fv(ground["u_ground_center"], 1, glm::value_ptr(ground_centre));
    glUniform1f(ground["u_ground_radius"], std::max(scene.ground_radius, 0.5f));
    glUniform1i(ground["u_contact_count"], int(contacts.size()));
    if (!contacts.empty()) glUniform4fv(ground["u_contacts"], GLsizei(contacts.size()), glm::value_ptr(contacts[0]));
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glDisable(GL_BLEND);
    glDepthFunc(GL_LEQUAL);
  }

  // FXAA from the scene texture into the bound target, over the characters' screen rectangle only.
  void smooth_characters(const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max,
                         const glm::mat4& view_proj, int width, int height) {
    if (box_min.empty()) return;
    float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
    bool whole = false;
    for (std::size_t i = 0; i < box_min.size() && !whole; ++i)
      for (int c = 0; c < 8; ++c) {
        glm::vec4 clip = view_proj * glm::vec4(box_corner(box_min[i], box_max[i], c), 1.0f);
        if (clip.w <= 1e-4f) {
          whole = true;
          break;
        }
        float px = (clip.x / clip.w * 0.5f + 0.5f) * float(width), py = (clip.y / clip.w * 0.5f + 0.5f) * float(height);
        x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
      }
    int ix0 = whole ? 0 : std::max(0, int(std::floor(x0)) - 2), iy0 = whole ? 0 : std::max(0, int(std::floor(y0)) - 2);
    int ix1 = whole ? width : std::min(width, int(std::ceil(x1)) + 2), iy1 = whole ? height : std::min(height, int(std::ceil(y1)) + 2);
    if (ix1 <= ix0 || iy1 <= iy0) return;
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glEnable(GL_SCISSOR_TEST);
    glScissor(ix0, iy0, ix1 - ix0, iy1 - iy0);
    glUseProgram(fxaa.id());
    glUniform1i(fxaa["u_scene"], 0);
    glUniform2f(fxaa["u_texel"], 1.0f / float(width), 1.0f / float(height));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, scene_buffer.color_texture());
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    stats.smoothed_pixels = std::size_t(ix1 - ix0) * std::size_t(iy1 - iy0);
  }

  void render(unsigned target, int width, int height) {
    stats = FrameStats{};
    if (width <= 0 || height <= 0) return;
    auto t0 = Clock::now();
    double gl_ms = 0;
    for (auto& inst : instances)
      if (inst.visible) update(inst);
    stats.cpu_ms = ms_since(t0);

    auto t1 = Clock::now();
    float aspect = float(width) / float(height);
    glm::mat4 view = camera.view(), proj = camera.projection(aspect);
    glm::mat4 view_proj = proj * view;

    // The posed characters' boxes, once a frame: the shadow fit, the ground footprint and FXAA use them.
    std::vector<glm::vec3> box_min, box_max;
    character_boxes(box_min, box_max);

    // Shadow pass: an orthographic key light fitted to the characters' bounding sphere.
    glm::vec3 centre(0.0f);
    float radius = 1.0f;
    bool have = bounds(box_min, box_max, centre, radius);
    bool shadow_on = lighting.shadows && have;
    glm::mat4 shadow_matrix(1.0f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    if (shadow_on) {
      glm::vec3 key = glm::normalize(lighting.key_direction);
      glm::vec3 up = std::abs(key.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
      glm::mat4 lview = glm::lookAt(centre + key * (radius * 4.0f), centre, up);
      // Fitted to the characters' boxes as the light sees them (a standing figure is narrow from the front), so
      // the map's texels go to the casters; the depth range reaches far behind them for the receivers.
      glm::vec3 llo(1e30f), lhi(-1e30f);
      for (std::size_t i = 0; i < box_min.size(); ++i)
        for (int c = 0; c < 8; ++c) {
          glm::vec3 l(lview * glm::vec4(box_corner(box_min[i], box_max[i], c), 1.0f));
          llo = glm::min(llo, l);
          lhi = glm::max(lhi, l);
        }
      float margin = 0.02f * radius;
      glm::mat4 lproj = glm::ortho(llo.x - margin, lhi.x + margin, llo.y - margin, lhi.y + margin,
                                   std::max(-lhi.z - margin, 0.01f), -llo.z + radius * 4.0f);
      shadow_extent_m = std::max(lhi.x - llo.x, lhi.y - llo.y) + 2.0f * margin;
      glm::mat4 light_vp = lproj * lview;
      glm::mat4 bias = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
      shadow_matrix = bias * light_vp;
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
      glViewport(0, 0, options.shadow_map_size, options.shadow_map_size);
      glClear(GL_DEPTH_BUFFER_BIT);
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.5f, 2.0f);
      glUseProgram(shadow.id());
      glUniformMatrix4fv(shadow["u_view_proj"], 1, GL_FALSE, glm::value_ptr(light_vp));
      // A shadow map texel, times the tolerance, is what the map can resolve.
      float texel_m = shadow_extent_m / float(options.shadow_map_size);
      for (auto& inst : instances)
        if (inst.visible) draw_character(inst, shadow, false, options.lod_shadow_texels * texel_m);
      glDisable(GL_POLYGON_OFFSET_FILL);
    }

    // The static background (backdrop and terrace) comes from its cache; only the rectangle where the
    // characters darken the ground is drawn again.
    int samples = options.msaa_samples > 1 ? options.msaa_samples : 0;
    bool fresh_scene = scene_buffer.ensure(width, height, samples);
    glm::vec3 ground_centre = terrace_centre();
    std::vector<glm::vec4> contacts = contact_shadows();
    glViewport(0, 0, width, height);
    if (options.cache_background) {
      BackgroundKey key = background_key_for(width, height, samples, ground_centre, have);
      if (background_cache.ensure(width, height, samples) || fresh_scene || background_key != key) {
        glBindFramebuffer(GL_FRAMEBUFFER, background_cache.framebuffer());
        draw_background(view_proj, ground_centre, have, glm::mat4(1.0f), false, {});
        background_key = key;
        ++stats.background_draws;
      }
      glBindFramebuffer(GL_READ_FRAMEBUFFER, background_cache.framebuffer());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scene_buffer.framebuffer());
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, scene_buffer.framebuffer());
      if (scene.ground && have) {
        PixelRect rect = ground_footprint(box_min, box_max, contacts, shadow_on, glm::normalize(lighting.key_direction),
                                          view_proj, width, height);
        if (!rect.empty()) {
          glEnable(GL_SCISSOR_TEST);
          glScissor(rect.x, rect.y, rect.width, rect.height);
          draw_background(view_proj, ground_centre, have, shadow_matrix, shadow_on, contacts, false);
          glDisable(GL_SCISSOR_TEST);
          stats.ground_pixels = std::size_t(rect.width) * std::size_t(rect.height);
        }
      }
    } else {
      glBindFramebuffer(GL_FRAMEBUFFER, scene_buffer.framebuffer());
      draw_background(view_proj, ground_centre, have, shadow_matrix, shadow_on, contacts);
      stats.ground_pixels = std::size_t(width) * std::size_t(height);
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);

    // Characters.
    use_lit_program(character, view_proj, shadow_matrix, shadow_on);
    glUniform1i(character["u_base_tex"], 0);
    glUniform1i(character["u_normal_tex"], 1);
    for (auto& inst : instances)
      if (inst.visible) draw_character(inst, character, true, invisible_error(inst, height));
    glDisable(GL_CULL_FACE);

    glBindFramebuffer(GL_READ_FRAMEBUFFER, scene_buffer.framebuffer());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    if (samples == 0 && options.fxaa) smooth_characters(box_min, box_max, view_proj, width, height);
    glUseProgram(0);
    gl_ms = ms_since(t1);
    stats.submit_ms = gl_ms;
  }

  void set_backdrop(const Backdrop& b) {
    backdrop = b;
    ++backdrop_version;
    if (backdrop_tex) glDeleteTextures(1, &backdrop_tex);
    backdrop_tex = 0;
    if (b.image.empty()) return;
    cv::Mat rgba;
    if (b.image.depth() != CV_8U) throw std::invalid_argument("render: the backdrop must be an 8-bit image");
    switch (b.image.channels()) {
      case 1: cv::cvtColor(b.image, rgba, cv::COLOR_GRAY2RGBA); break;
      case 3: cv::cvtColor(b.image, rgba, cv::COLOR_BGR2RGBA); break;
      case 4: cv::cvtColor(b.image, rgba, cv::COLOR_BGRA2RGBA); break;
      default: throw std::invalid_argument("render: the backdrop must have 1, 3 or 4 channels");
    }
    Image img;
    img.width = rgba.cols;
    img.height = rgba.rows;
    img.rgba.assign(rgba.datastart, rgba.dataend);
    Texture t;
    t.repeat_s = t.repeat_t = false;
    backdrop_tex = make_texture(img, t, true);
  }
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Renderer::~Renderer() = default;

int Renderer::add_character(std::shared_ptr<const Model> model) { return impl_->add(std::move(model)); }
void Renderer::set_pose(int id, const CharacterPose& pose) {
  Instance& inst = impl_->at(id);
  inst.pose = pose;
  inst.pose_dirty = true;
}
void Renderer::set_visible(int id, bool visible) { impl_->at(id).visible = visible; }
const Model& Renderer::model(int id) const { return *impl_->at(id).model; }
const CharacterPose& Renderer::pose(int id) const { return impl_->at(id).pose; }
void Renderer::set_camera(const Camera& camera) { impl_->camera = camera; }
const Camera& Renderer::camera() const { return impl_->camera; }
void Renderer::set_lighting(const Lighting& lighting) { impl_->lighting = lighting; }
const Lighting& Renderer::lighting() const { return impl_->lighting; }
void Renderer::set_backdrop(const Backdrop& backdrop) { impl_->set_backdrop(backdrop); }
void Renderer::set_scene(const SceneOptions& scene) { impl_->scene = scene; }
void Renderer::render(unsigned framebuffer, int width, int height) { impl_->render(framebuffer, width, height); }
const FrameStats& Renderer::last_stats() const { return impl_->stats; }

cv::Mat read_framebuffer(unsigned framebuffer, int width, int height) {
  cv::Mat rgba(height, width, CV_8UC4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);
  return bgr;
}

}  // namespace dubravka::render
