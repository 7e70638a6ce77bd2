#pragma once
// The two back ends. Both give an OpenGL 3.3 core context in which a Renderer draws with the same code:
// - OffscreenContext: EGL on Mesa's surfaceless platform, no X server or GPU needed (llvmpipe), drawing into
//   an OffscreenTarget (a framebuffer object) that is read back as a BGR image;
// - Window: a GLFW window (windowed or fullscreen, vsync), drawing into framebuffer 0.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace dubravka::render {

class ContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenContext {
 public:
  OffscreenContext();  // throws ContextError
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current();
  void release_current();
  std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A colour + depth framebuffer object of a given size (in the current context).
class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  void resize(int width, int height);
  unsigned framebuffer() const { return fbo_; }
  int width() const { return width_; }
  int height() const { return height_; }
  cv::Mat read() const;  // BGR, waits for the frame to finish

 private:
  void allocate();
  void free();
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

struct WindowOptions {
  std::string title = "Dubravka";
  int width = 1280;
  int height = 720;
  bool fullscreen = false;  // on `monitor` at its current mode
  std::string monitor;      // fullscreen on: "" or "primary", N (1: the first GLFW lists, the primary), or a part of its name
  bool vsync = true;
  bool visible = true;
};

// Which of the connected monitors (names as GLFW gives them, the primary first) `wanted` means, as an
// index into `names`: "" or "primary" the first; "N" the Nth (from 1); else the one whose name is `wanted`,
// or the first that contains it (case ignored). A monitor that is not there: the primary, with `warning`
// saying which was asked for and which are there. -1 when there is no monitor at all.
int choose_monitor(const std::vector<std::string>& names, const std::string& wanted, std::string* warning = nullptr);

class Window {
 public:
  explicit Window(const WindowOptions& options = {});  // throws ContextError (e.g. no display)
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  void make_current();
  bool should_close() const;
  void request_close();
  void poll_events();
  void swap_buffers();
  int framebuffer_width() const;
  int framebuffer_height() const;
  cv::Mat read() const;  // the back buffer as BGR (before swap_buffers)
  // Fullscreen: the monitor it opened on, and why not the one asked for (empty when it was).
  const std::string& monitor() const;
  const std::string& monitor_warning() const;
  // key: a GLFW key code; action: GLFW_PRESS / GLFW_RELEASE / GLFW_REPEAT.
  void on_key(std::function<void(int key, int action)> handler);
  // button: GLFW_MOUSE_BUTTON_LEFT...; x, y: the cursor in framebuffer pixels, origin top left.
  void on_mouse_button(std::function<void(int button, int action, double x, double y)> handler);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::render
