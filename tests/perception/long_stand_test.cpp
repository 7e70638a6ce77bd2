// Issue 17, fault 3: a visitor who stands for minutes is still seen leaving. A rendered visitor
// character (shared/assets/characters/visitors) walks into the left area of a real photo, stands five
// minutes (turning her head and shifting her weight now and then, as tour visitors do), and walks out;
// 4 frames a second at 320x240, with sensor noise and a slow lighting drift, so the test takes seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/user_areas.hpp"
#include "dubravka/render/visitor.hpp"
#include "rendered_faces.hpp"

using namespace dubravka;
using namespace dubravka::perception;

namespace {

constexpr double kFps = 4;
constexpr double kEnter = 3, kStand = 5, kLeave = kStand + 300, kGone = kLeave + 1.5, kEnd = kGone + 40;
constexpr float kStandX = -0.7f, kOutX = -2.3f;  // metres; the frame's edge is at about -1.4

struct Event {
  double t;
  std::string area, what;
};

// The frames, rendered once per distinct pose (a few dozen renders for 1400 frames).
class Scene {
 public:
  explicit Scene(bool still) : still_(still) {
    const cv::Mat photo = cv::imread("/usr/share/doc/opencv-doc/examples/data/building.jpg", cv::IMREAD_COLOR);
    if (!photo.empty()) cv::resize(photo, plate_, size_, 0, 0, cv::INTER_AREA);
    const auto characters = test::visitor_characters();
    if (!characters.empty()) character_ = characters.front();
  }
  bool usable() const { return !plate_.empty() && !character_.empty(); }

  // The visitor's place and head at time t; nullopt when out of the frame.
  std::optional<render::VisitorPlacement> visitor(double t) const {
    render::VisitorPlacement v;
    v.character = character_;
    if (t < kEnter || t >= kGone) return std::nullopt;
    if (t < kStand) {
      v.position.x = static_cast<float>(kOutX + (kStandX - kOutX) * (t - kEnter) / (kStand - kEnter));
      v.body_yaw_deg = 60;
    } else if (t >= kLeave) {
      v.position.x = static_cast<float>(kStandX + (kOutX - kStandX) * (t - kLeave) / (kGone - kLeave));
      v.body_yaw_deg = -60;
    } else if (!still_) {
      // Every three seconds another small pose: the head turns, the weight shifts by a few cm.
      static const float head[] = {0, 20, 5, -15, 0, 30, -5, 10};
      static const float sway[] = {0, 0.02f, -0.01f, 0.03f, 0, -0.02f, 0.01f, 0.02f};
      const int k = static_cast<int>((t - kStand) / 3) % 8;
      v.position.x = kStandX + sway[k];
      v.head_yaw_deg = head[k];
    } else {
      v.position.x = kStandX;
    }
    return v;
  }

  cv::Mat frame(double t, cv::RNG& rng) {
    if (bag_) return with_noise(bag_frame(t), t, rng);
    const auto v = visitor(t);
    const std::string key = v ? cv::format("%.3f %.0f %.0f", v->position.x, v->body_yaw_deg, v->head_yaw_deg) : "empty";
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      render::VisitorScene scene;
      scene.size = size_;
      scene.background = plate_;
      if (v) scene.visitors.push_back(*v);
      it = cache_.emplace(key, v ? renderer_.render(scene) : plate_.clone()).first;
    }
    return with_noise(it->second, t, rng);
  }

  // No visitor: a bag is put down in the left area at kStand and picked up 100 s later.
  void put_bag() { bag_ = true; }
  cv::Mat bag_frame(double t) const {
    cv::Mat img = plate_.clone();
    if (t >= kStand && t < kStand + 100) cv::rectangle(img, cv::Rect(60, 170, 50, 40), cv::Scalar(40, 70, 110), cv::FILLED);
    return img;
  }

  // Lighting drifts by up to 8 % over minutes; the sensor adds noise.
  static cv::Mat with_noise(const cv::Mat& clean, double t, cv::RNG& rng) {
    const double gain = 1.0 + 0.08 * std::sin(t / 40.0);
    cv::Mat img;
    clean.convertTo(img, CV_16SC3, gain);
    cv::Mat noise(img.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 3);
    img += noise;
    img.convertTo(img, CV_8UC3);
    return img;
  }

  cv::Size size() const { return size_; }

