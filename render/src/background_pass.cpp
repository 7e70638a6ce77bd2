#include "background_pass.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include <glm/gtc/type_ptr.hpp>
#include <opencv2/imgproc.hpp>

#include "ground_footprint.hpp"
#include "gl_texture.hpp"
#include "shaders.hpp"

namespace dubravka::render {
namespace {

// Everything the cached background was drawn with (contacts and shadows are not in the cache).
bool same_cache(const BackgroundFrame& a, const BackgroundFrame& b) {
  auto cam = [](const Camera& c) { return std::tie(c.position, c.target, c.up, c.fov_y_deg, c.near_clip, c.far_clip); };
  auto light = [](const Lighting& l) {
    return std::tie(l.level, l.key_direction, l.key_color, l.key, l.fill, l.rim, l.ambient, l.shadows, l.exposure);
  };
  return a.width == b.width && a.height == b.height && a.samples == b.samples && cam(a.camera) == cam(b.camera) &&
         light(a.lighting) == light(b.lighting) && a.terrace == b.terrace &&
         a.scene.ground_radius == b.scene.ground_radius && a.terrace_centre == b.terrace_centre;
}

}  // namespace

BackgroundPass::BackgroundPass() {
  std::string head = "#version 330 core\n";
  sky_ = GlProgram(shaders::kBackgroundVertex, shaders::kBackgroundFragment, "background");
  terrace_ = GlProgram(shaders::kGroundVertex, head + shaders::kLighting + shaders::kGroundFragment, "ground");
  glGenVertexArrays(1, &empty_vao_);
  white_ = make_solid_texture(255, 255, 255, true);
}

BackgroundPass::~BackgroundPass() {
  sky_.destroy();
  terrace_.destroy();
  GLuint tex[] = {white_, backdrop_tex_};
  glDeleteTextures(2, tex);
  glDeleteVertexArrays(1, &empty_vao_);
  cache_.release();
}

void BackgroundPass::set_backdrop(const Backdrop& b) {
  backdrop_ = b;
  cached_.reset();
  if (backdrop_tex_) glDeleteTextures(1, &backdrop_tex_);
  backdrop_tex_ = 0;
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
  backdrop_tex_ = make_texture(img, t, true);
}

void BackgroundPass::fill(unsigned scene_fbo, bool scene_fresh, bool use_cache, const BackgroundFrame& f,
                          const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max, FrameStats& stats) {
  if (!use_cache) {
    glBindFramebuffer(GL_FRAMEBUFFER, scene_fbo);
    draw(f, f.shadow, f.contacts, true);
    stats.ground_pixels = std::size_t(f.width) * std::size_t(f.height);
    return;
  }
  if (cache_.ensure(f.width, f.height, f.samples) || scene_fresh || !cached_ || !same_cache(*cached_, f)) {
    glBindFramebuffer(GL_FRAMEBUFFER, cache_.framebuffer());
    ShadowMapView no_shadow = f.shadow;
    no_shadow.on = false;
    no_shadow.matrix = glm::mat4(1.0f);
    draw(f, no_shadow, {}, true);
    cached_ = f;
    ++stats.background_draws;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_.framebuffer());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scene_fbo);
  glBlitFramebuffer(0, 0, f.width, f.height, 0, 0, f.width, f.height, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, scene_fbo);
  if (!f.terrace) return;
  PixelRect rect = ground_footprint(box_min, box_max, f.contacts, f.shadow.on, glm::normalize(f.lighting.key_direction),
                                    f.view_proj, f.width, f.height);
  if (rect.empty()) return;
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.width, rect.height);
  draw(f, f.shadow, f.contacts, false);
  glDisable(GL_SCISSOR_TEST);
  stats.ground_pixels = std::size_t(rect.width) * std::size_t(rect.height);
}

void BackgroundPass::draw(const BackgroundFrame& f, const ShadowMapView& shadow, const std::vector<glm::vec4>& contacts,
                          bool clear) {
  if (clear) {
    glClearColor(0.5f, 0.6f, 0.7f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram(sky_.id());
  glm::mat4 inv = glm::inverse(f.view_proj);
  glUniformMatrix4fv(sky_["u_inv_view_proj"], 1, GL_FALSE, glm::value_ptr(inv));
  glUniform3fv(sky_["u_camera_pos"], 1, glm::value_ptr(f.camera.position));
  int mode = backdrop_tex_ ? (backdrop_.mode == BackdropMode::Screen ? 2 : 1) : 0;
  glUniform1i(sky_["u_mode"], mode);
  float hfov = glm::radians(std::clamp(backdrop_.horizontal_fov_deg, 5.0f, 360.0f));
  float vfov = backdrop_.image.empty() ? hfov : hfov * float(backdrop_.image.rows) / float(backdrop_.image.cols);
  glUniform1f(sky_["u_hfov"], hfov);
  glUniform1f(sky_["u_vfov"], vfov);
  glUniform1f(sky_["u_horizon"], backdrop_.horizon);
  // A narrow field magnifies the backdrop: blur it like a lens focused on the guide would.
  float blur = backdrop_.depth_of_field *
               std::clamp(std::log2(32.0f / std::max(f.camera.fov_y_deg, 1.0f)) * 1.4f + 0.6f, 0.0f, 4.0f);
  glUniform1f(sky_["u_blur"], blur);
  glm::vec3 key = glm::normalize(f.lighting.key_direction);
  glUniform3fv(sky_["u_sun_dir"], 1, glm::value_ptr(key));
  glUniform1i(sky_["u_backdrop"], 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, backdrop_tex_ ? backdrop_tex_ : white_);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  if (!f.terrace) return;

  // The terrace is the first thing with depth: it always passes (its depth may already be there).
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  use_lit_program(terrace_, f.lighting, f.camera.position, f.view_proj, shadow);
  glUniform3fv(terrace_["u_ground_center"], 1, glm::value_ptr(f.terrace_centre));
  glUniform1f(terrace_["u_ground_radius"], std::max(f.scene.ground_radius, 0.5f));
  glUniform1i(terrace_["u_contact_count"], int(contacts.size()));
  if (!contacts.empty()) glUniform4fv(terrace_["u_contacts"], GLsizei(contacts.size()), glm::value_ptr(contacts[0]));
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glDisable(GL_BLEND);
  glDepthFunc(GL_LEQUAL);
}

}  // namespace dubravka::render
