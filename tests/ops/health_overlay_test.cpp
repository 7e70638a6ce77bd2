// The health overlay of the kiosk view: the latest kiosk.health drawn in a small panel over the picture,
// composed in the kiosk (render only draws rectangles and text). Drawn offscreen into a video twice,
// with and without it: the frames differ in the panel's corner only, and the panel says what the report
// says (the frame is written as PNG beside the videos to look at).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "ops_support.hpp"

using namespace dubravka;
using namespace std::chrono_literals;

namespace {

Health report() {
  Health h;
  h.interval_s = 5;
  h.cameras = {{"front", 9.8, "running"}};
  h.microphones = {{"left", -31, 0, "running"}, {"right", -118, 0, "silent"}};
  h.recognizer = "idle";
  h.realizer_queue = 1;
  h.pose_fps = 25;
  h.rss_mb = 271;
  h.faults = {"speech: bml2:speech1: speech synthesis failed"};
  return h;
}

// Frame 12 of one second of video, the health report published at the start.
cv::Mat draw(const std::filesystem::path& out, bool overlay) {
  VirtualClock clock(TimePoint(100s));
  LocalBus bus;
  kiosk::ViewOptions options;
  options.health_overlay = overlay;
  const TimePoint start = clock.now();
  auto video = std::make_unique<kiosk::VideoView>(bus, start, out, options);
  bus.publish(make_message(report(), "kiosk", start, clock));
  for (int k = 0; k <= 25; ++k) {
    CharacterPose pose;
    pose.character = "dubravka";
    pose.time = k / 25.0;
    bus.publish(make_message(pose, "realizer", start + from_seconds(k / 25.0), clock));
  }
  video->finish(start + 1s, {}, 22050);
  bus.shutdown();
  cv::VideoCapture in(out.string());
  cv::Mat frame;
  for (int i = 0; i <= 12; ++i) in.read(frame);
  return frame.clone();
}

TEST(HealthOverlay, TheLatestReportIsDrawnInTheBottomLeftCornerOnly) {
  const auto dir = test::ops_dir("health_overlay");
  const cv::Mat plain = draw(dir / "plain.mp4", false), shown = draw(dir / "health.mp4", true);
  ASSERT_FALSE(plain.empty());
  ASSERT_EQ(plain.size(), shown.size());
  cv::imwrite((dir / "health_frame.png").string(), shown);
  cv::Mat diff;
  cv::absdiff(plain, shown, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const int w = diff.cols, h = diff.rows;
  // The panel: bottom left, about 60 % wide at most, eight lines high; the rest of the frame unchanged.
  const double panel = cv::mean(diff(cv::Rect(0, h / 2, w / 3, h / 2)))[0];
  const double right = cv::mean(diff(cv::Rect(w * 2 / 3, 0, w / 3, h)))[0];
  const double top = cv::mean(diff(cv::Rect(0, 0, w, h / 4)))[0];
  EXPECT_GT(panel, 15) << "see " << (dir / "health_frame.png");
  EXPECT_LT(right, 1.5);
  EXPECT_LT(top, 1.5);
  // Light text on a dark panel: many bright and many dark pixels in the panel's corner.
  cv::Mat grey;
  cv::cvtColor(shown(cv::Rect(0, h / 2, w / 3, h / 2)), grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 180), 200);
  EXPECT_GT(cv::countNonZero(grey < 40), 2000);
}

}  // namespace
