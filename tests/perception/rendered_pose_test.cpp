// Head pose and attention on rendered faces: one visitor character at known head yaw, in the middle
// of the picture and off to either side (the bearing correction), analysed as the pipeline does.
#include <gtest/gtest.h>

#include <cmath>

#include "dubravka/perception/face_tracker.hpp"
#include "dubravka/perception/ground_truth.hpp"
#include "dubravka/render/visitor.hpp"
#include "rendered_faces.hpp"

using namespace dubravka;
using namespace dubravka::perception;

TEST(RenderedPose, YawErrorAndAttentionOnAVisitorCharacter) {
  const auto characters = test::visitor_characters();
  ASSERT_FALSE(characters.empty()) << "no visitor characters in the shared assets";
  render::VisitorRenderer renderer;
  std::vector<LabelledImage> images;
  auto add = [&](double bearing, double yaw, double pitch) {
    test::RenderCondition c;
    c.character = characters.front();
    c.distance = 1.2;
    c.bearing = bearing;
    bool in_view = false;
    images.push_back(test::render_labelled_face(renderer, c, {}, yaw, pitch, &in_view));
    return in_view;
  };
  for (double bearing : {-20.0, 0.0, 20.0})
    for (double yaw : {-30.0, -15.0, 0.0, 15.0, 30.0}) ASSERT_TRUE(add(bearing, yaw, 0)) << images.back().condition;
  // Turned and tipped heads, which dlib's own threshold missed (perception_truth).
  for (double yaw : {-45.0, 45.0}) ASSERT_TRUE(add(0, yaw, 0)) << images.back().condition;
  for (double pitch : {-15.0, 15.0}) ASSERT_TRUE(add(0, 0, pitch)) << images.back().condition;
  // The kiosk's configuration, which perception/README.md measures against the targets.
  FaceAnalyzer analyzer(FaceConfig{}, std::make_shared<const LandmarkModel>());
  const PoseEvaluation e = evaluate_pose(analyzer, images);
  SCOPED_TRACE(e.table());
  EXPECT_EQ(e.detection_within_45, 1.0);
  EXPECT_LT(e.mean_yaw_error, 8.0);
  EXPECT_GE(e.attention_accuracy, 0.95);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const ImageResult& r = e.results[i];
    EXPECT_TRUE(r.posed) << r.condition << " yaw " << r.yaw << " pitch " << r.pitch;
    if (!r.posed) continue;
    EXPECT_LT(std::abs(r.found_yaw - r.yaw), 15.0) << r.condition << " yaw " << r.yaw;
    // The sign of the turn is never wrong past 15 degrees.
    if (std::abs(r.yaw) >= 15) {
      EXPECT_GT(r.found_yaw * r.yaw, 0) << r.condition << " yaw " << r.yaw;
    }
  }
}
