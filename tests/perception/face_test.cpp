// Faces: detection on real photos, head pose (mirror symmetry; bearing correction checked with true
// camera rotations of a photo), attention, and tracking across a clip.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "clip.hpp"
#include "dubravka/perception/face_tracker.hpp"
#include "dubravka/perception/ground_truth.hpp"
#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;

namespace {

std::shared_ptr<const LandmarkModel> model() {
  static auto m = std::make_shared<const LandmarkModel>();
  return m;
}

const std::filesystem::path kDoc = "/usr/share/doc/opencv-doc/examples/data";

// The scene seen by a camera turned by (yaw, pitch) about its centre: exactly the homography K R K^-1.
cv::Mat turn_camera(const cv::Mat& img, double yaw, double pitch, double fov = 60) {
  const CameraModel c = CameraModel::from_fov(img.size(), fov);
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const double a = yaw * std::numbers::pi / 180, b = pitch * std::numbers::pi / 180;
  const cv::Matx33d ry(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b));
  cv::Mat out;
  cv::warpPerspective(img, out, cv::Mat(k * rx * ry * k.inv()), img.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// The face photo in the middle of a 640x480 frame.
cv::Mat centred_face(int width = 130) {
  cv::Mat frame = test::clip_background(640, 480);
  cv::Mat face = test::face_photo(), f;
  cv::resize(face, f, cv::Size(width, width * face.rows / face.cols));
  f.copyTo(frame(cv::Rect(320 - f.cols / 2, 240 - f.rows / 2, f.cols, f.rows)));
  return frame;
}

}  // namespace

TEST(FaceDetection, FindsTheFaceInTheBundledPhotoWithEveryDetector) {
  const cv::Mat img = centred_face();
  const std::string kiosk = FaceConfig{}.detector;  // a lowered dlib threshold: still no second, false face
  for (const char* name : {"cascade", "dlib", "lbp", "dlib-up", kiosk.c_str()}) {
    FaceConfig c;
    c.detector = name;
    FaceAnalyzer a(c, model());
    const auto faces = a.analyze(img);
    ASSERT_EQ(faces.size(), 1u) << name;
    const cv::Rect b = faces[0].detection.box;
    EXPECT_NEAR(b.x + b.width / 2, 320, 30) << name;
    ASSERT_TRUE(faces[0].pose.valid) << name;
    EXPECT_LT(std::abs(faces[0].pose.yaw), 15) << name;
    EXPECT_LT(std::abs(faces[0].pose.pitch), 20) << name;
  }
}

TEST(FaceDetection, DetectorNamesAndThresholds) {
  EXPECT_EQ(make_detector("profile")->name(), "profile");
  EXPECT_EQ(make_detector("dlib-up+profile@-0.3")->name(), "dlib-hog+profile");
  try {
    make_detector("dlib-up@low");
    ADD_FAILURE() << "a threshold that is not a number was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must be a number"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_detector("no-such-detector"), std::invalid_argument);
}

TEST(FaceDetection, RealPhotosFromOpencvDoc) {
  if (!std::filesystem::exists(kDoc / "basketball1.png")) GTEST_SKIP() << "opencv-doc is not installed";
  FaceConfig c;
  c.min_face = 30;
  FaceAnalyzer a(c, model());
  for (const char* file : {"basketball1.png", "basketball2.png", "messi5.jpg"}) {
    const auto faces = a.analyze(cv::imread((kDoc / file).string()));
    EXPECT_GE(faces.size(), 1u) << file;
  }
  // The man in basketball1 turns his head to the image's right (his left): positive yaw.
  const auto faces = a.analyze(cv::imread((kDoc / "basketball1.png").string()));
  ASSERT_FALSE(faces.empty());
  bool turned = false;
  for (const auto& f : faces) turned |= f.pose.valid && f.pose.yaw > 10;
  EXPECT_TRUE(turned);
}

TEST(HeadPose, MirroredFaceHasOppositeYaw) {
  if (!std::filesystem::exists(kDoc / "basketball1.png")) GTEST_SKIP() << "opencv-doc is not installed";
  cv::Mat img = cv::imread((kDoc / "basketball1.png").string()), mirrored;
  cv::flip(img, mirrored, 1);
  FaceConfig c;
  c.detector = "dlib-up";
  c.min_face = 30;
  FaceAnalyzer a(c, model());
  const auto f1 = a.analyze(img);
  const auto f2 = a.analyze(mirrored);
  ASSERT_FALSE(f1.empty());
  ASSERT_FALSE(f2.empty());
  ASSERT_TRUE(f1[0].pose.valid && f2[0].pose.valid);
  EXPECT_GT(std::abs(f1[0].pose.yaw), 10);
  EXPECT_NEAR(f1[0].pose.yaw, -f2[0].pose.yaw, 6);
  EXPECT_NEAR(f1[0].pose.pitch, f2[0].pose.pitch, 6);
  EXPECT_NEAR(f1[0].pose.roll, -f2[0].pose.roll, 6);
}

TEST(HeadPose, BearingCorrectionKeepsALookAtTheCameraFrontal) {
  const cv::Mat img = centred_face(120);
  FaceConfig c;
  FaceAnalyzer a(c, model());
  const auto base = a.analyze(img);
  ASSERT_EQ(base.size(), 1u);
  const double yaw0 = base[0].pose.yaw, pitch0 = base[0].pose.pitch;
  for (double turn : {-24.0, -12.0, 12.0, 24.0}) {
    const auto faces = a.analyze(turn_camera(img, turn, 0));
    ASSERT_EQ(faces.size(), 1u) << turn;
    const HeadPose& p = faces[0].pose;
    ASSERT_TRUE(p.valid);
    // The face moved off the axis by about the turn; in the camera's frame the head seems turned by
    // as much; relative to the line to the camera it has not moved.
    EXPECT_NEAR(std::abs(p.bearing_yaw), std::abs(turn), 3) << turn;
    EXPECT_NEAR(std::abs(p.camera_yaw - yaw0), std::abs(turn), 6) << turn;
    EXPECT_NEAR(p.yaw, yaw0, 5) << turn;
    EXPECT_NEAR(p.pitch, pitch0, 5) << turn;
  }
  for (double tilt : {-15.0, 15.0}) {
    const auto faces = a.analyze(turn_camera(img, 0, tilt));
    ASSERT_EQ(faces.size(), 1u);
    EXPECT_NEAR(std::abs(faces[0].pose.bearing_pitch), std::abs(tilt), 3);
    EXPECT_NEAR(faces[0].pose.pitch, pitch0, 6) << tilt;
  }
}

TEST(HeadPose, AgentOffTheCameraMovesTheReference) {
  const cv::Mat img = centred_face(120);
  FaceAnalyzer plain(FaceConfig{}, model());
  FaceConfig c;
  c.agent_position = cv::Vec3d(0, 40, 0);  // the screen 40 cm below the camera
  FaceAnalyzer a(c, model());
  const auto base = plain.analyze(img);
  const auto faces = a.analyze(img);
  ASSERT_EQ(faces.size(), 1u);
  ASSERT_EQ(base.size(), 1u);
  // Looking into the camera is looking above the screen, by the angle the screen is below it.
  const double z = faces[0].pose.position[2];
  const double expected = std::atan2(40.0, z) * 180 / std::numbers::pi;
  EXPECT_NEAR(faces[0].pose.pitch - base[0].pose.pitch, expected, 2.0);
  EXPECT_GT(expected, 3.0);
}

TEST(Attention, ClassifiesAgentOtherAndAway) {
  FaceConfig c;
  EXPECT_EQ(classify_attention(5, -5, 1, c), "agent");
  EXPECT_EQ(classify_attention(-24, 10, -1, c), "agent");
  EXPECT_EQ(classify_attention(50, 0, 1, c), "other");   // turned towards the visitor on the right
  EXPECT_EQ(classify_attention(-50, 0, 1, c), "away");   // turned the other way
  EXPECT_EQ(classify_attention(50, 0, 0, c), "away");    // nobody there to look at
  EXPECT_EQ(classify_attention(0, 35, 1, c), "away");    // looking up
  EXPECT_EQ(classify_attention(-40, 0, -1, c), "other");
  // Facing the screen squarely from its side (18 degrees off the line to it, and the pose's own error).
  EXPECT_EQ(classify_attention(-32, 0, 1, c), "agent");
  EXPECT_EQ(classify_attention(32, 0, -1, c), "agent");
  // Once turned to the other visitor, a head that swings back a little still looks at them.
  EXPECT_EQ(classify_attention(30, 0, 1, c), "agent");
  EXPECT_EQ(classify_attention(30, 0, 1, c, "other"), "other");
  EXPECT_EQ(classify_attention(20, 0, 1, c, "other"), "agent");
}

TEST(FaceTracking, OneIdentityPerVisitorAcrossAClip) {
  test::ClipSpec spec;
  spec.seconds = 8;
  test::Walker a;
  a.face = test::face_photo();
  a.enter = 0.5, a.stand = 2.0, a.leave = 5.5, a.gone = 7.5, a.stand_x = 170, a.from_side = -1;
  spec.walkers = {a};
  FaceTracker tracker("front", default_areas(640, 480), FaceConfig{}, model());
  const cv::Mat bg = test::clip_background(640, 480);
  std::set<int> ids;
  std::string history;
  int frames_with_face = 0, standing_frames = 0;
  for (int i = 0; i < spec.seconds * spec.fps; ++i) {
    const double t = i / spec.fps;
    const auto faces = tracker.process(test::render_clip_frame(spec, t, bg), TimePoint{} + from_seconds(t), {"left"});
    for (const auto& f : faces)
      if (ids.insert(f.track).second) history += " track " + std::to_string(f.track) + " from " + std::to_string(t) + " s at x " + std::to_string(f.x);
    if (t > 2.5 && t < 5.5) {
      ++standing_frames;
      if (faces.size() == 1) {
        ++frames_with_face;
        EXPECT_EQ(faces[0].area, "left");
        EXPECT_EQ(faces[0].attention, "agent");
        EXPECT_TRUE(faces[0].frontal);
      }
    }
  }
  EXPECT_EQ(ids.size(), 1u) << history;
  EXPECT_GE(frames_with_face, standing_frames - 1);
  EXPECT_GT(tracker.times().fits, 0);
}

TEST(FaceTracking, FacesInATextureNeverReachTheBus) {
  // The lowered dlib threshold finds faces in opencv-doc's box.png; a new track needs dlib's own.
  if (!std::filesystem::exists(kDoc / "box.png")) GTEST_SKIP() << "opencv-doc is not installed";
  const cv::Mat box = cv::imread((kDoc / "box.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(box.empty());
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  box.copyTo(frame(cv::Rect(160, 120, box.cols, box.rows)));
  FaceAnalyzer analyzer(FaceConfig{}, model());
  ASSERT_FALSE(analyzer.analyze(frame).empty()) << "the precondition: the kiosk's detector alone finds a face here";
  FaceTracker tracker("front", default_areas(640, 480), FaceConfig{}, model());
  for (int i = 0; i < 12; ++i) {
    const auto faces = tracker.process(frame, TimePoint{} + from_seconds(i / 10.0), {"left", "right"});
    EXPECT_TRUE(faces.empty()) << "frame " << i << ": a face at x " << faces.front().x;
  }
}

TEST(GroundTruth, EvaluatesLabelledImages) {
  // The hook for rendered ground truth, fed here with photos turned by known camera rotations:
  // a face that looks at the camera is at yaw 0 whatever its bearing.
  const cv::Mat img = centred_face(120);
  std::vector<LabelledImage> images;
  for (double turn : {-20.0, -10.0, 0.0, 10.0, 20.0}) images.push_back({turn_camera(img, turn, 0), 0, 0, "turned", ""});
  images.push_back({cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)), 60, 0, "no face", ""});
  FaceAnalyzer a(FaceConfig{}, model());
  const PoseEvaluation e = evaluate_pose(a, images);
  EXPECT_EQ(e.images, 6);
  EXPECT_DOUBLE_EQ(e.detection_within_45, 1.0);
  EXPECT_LT(e.mean_yaw_error, 8);
  EXPECT_DOUBLE_EQ(e.attention_accuracy, 1.0);  // the empty image counts as "not at the agent": right
  EXPECT_NE(e.table().find("detection within +-45: 100.0%"), std::string::npos) << e.table();
  EXPECT_EQ(truth_at_agent(25, 0), std::nullopt);
  const auto dir = test::temp_dir("labels");
  cv::imwrite((dir / "a.png").string(), img);
  std::ofstream(dir / "labels.csv") << "file,yaw,pitch,condition\na.png,0,0,centre\n";
  const auto loaded = load_labelled_folder(dir);
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(loaded[0].condition, "centre");
  std::ofstream(dir / "labels.csv") << "a.png,zero,0\n";
  EXPECT_THROW(load_labelled_folder(dir), std::runtime_error);
}