  // When her head leaves the picture on the way out (the area is the frame's left half).
  double out_of_picture() const {
    for (double t = kLeave; t < kGone; t += 0.01) {
      render::VisitorScene scene;
      scene.size = size_;
      scene.visitors.push_back(*visitor(t));
      if (render::visitor_truth(scene).at(0).head_pixel.x < 0) return t;
    }
    return kGone;
  }

 private:
  bool still_;
  bool bag_ = false;
  cv::Size size_{320, 240};
  cv::Mat plate_;
  std::filesystem::path character_;
  render::VisitorRenderer renderer_;
  std::map<std::string, cv::Mat> cache_;
};

// Runs the scene through a motion-and-fusion pipeline; `face` stands in for a tracked face in the
// left area while the visitor is in it (what the face tracker tells the motion detector).
std::vector<Event> run(Scene& scene, bool face) {
  PipelineConfig config;
  config.faces = false;
  PerceptionPipeline pipeline("front", default_areas(scene.size().width, scene.size().height), config);
  cv::RNG rng(7);
  std::vector<Event> events;
  const int n = static_cast<int>(kEnd * kFps);
  for (int i = 0; i < n; ++i) {
    const double t = i / kFps;
    const TimePoint at = TimePoint{} + from_seconds(t);
    const PipelineOutput out = pipeline.process(scene.frame(t, rng), at);
    if (face && scene.visitor(t) && t > kStand && t < kLeave) pipeline.motion().keep_alive("left", at);
    for (const auto& u : out.users) events.push_back({t, u.area, u.event});
  }
  return events;
}

std::string describe(const std::vector<Event>& events) {
  std::string s;
  for (const auto& e : events) s += cv::format("%.2f s %s %s; ", e.t, e.area.c_str(), e.what.c_str());
  return s;
}

}  // namespace

TEST(LongStand, VisitorStandingFiveMinutesIsSeenLeaving) {
  Scene scene(false);
  ASSERT_TRUE(scene.usable()) << "needs opencv-doc's building.jpg and the shared visitor characters";
  const auto events = run(scene, false);
  SCOPED_TRACE(describe(events));
  ASSERT_EQ(events.size(), 2u) << "one arrival, one departure, nothing while she stands or after she left";
  EXPECT_EQ(events[0].what, "arrival");
  EXPECT_EQ(events[0].area, "left");
  EXPECT_GT(events[0].t, kEnter);
  EXPECT_LT(events[0].t, kStand + 0.5);
  EXPECT_EQ(events[1].what, "departure");
  EXPECT_EQ(events[1].area, "left");
  // She starts walking out at kLeave; her head leaves the picture (and the area) a little later.
  const double out = scene.out_of_picture();
  EXPECT_GT(events[1].t, kLeave);
  EXPECT_LE(events[1].t, out + 1.5) << "seen leaving within 1.5 s of leaving the area (" << out << " s)";
  std::printf("long stand: arrival %.2f s, departure %.2f s: %.2f s after her head left the picture (%.2f s after she started to walk out)\n",
              events[0].t, events[1].t, events[1].t - out, events[1].t - kLeave);
}

// Standing perfectly still, like a statue, but with her face tracked: the face keeps her out of the
// background; when she goes, the area is empty at once.
TEST(LongStand, StillVisitorWithATrackedFaceIsSeenLeaving) {
  Scene scene(true);
  ASSERT_TRUE(scene.usable()) << "needs opencv-doc's building.jpg and the shared visitor characters";
  const auto events = run(scene, true);
  SCOPED_TRACE(describe(events));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].what, "arrival");
  EXPECT_EQ(events[1].what, "departure");
  EXPECT_GT(events[1].t, kLeave);
  EXPECT_LE(events[1].t, scene.out_of_picture() + 1.5);
}

// A bag put down in an area is somebody for a while, then background: no user who never leaves. When it
// is picked up, the area looks like its empty reference again: no arrival of its ghost.
TEST(LongStand, ABagPutDownIsTakenIntoTheBackground) {
  Scene scene(true);
  ASSERT_TRUE(scene.usable()) << "needs opencv-doc's building.jpg and the shared visitor characters";
  scene.put_bag();
  const auto events = run(scene, false);
  SCOPED_TRACE(describe(events));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].what, "arrival");
  EXPECT_LT(events[0].t, kStand + 0.5);
  EXPECT_EQ(events[1].what, "departure");
  EXPECT_LT(events[1].t, kStand + 62);
}
