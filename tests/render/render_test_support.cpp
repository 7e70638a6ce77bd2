#include "render_test_support.hpp"

#include <cstdlib>

#include <opencv2/imgcodecs.hpp>

namespace dubravka::render::test {

std::filesystem::path assets() {
  if (const char* s = std::getenv("DUBRAVKA_SHARED")) return std::filesystem::path(s) / "assets";
  return DUBRAVKA_SHARED_ASSETS;
}
std::filesystem::path dubravka_glb() { return assets() / "characters/dubravka/dubravka.glb"; }
std::filesystem::path data_dir() { return std::filesystem::path(DUBRAVKA_TEST_DATA) / "data"; }
std::filesystem::path out_dir() { return DUBRAVKA_RENDER_OUT; }

std::shared_ptr<const Model> dubravka() {
  static std::shared_ptr<const Model> m = std::make_shared<const Model>(load_model(dubravka_glb()));
  return m;
}

void pin_software_rendering() {
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  setenv("LP_NUM_THREADS", "2", 0);
}

OffscreenRenderer& offscreen(cv::Size size) {
  pin_software_rendering();
  static std::unique_ptr<OffscreenRenderer> r;
  if (!r) r = std::make_unique<OffscreenRenderer>(size);
  r->resize(size);
  return *r;
}

CharacterPose neutral_pose(const Model& m) { return relaxed_pose(m, "dubravka"); }

CharacterPose smile_pose(const Model& m) {
  CharacterPose p = neutral_pose(m);
  for (const char* t : {"h_expressions.RsmileOpen_h", "h_expressions.LsmileOpen_h"}) set_morph(p, t, 0.9f);
  for (const char* t : {"h_expressions.Rsquint_h", "h_expressions.Lsquint_h"}) set_morph(p, t, 0.6f);
  return p;
}

CharacterPose viseme_pose(const Model& m) {
  CharacterPose p = neutral_pose(m);
  set_morph(p, "h_expressions.AE_AA_h", 1.0f);
  set_morph(p, "h_expressions.MouthOpen_h", 0.4f);
  return p;
}

CharacterPose gaze_left_pose(const Model& m) {
  CharacterPose p = neutral_pose(m);
  turn_eyes(m, p, 25.0f, 0.0f);
  return p;
}

CharacterPose gesture_pose(const Model& m) {
  CharacterPose p = neutral_pose(m);
  // Right upper arm forward and out, forearm raised, palm turned up: "over there, the walls".
  rotate_joint(m, p, "RightArm", axis_angle({1, 0, 0}, -45.0f));
  rotate_joint(m, p, "RightArm", axis_angle({0, 0, 1}, -20.0f));
  rotate_joint(m, p, "RightForeArm", axis_angle({1, 0, 0}, -55.0f));
  rotate_joint(m, p, "RightHand", axis_angle({0, 0, 1}, -30.0f));
  turn_head(m, p, -12.0f, 3.0f);
  return p;
}

void save(const std::string& name, const cv::Mat& image) {
  std::filesystem::create_directories(out_dir());
  cv::imwrite((out_dir() / (name + ".png")).string(), image);
}

}  // namespace dubravka::render::test
