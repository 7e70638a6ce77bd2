// The frame: pose the characters, draw the shadow map, fill the scene buffer with the (cached) background,
// draw the characters, copy to the target and smooth the characters' edges. Each pass is in its own file.
#include "dubravka/render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <epoxy/gl.h>
#include <opencv2/imgproc.hpp>

#include "background_pass.hpp"
#include "character_bounds.hpp"
#include "character_gpu.hpp"
#include "character_pass.hpp"
#include "fxaa_pass.hpp"
#include "gl_texture.hpp"
#include "scene_target.hpp"
#include "shadow_pass.hpp"

namespace dubravka::render {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Refuses a context the shaders cannot run in, before any pass compiles one.
const RendererOptions& checked(const RendererOptions& o) {
  if (epoxy_gl_version() < 33 || !epoxy_is_desktop_gl())
    throw std::runtime_error("render: needs a desktop OpenGL 3.3 core context, this one is " +
                             std::to_string(epoxy_gl_version() / 10) + "." + std::to_string(epoxy_gl_version() % 10));
  return o;
}

RendererOptions clamped(RendererOptions o) {
  o.shadow_map_size = std::clamp(o.shadow_map_size, 256, 8192);
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  o.msaa_samples = std::clamp(o.msaa_samples, 0, std::max(0, int(max_samples)));
  return o;
}

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  GLuint white_tex = 0, flat_normal_tex = 0;  // stand-ins for a material's missing textures
  CharacterPass characters;
  ShadowPass shadow;
  BackgroundPass background;
  FxaaPass fxaa;
  SceneTarget scene_buffer;  // the frame is drawn here (multisampled when asked), then blitted to the target
  std::map<const Model*, std::weak_ptr<GpuModel>> gpu_cache;
  std::vector<CharacterInstance> instances;
  Camera camera;
  Lighting lighting;
  SceneOptions scene;
  FrameStats stats;

  explicit Impl(const RendererOptions& o) : options(clamped(checked(o))), shadow(options.shadow_map_size) {
    white_tex = make_solid_texture(255, 255, 255, true);
    flat_normal_tex = make_solid_texture(128, 128, 255, false);
  }

  ~Impl() {
    for (auto& inst : instances) release(inst);
    for (auto& [model, weak] : gpu_cache)
      if (auto g = weak.lock()) release(*g);
    GLuint tex[] = {white_tex, flat_normal_tex};
    glDeleteTextures(2, tex);
    scene_buffer.release();
  }

  int add(std::shared_ptr<const Model> model) {
    if (!model) throw std::invalid_argument("render: add_character needs a model");
    auto& weak = gpu_cache[model.get()];
    std::shared_ptr<GpuModel> gpu = weak.lock();
    if (!gpu) {
      gpu = upload_model(*model, white_tex, flat_normal_tex);
      weak = gpu;
    }
    instances.push_back(make_instance(std::move(model), std::move(gpu)));
    return int(instances.size()) - 1;
  }

  CharacterInstance& at(int id) {
    if (id < 0 || id >= int(instances.size())) throw std::out_of_range("render: no character " + std::to_string(id));
    return instances[id];
  }

  void render(unsigned target, int width, int height) {
    stats = FrameStats{};
    if (width <= 0 || height <= 0) return;
    auto t0 = Clock::now();
    for (auto& inst : instances)
      if (inst.visible) update(inst, stats.morph_vertices);
    stats.cpu_ms = ms_since(t0);

    auto t1 = Clock::now();
    glm::mat4 view_proj = camera.projection(float(width) / float(height)) * camera.view();
    // The posed characters' boxes, once a frame: the shadow fit, the ground footprint and FXAA use them.
    std::vector<glm::vec3> box_min, box_max;
    character_boxes(instances, box_min, box_max);
    glm::vec3 centre(0.0f);
    float radius = 1.0f;
    bool have = bounding_sphere(box_min, box_max, centre, radius);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    ShadowMapView shadow_map = shadow.off();
    if (lighting.shadows && options.shadow_map && have)
      shadow_map = shadow.draw(box_min, box_max, centre, radius, lighting.key_direction,
                               [&](const glm::mat4& light_vp, float texel_m) {
                                 // A shadow map texel, times the tolerance, is what the map can resolve.
                                 characters.draw_depth(instances, light_vp, options.lod_shadow_texels * texel_m, stats);
                               });

    const float scale = std::clamp(options.render_scale, 0.1f, 1.0f);
    // A multisampled buffer resolves only at its own size: scaled, the scale-up is the smoothing.
    int samples = options.msaa_samples > 1 && scale == 1.0f ? options.msaa_samples : 0;
    const int out_width = width, out_height = height;
    width = std::max(1, int(std::lround(float(width) * scale)));
    height = std::max(1, int(std::lround(float(height) * scale)));
    const bool scaled = width != out_width || height != out_height;
    bool fresh_scene = scene_buffer.ensure(width, height, samples);
    glViewport(0, 0, width, height);
    BackgroundFrame bg;
    bg.camera = camera;
    bg.lighting = lighting;
    bg.scene = scene;
    bg.view_proj = view_proj;
    bg.width = width;
    bg.height = height;
    bg.samples = samples;
    bg.terrace = scene.ground && have;
    bg.terrace_centre = terrace_centre(instances);
    bg.contacts = contact_shadows(instances);
    bg.shadow = shadow_map;
    background.fill(scene_buffer.framebuffer(), fresh_scene, options.cache_background, bg, box_min, box_max, stats);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    characters.draw_lit(instances, camera, view_proj, lighting, shadow_map, options.lod_pixel_error, height, stats);

    glBindFramebuffer(GL_READ_FRAMEBUFFER, scene_buffer.framebuffer());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
    glBlitFramebuffer(0, 0, width, height, 0, 0, out_width, out_height, GL_COLOR_BUFFER_BIT, scaled ? GL_LINEAR : GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glViewport(0, 0, out_width, out_height);
    if (samples == 0 && options.fxaa && !scaled)
      stats.smoothed_pixels = fxaa.draw(scene_buffer.color_texture(), box_min, box_max, view_proj, width, height);
    glUseProgram(0);
    stats.submit_ms = ms_since(t1);
  }
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Renderer::~Renderer() = default;

int Renderer::add_character(std::shared_ptr<const Model> model) { return impl_->add(std::move(model)); }
void Renderer::set_pose(int id, const CharacterPose& pose) {
  CharacterInstance& inst = impl_->at(id);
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
void Renderer::set_backdrop(const Backdrop& backdrop) { impl_->background.set_backdrop(backdrop); }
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
