#pragma once
// Fast approximate anti-aliasing (shaders.hpp: kFxaaFragment) from the scene texture into the bound target,
// over the characters' screen rectangle only: the background is smooth already.
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "gl_program.hpp"

namespace dubravka::render {

class FxaaPass {
 public:
  FxaaPass();
  ~FxaaPass();
  FxaaPass(const FxaaPass&) = delete;
  FxaaPass& operator=(const FxaaPass&) = delete;

  // Returns the pixels smoothed (0 when the boxes are off screen).
  std::size_t draw(unsigned scene_texture, const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max,
                   const glm::mat4& view_proj, int width, int height);

 private:
  GlProgram program_;
  GLuint empty_vao_ = 0;
};

}  // namespace dubravka::render
