// Offscreen back end: EGL on Mesa's surfaceless platform (no X server, no GPU: llvmpipe), libepoxy loading.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <mutex>

#include "dubravka/render/context.hpp"
#include "dubravka/render/quality.hpp"
#include "dubravka/render/renderer.hpp"

namespace dubravka::render {
namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  return std::string("offscreen rendering: ") + what + " failed (EGL error " + code + ")";
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// EGL display connections are per process: eglTerminate would destroy every context on the display, so it
// runs only when the last OffscreenContext goes.
std::mutex display_mutex;
int display_users = 0;

}  // namespace

struct OffscreenContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>()) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_extension(client, "EGL_MESA_platform_surfaceless"))
    impl_->display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY) impl_->display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (impl_->display == EGL_NO_DISPLAY) throw ContextError("offscreen rendering: no EGL display (is Mesa's libEGL installed?)");
  EGLint major = 0, minor = 0;
  std::unique_lock lock(display_mutex);
  if (!eglInitialize(impl_->display, &major, &minor)) throw ContextError(egl_error("eglInitialize"));
  ++display_users;
  auto give_up = [&](const std::string& why) {
    if (--display_users == 0) eglTerminate(impl_->display);
    throw ContextError(why);
  };
  if (!eglBindAPI(EGL_OPENGL_API)) give_up(egl_error("eglBindAPI(OpenGL)"));
  EGLConfig config = nullptr;
  EGLint count = 0;
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  eglChooseConfig(impl_->display, config_attribs, &config, 1, &count);
  const char* ext = eglQueryString(impl_->display, EGL_EXTENSIONS);
  if (count < 1 && !has_extension(ext, "EGL_KHR_no_config_context")) give_up("offscreen rendering: no EGL config for desktop OpenGL");
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  impl_->context = eglCreateContext(impl_->display, count ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attribs);
  if (impl_->context == EGL_NO_CONTEXT) give_up(egl_error("creating an OpenGL 3.3 core context"));
  lock.unlock();
  make_current();
}

OffscreenContext::~OffscreenContext() {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(impl_->display, impl_->context);
  std::lock_guard lock(display_mutex);
  if (--display_users == 0) {
    eglTerminate(impl_->display);
    eglReleaseThread();
  }
}

void OffscreenContext::make_current() {
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw ContextError(egl_error("eglMakeCurrent (surfaceless)"));
}

void OffscreenContext::release_current() { eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

std::string OffscreenContext::renderer_name() const { return current_renderer_name(); }

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) { allocate(); }
OffscreenTarget::~OffscreenTarget() { free(); }

void OffscreenTarget::allocate() {
  if (width_ <= 0 || height_ <= 0 || width_ > 16384 || height_ > 16384)
    throw ContextError("offscreen rendering: bad image size " + std::to_string(width_) + "x" + std::to_string(height_));
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width_, height_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw ContextError("offscreen rendering: framebuffer incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void OffscreenTarget::free() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  GLuint rb[] = {color_, depth_};
  if (color_) glDeleteRenderbuffers(2, rb);
  fbo_ = color_ = depth_ = 0;
}

void OffscreenTarget::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  free();
  width_ = width;
  height_ = height;
  allocate();
}

cv::Mat OffscreenTarget::read() const { return read_framebuffer(fbo_, width_, height_); }

}  // namespace dubravka::render
