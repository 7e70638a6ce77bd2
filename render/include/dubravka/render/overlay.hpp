#pragma once
// Flat 2D drawing over a rendered frame (player controls, timeline strip): coloured rectangles and
// triangles, and text labels, in pixel coordinates with the origin at the top left. Labels are rasterised
// once by OpenCV into textures and drawn as quads; everything else is plain OpenGL geometry. Needs a
// current OpenGL 3.3 core context; knows nothing of what it draws.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace dubravka::render {

class Overlay {
 public:
  Overlay();
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  void rect(float x, float y, float w, float h, const glm::vec4& rgba);
  void triangle(glm::vec2 a, glm::vec2 b, glm::vec2 c, const glm::vec4& rgba);
  // `height` is the text's cap height in pixels; (x, y) its top left.
  void text(const std::string& label, float x, float y, float height, const glm::vec4& rgba);
  // Width in pixels `text` would take at `height`.
  float text_width(const std::string& label, float height);

  // Blends everything queued since the last draw over `framebuffer` (0 = the window's) and clears the queue.
  void draw(unsigned framebuffer, int width, int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::render
