// Visitor rendering for perception ground truth: head yaw is visible, symmetric, and the API is simple.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "dubravka/render/image_compare.hpp"
#include "dubravka/render/visitor.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

std::filesystem::path visitor(const char* name) { return test::assets() / "characters/visitors" / name; }

CameraPose head_camera() {
  CameraPose c;
  c.position = {0.0f, 1.62f, 1.2f};
  c.target = {0.0f, 1.58f, 0.0f};
  c.fov_y_deg = 30.0f;
  return c;
}

TEST(RenderVisitor, HeadYawIsVisibleAndMirrorSymmetric) {
  test::pin_software_rendering();
  cv::Size size(160, 160);
  auto path = visitor("White_M_1_Casual.glb");
  cv::Mat front = render_visitor(path, head_camera(), 0, 0, size);
  cv::Mat left = render_visitor(path, head_camera(), 35, 0, size);
  cv::Mat right = render_visitor(path, head_camera(), -35, 0, size);
  test::save("visitor_yaw0", front);
  test::save("visitor_yaw+35", left);
  test::save("visitor_yaw-35", right);
  ASSERT_EQ(front.size(), size);
  ASSERT_EQ(front.type(), CV_8UC3);
  EXPECT_LT(ssim(front, left), 0.9);
  EXPECT_LT(ssim(left, right), 0.9);
  // Turning towards the visitor's left shows the face moved to the image's right: the face's skin moves
  // right of where it was, compared with the head joint (which stays put).
  VisitorScene scene;
  scene.size = size;
  scene.camera = head_camera();
  scene.visitors.push_back({path, glm::vec3(0.0f), 0.0f, 35.0f, 0.0f});
  auto truth = visitor_truth(scene);
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_TRUE(truth[0].in_front);
  EXPECT_NEAR(truth[0].yaw_to_camera_deg, 35.0f, 3.0f);  // seen from the eyes, not the head joint
  EXPECT_NEAR(truth[0].head_pixel.x, 80.0f, 6.0f);
  EXPECT_GT(truth[0].eyes_pixel.x, truth[0].head_pixel.x + 3.0f);  // the eyes swing to the image's right
  scene.visitors[0].head_yaw_deg = -35.0f;
  EXPECT_LT(visitor_truth(scene)[0].eyes_pixel.x, truth[0].head_pixel.x - 3.0f);
}

TEST(RenderVisitor, PitchLightingBackgroundAndTwoVisitors) {
  test::pin_software_rendering();
  cv::Size size(200, 150);
  auto path = visitor("Asian_F_1_Casual.glb");
  cv::Mat level = render_visitor(path, head_camera(), 0, 0, size, 1.0f);
  cv::Mat down = render_visitor(path, head_camera(), 0, -25, size, 1.0f);
  EXPECT_LT(ssim(level, down), 0.95);
  cv::Mat dim = render_visitor(path, head_camera(), 0, 0, size, 0.3f);
  cv::Rect face(80, 40, 40, 50);
  EXPECT_LT(cv::mean(dim(face))[2], cv::mean(level(face))[2] - 15);
  cv::Mat plate(size, CV_8UC3, cv::Scalar(0, 160, 0));
  cv::Mat on_green = render_visitor(path, head_camera(), 0, 0, size, 1.0f, plate);
  EXPECT_EQ(on_green.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 160, 0));

  VisitorScene scene;
  scene.size = {320, 180};
  scene.camera.position = {0.0f, 1.5f, 4.0f};
  scene.camera.target = {0.0f, 1.0f, 0.0f};
  scene.visitors.push_back({visitor("Black_M_1_Casual.glb"), {-0.7f, 0.0f, 0.0f}, 10.0f, 30.0f, 0.0f});
  scene.visitors.push_back({visitor("White_M_1_Casual.glb"), {0.7f, 0.0f, 0.0f}, -10.0f, -30.0f, 5.0f});
  scene.floor = true;
  cv::Mat two = render_visitors(scene);
  test::save("visitors_two", two);
  // Both halves have a person in them (darker, more varied than the plain wall).
  cv::Scalar mean_l, std_l, mean_r, std_r;
  cv::meanStdDev(two(cv::Rect(60, 20, 100, 140)), mean_l, std_l);
  cv::meanStdDev(two(cv::Rect(160, 20, 100, 140)), mean_r, std_r);
  EXPECT_GT(std_l[0], 15.0);
  EXPECT_GT(std_r[0], 15.0);
}

TEST(RenderVisitor, BadCharacterIsAnError) {
  EXPECT_THROW(render_visitor("/nonexistent.glb", head_camera(), 0, 0, {64, 64}), LoadError);
}

}  // namespace
}  // namespace dubravka::render
