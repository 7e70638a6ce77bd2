// Offscreen renders of dubravka.glb (neutral, smile, viseme, gaze left, mid-gesture) compared with the
// stored references in tests/render/data/ by SSIM and mean absolute difference. Every render is also written
// to build/.../tests/render/render_out/ for a person to look at. DUBRAVKA_UPDATE_REFERENCES=1 rewrites the
// references (look at them before committing).
#include <cstdlib>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "dubravka/render/image_compare.hpp"
#include "dubravka/render/scene.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

using test::dubravka;

struct Reference {
  const char* name;
  Framing framing;
  CharacterPose (*pose)(const Model&);
  cv::Size size;
};
// What gtest prints for a parameter (its name, not its bytes).
[[maybe_unused]] void PrintTo(const Reference& r, std::ostream* os) { *os << r.name; }

const Reference kReferences[] = {
    {"neutral_full", Framing::FullBody, test::neutral_pose, {240, 320}},
    {"neutral_face", Framing::Face, test::neutral_pose, {224, 224}},
    {"smile_face", Framing::Face, test::smile_pose, {224, 224}},
    {"viseme_aa_face", Framing::Face, test::viseme_pose, {224, 224}},
    {"gaze_left_face", Framing::Face, test::gaze_left_pose, {224, 224}},
    {"gesture_upper", Framing::UpperBody, test::gesture_pose, {256, 256}},
};

cv::Mat draw(const Reference& r, FrameStats* stats = nullptr) {
  auto m = dubravka();
  OffscreenRenderer& off = test::offscreen(r.size);
  static int id = -1;
  static bool scene_set = false;
  if (id < 0) id = off.renderer().add_character(m);
  if (!scene_set) {
    off.renderer().set_backdrop(kiosk_backdrop());
    scene_set = true;
  }
  CharacterPose pose = r.pose(*m);
  off.renderer().set_pose(id, pose);
  off.renderer().set_camera(frame_character(*m, pose, r.framing, float(r.size.width) / float(r.size.height)));
  cv::Mat img = off.render();
  if (stats) *stats = off.renderer().last_stats();
  return img;
}

const Reference& ref(const char* name) {
  for (const auto& r : kReferences)
    if (std::string(r.name) == name) return r;
  throw std::logic_error(name);
}

class RenderReference : public ::testing::TestWithParam<Reference> {};

TEST_P(RenderReference, MatchesStoredImage) {
  const Reference& r = GetParam();
  cv::Mat img = draw(r);
  ASSERT_EQ(img.size(), r.size);
  test::save(r.name, img);
  auto file = test::data_dir() / (std::string(r.name) + ".png");
  if (const char* u = std::getenv("DUBRAVKA_UPDATE_REFERENCES"); u && std::string(u) == "1") {
    cv::imwrite(file.string(), img);
    GTEST_SKIP() << "reference rewritten: " << file;
  }
  cv::Mat expected = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(expected.empty()) << "no reference " << file << " (run with DUBRAVKA_UPDATE_REFERENCES=1)";
  ASSERT_EQ(expected.size(), img.size());
  double mad = mean_abs_diff(img, expected), s = ssim(img, expected);
  RecordProperty("mad", std::to_string(mad));
  RecordProperty("ssim", std::to_string(s));
  double tile = max_tile_mad(img, expected, 8);
  RecordProperty("max_tile_mad", std::to_string(tile));
  EXPECT_LT(mad, 1.5) << r.name;
  EXPECT_GT(s, 0.98) << r.name;
  EXPECT_LT(tile, 4.0) << r.name;
}

INSTANTIATE_TEST_SUITE_P(Dubravka, RenderReference, ::testing::ValuesIn(kReferences),
                         [](const auto& info) { return std::string(info.param.name); });

// The metric must see the differences the references are about: each expression against neutral.
TEST(RenderReferenceMetric, ExpressionsDifferFromNeutral) {
  cv::Mat neutral = draw(ref("neutral_face"));
  for (const char* name : {"smile_face", "viseme_aa_face", "gaze_left_face"}) {
    cv::Mat other = draw(ref(name));
    double s = ssim(neutral, other), mad = mean_abs_diff(neutral, other), tile = max_tile_mad(neutral, other, 8);
    EXPECT_TRUE(s < 0.98 || mad > 1.5 || tile > 4.0) << name << ": ssim " << s << " mad " << mad << " tile " << tile;
  }
}

TEST(RenderDeterminism, SameFrameTwice) {
  cv::Mat a = draw(ref("smile_face")), b = draw(ref("smile_face"));
  EXPECT_EQ(mean_abs_diff(a, b), 0.0);
}

TEST(RenderMorphs, OnlyNonZeroWeightsCost) {
  FrameStats stats;
  draw(ref("neutral_face"), &stats);
  EXPECT_EQ(stats.morph_vertices, 0u);
  draw(ref("viseme_aa_face"), &stats);
  auto m = dubravka();
  std::size_t expected = 0;
  for (const char* t : {"h_expressions.AE_AA_h", "h_expressions.MouthOpen_h"})
    for (auto [mesh, target] : m->morph_index.at(t)) expected += m->meshes[mesh].primitives[0].targets[target].vertices.size();
  EXPECT_EQ(stats.morph_vertices, expected);
  EXPECT_LT(expected, 20000u);  // a few thousand of the 22249 face vertices, not 65 x 22249
}

TEST(RenderScene, RobotAndProceduralSky) {
  auto robot = std::make_shared<const Model>(load_model(test::assets() / "characters/robot_expressive/RobotExpressive.glb"));
  OffscreenRenderer off({200, 200});
  int id = off.renderer().add_character(robot);
  CharacterPose pose;
  off.renderer().set_pose(id, pose);
  off.renderer().set_camera(frame_character(*robot, pose, Framing::FullBody, 1.0f));
  cv::Mat img = off.render();
  test::save("robot_full", img);
  // Sky at the top, the robot's orange body near the centre.
  cv::Vec3b sky = img.at<cv::Vec3b>(2, 2);
  EXPECT_GT(sky[0], sky[2]);  // blue over red
  cv::Scalar centre = cv::mean(img(cv::Rect(80, 60, 40, 80)));
  EXPECT_GT(cv::norm(centre - cv::mean(img(cv::Rect(0, 0, 30, 30)))), 20.0);
}

}  // namespace
}  // namespace dubravka::render
