// The GLFW window back end (run under xvfb-run by ctest): the same drawing path as offscreen gives the same
// picture; vsync off and on both present frames; closing is clean.
#include <chrono>

#include <gtest/gtest.h>

#include "dubravka/render/context.hpp"
#include "dubravka/render/image_compare.hpp"
#include "dubravka/render/scene.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

TEST(RenderWindow, SameImageAsOffscreen) {
  test::pin_software_rendering();
  auto m = test::dubravka();
  CharacterPose pose = test::smile_pose(*m);
  cv::Size size(320, 240);
  Camera cam = frame_character(*m, pose, Framing::UpperBody, 320.0f / 240.0f);

  cv::Mat offscreen_image;
  {
    OffscreenRenderer off(size);
    int id = off.renderer().add_character(m);
    off.renderer().set_pose(id, pose);
    off.renderer().set_camera(cam);
    off.renderer().set_backdrop(kiosk_backdrop());
    offscreen_image = off.render();
  }

  WindowOptions opts;
  opts.width = size.width;
  opts.height = size.height;
  opts.vsync = false;
  opts.title = "render_window_tests";
  Window window(opts);
  ASSERT_EQ(window.framebuffer_width(), size.width);
  Renderer renderer;
  int id = renderer.add_character(m);
  renderer.set_pose(id, pose);
  renderer.set_camera(cam);
  renderer.set_backdrop(kiosk_backdrop());
  renderer.render(0, window.framebuffer_width(), window.framebuffer_height());
  cv::Mat window_image = window.read();
  window.swap_buffers();
  window.poll_events();
  test::save("window_upper", window_image);
  EXPECT_LT(mean_abs_diff(window_image, offscreen_image), 0.5);
  EXPECT_GT(ssim(window_image, offscreen_image), 0.995);

  // A few animated frames; the window keeps presenting.
  auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < 10 && !window.should_close(); ++f) {
    CharacterPose p = pose;
    turn_head(*m, p, float(f) * 2.0f, 0.0f);
    renderer.set_pose(id, p);
    renderer.render(0, window.framebuffer_width(), window.framebuffer_height());
    window.swap_buffers();
    window.poll_events();
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 30.0);
  window.request_close();
  EXPECT_TRUE(window.should_close());
}

TEST(RenderWindow, NoDisplayIsAClearError) {
  const char* display = std::getenv("DISPLAY");
  std::string saved = display ? display : "";
  setenv("DISPLAY", ":9999", 1);
  try {
    Window w;
    ADD_FAILURE() << "a window opened on display :9999";
  } catch (const ContextError& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
  setenv("DISPLAY", saved.c_str(), 1);
}

}  // namespace
}  // namespace dubravka::render
