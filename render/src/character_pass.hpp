#pragma once
// Draws the characters: lit and textured into the scene buffer, or depth only (the shadow map). Each
// primitive at the coarsest level of detail whose error stays under the given bound.
#include <vector>

#include "character_gpu.hpp"
#include "dubravka/render/camera.hpp"
#include "dubravka/render/renderer.hpp"
#include "gl_program.hpp"
#include "lit_program.hpp"

namespace dubravka::render {

class CharacterPass {
 public:
  CharacterPass();
  ~CharacterPass();
  CharacterPass(const CharacterPass&) = delete;
  CharacterPass& operator=(const CharacterPass&) = delete;

  // `lod_pixel_error`: RendererOptions::lod_pixel_error; `height`: the frame's, in pixels.
  void draw_lit(std::vector<CharacterInstance>& instances, const Camera& camera, const glm::mat4& view_proj,
                const Lighting& lighting, const ShadowMapView& shadow, float lod_pixel_error, int height, FrameStats& stats);
  // `max_error_m`: the largest geometric error (metres) that cannot be seen in this view; 0: full detail.
  void draw_depth(std::vector<CharacterInstance>& instances, const glm::mat4& view_proj, float max_error_m, FrameStats& stats);

 private:
  // `lit`: draw with the lit programs (the plain one or the normal-mapped one, by primitive), else `depth_`.
  void draw(CharacterInstance& inst, bool lit, float max_error_m, FrameStats& stats);
  GlProgram lit_, lit_normal_mapped_, depth_;
};

}  // namespace dubravka::render
