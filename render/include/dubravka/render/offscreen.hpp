#pragma once
// Offscreen rendering in one object: an EGL context, a Renderer and a target of a fixed size.
#include <functional>
#include <memory>

#include <opencv2/core.hpp>

#include "dubravka/render/context.hpp"
#include "dubravka/render/quality.hpp"
#include "dubravka/render/renderer.hpp"

namespace dubravka::render {

class OffscreenRenderer {
 public:
  // `quality` is applied to `options` once the context exists (Auto looks at its GL_RENDERER). Full by
  // default: offscreen frames are usually a video, where quality matters more than speed.
  explicit OffscreenRenderer(cv::Size size, const RendererOptions& options = {}, Quality quality = Quality::Full);
  ~OffscreenRenderer();
  Renderer& renderer() { return *renderer_; }
  OffscreenContext& context() { return *context_; }
  cv::Size size() const { return {target_->width(), target_->height()}; }
  void resize(cv::Size size);
  // Draws a frame and reads it back (BGR).
  cv::Mat render();
  // The same with `overlay` drawing into the frame's framebuffer (e.g. an Overlay) before the read back.
  cv::Mat render(const std::function<void(unsigned framebuffer, int width, int height)>& overlay);
  // Draws a frame without reading it back (glFinish waits for it): for benchmarks.
  void render_and_wait();

 private:
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<OffscreenTarget> target_;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace dubravka::render
