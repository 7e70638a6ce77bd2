// The kiosk in a window: GLFW on this (the main) thread drawing at the display's rate (vsync), the
// pipeline on a thread of its own; they meet only at the newest pose, copied under a lock.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <opencv2/imgcodecs.hpp>

#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/render/context.hpp"
#include "dubravka/render/quality.hpp"
#include "view_health.hpp"
#include "view_stage.hpp"

namespace dubravka::kiosk {

bool display_available() {
  bool named = false;
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* v = std::getenv(name);
    named = named || (v && *v);
  }
  if (!named) return false;
  try {
    render::WindowOptions probe;
    probe.width = probe.height = 64;
    probe.visible = false;
    render::Window window(probe);
    return true;
  } catch (const render::ContextError&) {
    return false;
  }
}

WindowResult show_in_window(Bus& bus, const ViewOptions& options, bool fullscreen, const std::function<void()>& pipeline,
                            const std::function<void()>& stop, const std::string& screenshot) {
  validate(options);
  const cv::Size size = parse_size(options.size);
  render::WindowOptions wo;
  wo.width = size.width;
  wo.height = size.height;
  wo.fullscreen = fullscreen;
  wo.monitor = options.monitor;
  wo.title = "Dubravka";
  render::Window window(wo);  // throws ContextError: nothing has started yet
  if (fullscreen && !window.monitor_warning().empty()) std::cerr << "dubravka: warning: " << window.monitor_warning() << "\n";
  if (fullscreen && !window.monitor().empty()) std::cerr << "dubravka: fullscreen on monitor '" << window.monitor() << "'\n";
  const render::Quality quality = render::window_quality(options.quality);
  std::cerr << "dubravka: drawing at " << render::quality_name(quality) << " quality on " << render::current_renderer_name() << "\n";
  render::Renderer renderer(render::with_quality(render::RendererOptions{}, quality));
  const int fw = window.framebuffer_width(), fh = std::max(1, window.framebuffer_height());
  Stage stage(renderer, options, float(fw) / float(fh));

  std::unique_ptr<HealthPanel> health;
  std::unique_ptr<render::Overlay> overlay;
  if (options.health_overlay) {
    health = std::make_unique<HealthPanel>(bus);
    overlay = std::make_unique<render::Overlay>();
  }
  std::mutex mutex;
  std::optional<CharacterPose> newest;
  Subscription poses = subscribe_poses(bus, [&](const Message&, const CharacterPose& p) {
    std::lock_guard lock(mutex);
    newest = p;
  });
  bool stopped = false;
  auto close = [&] {
    if (!stopped && stop) stop();
    stopped = true;
  };
  window.on_key([&](int key, int action) {
    if (action == GLFW_PRESS && (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q)) window.request_close();
  });

  std::atomic<bool> done{false};
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      pipeline();
    } catch (...) {
      failure = std::current_exception();
    }
    done = true;
  });
  // A measurement for the user (frames per second), not the pipeline's time.
  const auto began = std::chrono::steady_clock::now();
  WindowResult result;
  cv::Mat last;
  while (!done) {
    window.poll_events();
    if (window.should_close()) {
      close();
      break;  // the pipeline ends on its own; the window is not drawn meanwhile
    }
    std::optional<CharacterPose> pose;
    {
      std::lock_guard lock(mutex);
      pose.swap(newest);
    }
    if (pose) stage.show(*pose);
    renderer.render(0, fw, fh);
    if (health) {
      health->queue(*overlay, fw, fh);
      overlay->draw(0, fw, fh);
    }
    if (!screenshot.empty()) last = window.read();
    window.swap_buffers();
    ++result.frames;
    if (options.on_frame) options.on_frame();
  }
  worker.join();
  poses.unsubscribe();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  if (!screenshot.empty() && !last.empty() && !cv::imwrite(screenshot, last))
    throw std::runtime_error("cannot write the screenshot " + screenshot);
  if (failure) std::rethrow_exception(failure);
  return result;
}

}  // namespace dubravka::kiosk
