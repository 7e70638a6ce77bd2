// Window back end: GLFW (X11; under Xvfb in tests), OpenGL 3.3 core, fullscreen option, vsync.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <mutex>
#include <vector>

#include "dubravka/render/context.hpp"
#include "dubravka/render/renderer.hpp"

namespace dubravka::render {
namespace {

std::mutex glfw_mutex;
int glfw_users = 0;
std::string last_glfw_error;

void on_glfw_error(int, const char* description) { last_glfw_error = description ? description : "unknown"; }

void glfw_acquire() {
  std::lock_guard lock(glfw_mutex);
  if (glfw_users == 0) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) throw ContextError("window: GLFW cannot start (" + last_glfw_error + "); is there a display (DISPLAY)?");
  }
  ++glfw_users;
}

void glfw_release() {
  std::lock_guard lock(glfw_mutex);
  if (--glfw_users == 0) glfwTerminate();
}

}  // namespace

struct Window::Impl {
  GLFWwindow* window = nullptr;
  std::function<void(int, int)> key_handler;
  std::function<void(int, int, double, double)> mouse_handler;
  std::string monitor, monitor_warning;
};

Window::Window(const WindowOptions& options) : impl_(std::make_unique<Impl>()) {
  glfw_acquire();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 0);  // the renderer multisamples itself
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  GLFWmonitor* monitor = nullptr;
  int width = options.width, height = options.height;
  if (options.fullscreen) {
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    std::vector<std::string> names;
    for (int i = 0; i < count; ++i) names.emplace_back(glfwGetMonitorName(monitors[i]) ? glfwGetMonitorName(monitors[i]) : "");
    const int chosen = choose_monitor(names, options.monitor, &impl_->monitor_warning);
    monitor = chosen >= 0 ? monitors[chosen] : glfwGetPrimaryMonitor();
    if (chosen >= 0) impl_->monitor = names[static_cast<std::size_t>(chosen)];
    if (monitor) {
      const GLFWvidmode* mode = glfwGetVideoMode(monitor);
      width = mode->width;
      height = mode->height;
      glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
    }
  }
  impl_->window = glfwCreateWindow(width, height, options.title.c_str(), monitor, nullptr);
  if (!impl_->window) {
    glfw_release();
    throw ContextError("window: cannot open an OpenGL 3.3 core window (" + last_glfw_error + ")");
  }
  glfwSetWindowUserPointer(impl_->window, impl_.get());
  glfwSetKeyCallback(impl_->window, [](GLFWwindow* w, int key, int, int action, int) {
    auto* impl = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    if (impl && impl->key_handler) impl->key_handler(key, action);
  });
  glfwSetMouseButtonCallback(impl_->window, [](GLFWwindow* w, int button, int action, int) {
    auto* impl = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    if (!impl || !impl->mouse_handler) return;
    // The cursor comes in screen coordinates; the overlay lays out in framebuffer pixels (HiDPI differs).
    double x = 0, y = 0;
    int ww = 1, wh = 1, fw = 1, fh = 1;
    glfwGetCursorPos(w, &x, &y);
    glfwGetWindowSize(w, &ww, &wh);
    glfwGetFramebufferSize(w, &fw, &fh);
    impl->mouse_handler(button, action, x * fw / std::max(1, ww), y * fh / std::max(1, wh));
  });
  make_current();
  glfwSwapInterval(options.vsync ? 1 : 0);
}

Window::~Window() {
  glfwDestroyWindow(impl_->window);
  glfw_release();
}

void Window::make_current() { glfwMakeContextCurrent(impl_->window); }
bool Window::should_close() const { return glfwWindowShouldClose(impl_->window); }
void Window::request_close() { glfwSetWindowShouldClose(impl_->window, GLFW_TRUE); }
void Window::poll_events() { glfwPollEvents(); }
void Window::swap_buffers() { glfwSwapBuffers(impl_->window); }
const std::string& Window::monitor() const { return impl_->monitor; }
const std::string& Window::monitor_warning() const { return impl_->monitor_warning; }

int Window::framebuffer_width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(impl_->window, &w, &h);
  return w;
}
int Window::framebuffer_height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(impl_->window, &w, &h);
  return h;
}
cv::Mat Window::read() const {
  glReadBuffer(GL_BACK);
  return read_framebuffer(0, framebuffer_width(), framebuffer_height());
}
void Window::on_key(std::function<void(int, int)> handler) { impl_->key_handler = std::move(handler); }
void Window::on_mouse_button(std::function<void(int, int, double, double)> handler) {
  impl_->mouse_handler = std::move(handler);
}

}  // namespace dubravka::render
