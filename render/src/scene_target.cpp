#include "scene_target.hpp"

#include <stdexcept>

#include <epoxy/gl.h>

#include "gl_texture.hpp"

namespace dubravka::render {

SceneTarget::~SceneTarget() { release(); }

void SceneTarget::release() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteRenderbuffers(1, &color_);
  if (color_tex_) glDeleteTextures(1, &color_tex_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  fbo_ = color_ = color_tex_ = depth_ = 0;
  width_ = height_ = samples_ = 0;
}

bool SceneTarget::ensure(int width, int height, int samples) {
  if (fbo_ && width == width_ && height == height_ && samples == samples_) return false;
  release();
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  if (samples > 0) {
    glGenRenderbuffers(1, &color_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  } else {
    glGenTextures(1, &color_tex_);
    glBindTexture(GL_TEXTURE_2D, color_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    set_unmipmapped_clamped_sampling(GL_LINEAR);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_tex_, 0);
  }
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) {
    release();
    throw std::runtime_error("render: the scene framebuffer is incomplete");
  }
  width_ = width;
  height_ = height;
  samples_ = samples;
  return true;
}

}  // namespace dubravka::render
