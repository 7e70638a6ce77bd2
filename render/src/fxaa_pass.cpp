#include "fxaa_pass.hpp"

#include <algorithm>
#include <cmath>

#include "ground_footprint.hpp"
#include "shaders.hpp"

namespace dubravka::render {

FxaaPass::FxaaPass() : program_(shaders::kBackgroundVertex, shaders::kFxaaFragment, "fxaa") {
  glGenVertexArrays(1, &empty_vao_);
}

FxaaPass::~FxaaPass() {
  program_.destroy();
  glDeleteVertexArrays(1, &empty_vao_);
}

std::size_t FxaaPass::draw(unsigned scene_texture, const std::vector<glm::vec3>& box_min,
                           const std::vector<glm::vec3>& box_max, const glm::mat4& view_proj, int width, int height) {
  if (box_min.empty()) return 0;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  bool whole = false;  // a box reaches behind the camera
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
  if (ix1 <= ix0 || iy1 <= iy0) return 0;
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glEnable(GL_SCISSOR_TEST);
  glScissor(ix0, iy0, ix1 - ix0, iy1 - iy0);
  glUseProgram(program_.id());
  glUniform1i(program_["u_scene"], 0);
  glUniform2f(program_["u_texel"], 1.0f / float(width), 1.0f / float(height));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, scene_texture);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  return std::size_t(ix1 - ix0) * std::size_t(iy1 - iy0);
}

}  // namespace dubravka::render
