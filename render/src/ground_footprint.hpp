#pragma once
// Where the characters darken the ground: their shadow cast by the key light onto the plane y = 0 and their
// contact shadows, as a pixel rectangle. Everything outside it looks the same whatever the characters do, so
// the renderer draws it once and only redraws this rectangle each frame.
#include <span>

#include <glm/glm.hpp>

namespace dubravka::render {

// Corner `c` (0..7: bit 0 picks x, bit 1 y, bit 2 z from `hi` instead of `lo`) of an axis-aligned box.
inline glm::vec3 box_corner(glm::vec3 lo, glm::vec3 hi, int c) {
  return {(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
}

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;  // GL convention: y from the bottom
  bool empty() const { return width <= 0 || height <= 0; }
};

// `boxes`: world-space corners' min/max of each character (rest bounds placed by its root), `contacts`:
// ellipses (xz centre, xz radii) of the contact shadows, `towards_light`: unit direction to the key light (no
// shadow when `shadows` is false). The whole frame when the shadow could reach the horizon or the camera.
PixelRect ground_footprint(std::span<const glm::vec3> box_min, std::span<const glm::vec3> box_max,
                           std::span<const glm::vec4> contacts, bool shadows, glm::vec3 towards_light,
                           const glm::mat4& view_proj, int width, int height);

}  // namespace dubravka::render
