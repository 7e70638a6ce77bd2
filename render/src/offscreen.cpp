#include "dubravka/render/offscreen.hpp"

#include <epoxy/gl.h>

namespace dubravka::render {

OffscreenRenderer::OffscreenRenderer(cv::Size size, const RendererOptions& options, Quality quality)
    : context_(std::make_unique<OffscreenContext>()) {
  context_->make_current();
  target_ = std::make_unique<OffscreenTarget>(size.width, size.height);
  renderer_ = std::make_unique<Renderer>(with_quality(options, quality));
}

OffscreenRenderer::~OffscreenRenderer() {
  context_->make_current();
  renderer_.reset();
  target_.reset();
}

void OffscreenRenderer::resize(cv::Size size) {
  context_->make_current();
  target_->resize(size.width, size.height);
}

cv::Mat OffscreenRenderer::render() {
  context_->make_current();
  renderer_->render(target_->framebuffer(), target_->width(), target_->height());
  return target_->read();
}

cv::Mat OffscreenRenderer::render(const std::function<void(unsigned, int, int)>& overlay) {
  context_->make_current();
  renderer_->render(target_->framebuffer(), target_->width(), target_->height());
  if (overlay) overlay(target_->framebuffer(), target_->width(), target_->height());
  return target_->read();
}

void OffscreenRenderer::render_and_wait() {
  context_->make_current();
  renderer_->render(target_->framebuffer(), target_->width(), target_->height());
  glFinish();
}

}  // namespace dubravka::render
