#include "ground_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dubravka::render {
namespace {

// Below this height of the key light (sine of its elevation) shadows run towards the horizon.
constexpr float kLowestLight = 0.08f;
// Margin for the soft shadow filter and rounding, metres on the ground and pixels on screen.
constexpr float kGroundMargin = 0.05f;
constexpr int kPixelMargin = 3;

}  // namespace

PixelRect ground_footprint(std::span<const glm::vec3> box_min, std::span<const glm::vec3> box_max,
                           std::span<const glm::vec4> contacts, bool shadows, glm::vec3 towards_light,
                           const glm::mat4& view_proj, int width, int height) {
  PixelRect whole{0, 0, width, height};
  std::vector<glm::vec2> ground;  // xz points whose hull covers every darkened spot
  if (shadows) {
    if (towards_light.y < kLowestLight) return whole;
    glm::vec2 run = glm::vec2(towards_light.x, towards_light.z) / towards_light.y;
    for (std::size_t i = 0; i < box_min.size() && i < box_max.size(); ++i)
      for (int c = 0; c < 8; ++c) {
        glm::vec3 p = box_corner(box_min[i], box_max[i], c);
        glm::vec2 foot(p.x, p.z);
        ground.push_back(foot);
        ground.push_back(foot - run * std::max(p.y, 0.0f));  // away from the light
      }
  }
  for (const glm::vec4& e : contacts)
    for (int c = 0; c < 4; ++c)
      ground.emplace_back(e.x + ((c & 1) ? e.z : -e.z), e.y + ((c & 2) ? e.w : -e.w));
  if (ground.empty()) return {};

  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const glm::vec2& g : ground) {
    lo = glm::min(lo, g);
    hi = glm::max(hi, g);
  }
  lo -= kGroundMargin;
  hi += kGroundMargin;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (int c = 0; c < 4; ++c) {
    glm::vec4 clip = view_proj * glm::vec4((c & 1) ? hi.x : lo.x, 0.0f, (c & 2) ? hi.y : lo.y, 1.0f);
    if (clip.w <= 1e-4f) return whole;  // part of it is behind the camera
    float px = (clip.x / clip.w * 0.5f + 0.5f) * float(width), py = (clip.y / clip.w * 0.5f + 0.5f) * float(height);
    x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
  }
  int ix0 = std::max(0, int(std::floor(x0)) - kPixelMargin), iy0 = std::max(0, int(std::floor(y0)) - kPixelMargin);
  int ix1 = std::min(width, int(std::ceil(x1)) + kPixelMargin), iy1 = std::min(height, int(std::ceil(y1)) + kPixelMargin);
  if (ix1 <= ix0 || iy1 <= iy0) return {};
  return {ix0, iy0, ix1 - ix0, iy1 - iy0};
}

}  // namespace dubravka::render
