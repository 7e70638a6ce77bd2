// The motion detector: arrivals and departures at the right times, and no events from noise,
// lighting changes, black frames or compression.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "clip.hpp"
#include "dubravka/perception/motion_detector.hpp"
#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;

namespace {

struct Event {
  double t;
  std::string area, what;
};

std::vector<Event> run(MotionDetector& det, const test::ClipSpec& spec, const std::function<void(cv::Mat&, double)>& alter = {}) {
  const cv::Mat bg = test::clip_background(spec.width, spec.height);
  cv::RNG rng(spec.seed);
  std::vector<Event> events;
  const int n = static_cast<int>(std::lround(spec.seconds * spec.fps));
  for (int i = 0; i < n; ++i) {
    const double t = i / spec.fps;
    cv::Mat img = test::render_clip_frame(spec, t, bg);
    cv::Mat noise(img.size(), CV_16SC3), noisy;
    rng.fill(noise, cv::RNG::NORMAL, 0, spec.noise);
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(img, CV_8UC3);
    if (alter) alter(img, t);
    for (const auto& r : det.process(img, from_seconds(t) + TimePoint{}))
      if (!r.event.empty()) events.push_back({t, r.area, r.event});
  }
  return events;
}

test::ClipSpec two_walkers() {
  test::ClipSpec spec;
  spec.seconds = 14;
  test::Walker a;
  a.face = test::face_photo();
  a.enter = 1.0, a.stand = 2.0, a.leave = 9.0, a.gone = 10.0, a.stand_x = 160, a.from_side = -1;
  test::Walker b = a;
  cv::flip(a.face, b.face, 1);
  b.colour = cv::Scalar(150, 110, 40);
  b.enter = 3.5, b.stand = 4.5, b.leave = 11.0, b.gone = 12.0, b.stand_x = 480, b.from_side = 1;
  spec.walkers = {a, b};
  return spec;
}

}  // namespace

TEST(MotionDetector, ArrivalsAndDeparturesWithinHalfASecond) {
  const test::ClipSpec spec = two_walkers();
  MotionDetector det("front", default_areas(spec.width, spec.height));
  const auto events = run(det, spec);
  const std::vector<std::pair<std::string, int>> truth_areas = {{"left", 0}, {"right", 1}};
  int arrivals = 0, departures = 0;
  for (const auto& [area, k] : truth_areas) {
    const int x0 = area == "left" ? 0 : 320;
    const auto [in, out] = test::crossing_times(spec.walkers[static_cast<std::size_t>(k)], spec, x0, x0 + 320);
    for (const auto& e : events) {
      if (e.area != area) continue;
      if (e.what == "arrival") {
        ++arrivals;
        EXPECT_NEAR(e.t, in, 0.5) << area << " arrival";
      } else {
        ++departures;
        EXPECT_NEAR(e.t, out, 0.5) << area << " departure";
      }
    }
  }
  EXPECT_EQ(arrivals, 2);
  EXPECT_EQ(departures, 2);
}

TEST(MotionDetector, EmptySceneWithNoiseAndLightingChangesStaysEmpty) {
  test::ClipSpec spec;
  spec.seconds = 12;
  spec.noise = 6;
  MotionDetector det("front", default_areas(spec.width, spec.height));
  const auto events = run(det, spec, [](cv::Mat& img, double t) {
    double gain = 1.0 + 0.15 * std::sin(t * 0.8);  // slow drift
    if (t > 5 && t < 8) gain *= 0.6;                // the lights dim at once, then come back
    img.convertTo(img, -1, gain);
  });
  for (const auto& e : events) ADD_FAILURE() << e.area << " " << e.what << " at " << e.t;
  EXPECT_LT(det.noise_sigma(), 6.0);
}

TEST(MotionDetector, BlackFramesHoldThePresentUsers) {
  test::ClipSpec spec = two_walkers();
  MotionDetector det("front", default_areas(spec.width, spec.height));
  const auto events = run(det, spec, [](cv::Mat& img, double t) {
    if (t > 6.0 && t < 7.5) img.setTo(cv::Scalar(0, 0, 0));  // lens covered while both stand there
  });
  int during = 0;
  for (const auto& e : events) during += e.t > 5.5 && e.t < 8.5;
  EXPECT_EQ(during, 0) << "no departure or arrival while the picture is black, nor when it returns";
  EXPECT_EQ(events.size(), 4u);
}

TEST(MotionDetector, StandingStillStaysPresent) {
  test::ClipSpec spec;
  spec.seconds = 20;
  test::Walker a;
  a.face = test::face_photo();
  a.enter = 1, a.stand = 2, a.leave = 100, a.gone = 101, a.stand_x = 200;
  spec.walkers = {a};
  MotionDetector det("front", default_areas(spec.width, spec.height));
  const auto events = run(det, spec);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].what, "arrival");
}

TEST(MotionDetector, PedestrianVideo) {
  const std::filesystem::path video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  if (!std::filesystem::exists(video)) GTEST_SKIP() << "opencv-doc is not installed";
  cv::VideoCapture cap(video.string());
  ASSERT_TRUE(cap.isOpened());
  cv::Mat frame;
  cap.read(frame);
  const std::vector<UserArea> areas = {{"left", Rect{0, frame.rows / 4, frame.cols / 3, frame.rows * 3 / 4}},
                                       {"right", Rect{frame.cols * 2 / 3, frame.rows / 4, frame.cols / 3, frame.rows * 3 / 4}}};
  MotionDetector det("vtest", areas);
  int events = 0, present = 0, frames = 0;
  for (int i = 0; i < 400 && cap.read(frame); ++i) {
    for (const auto& r : det.process(frame, TimePoint{} + from_seconds(i / 10.0))) {
      events += !r.event.empty();
      present += r.present;
    }
    ++frames;
  }
  // People walk through both areas all the time: somebody is there most of the time, with some
  // comings and goings, and never a flood of events.
  EXPECT_GT(present, frames / 2);
  EXPECT_GE(events, 1);
  EXPECT_LT(events, 40);
}
