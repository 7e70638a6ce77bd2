#pragma once
// The static background: the backdrop (panorama, plate or procedural sky) and the terrace under the
// characters. Drawn once into a cache while the camera, light and backdrop stay; each frame the cache is
// copied into the scene buffer and only the rectangle where the characters shade the ground is drawn again
// (ground_footprint.hpp).
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "dubravka/render/renderer.hpp"
#include "gl_program.hpp"
#include "lit_program.hpp"
#include "scene_target.hpp"

namespace dubravka::render {

// What this frame's background depends on.
struct BackgroundFrame {
  Camera camera;
  Lighting lighting;
  SceneOptions scene;
  glm::mat4 view_proj{1.0f};
  int width = 0, height = 0, samples = 0;
  bool terrace = false;                // the terrace is drawn (asked for, and there are characters to stand on it)
  glm::vec3 terrace_centre{0.0f};
  std::vector<glm::vec4> contacts;     // the characters' contact shadows (character_bounds.hpp)
  ShadowMapView shadow;
};

class BackgroundPass {
 public:
  BackgroundPass();
  ~BackgroundPass();
  BackgroundPass(const BackgroundPass&) = delete;
  BackgroundPass& operator=(const BackgroundPass&) = delete;

  // Throws std::invalid_argument for an image that is not 8 bit with 1, 3 or 4 channels.
  void set_backdrop(const Backdrop& backdrop);

  // Fills `scene_fbo` (colour and depth). `scene_fresh`: the scene buffer was just (re)allocated. `use_cache`:
  // RendererOptions::cache_background. The boxes are the characters' (character_bounds.hpp).
  void fill(unsigned scene_fbo, bool scene_fresh, bool use_cache, const BackgroundFrame& frame,
            const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max, FrameStats& stats);

 private:
  // The backdrop, then the terrace over it (into the bound framebuffer, through any scissor set); `clear`:
  // start from an empty colour and depth buffer.
  void draw(const BackgroundFrame& f, const ShadowMapView& shadow, const std::vector<glm::vec4>& contacts, bool clear);

  GlProgram sky_, terrace_;
  GLuint empty_vao_ = 0, white_ = 0, backdrop_tex_ = 0;
  Backdrop backdrop_;
  SceneTarget cache_;
  std::optional<BackgroundFrame> cached_;  // what the cache shows; empty: nothing yet
};

}  // namespace dubravka::render
