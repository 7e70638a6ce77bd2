// Frames on request (issue 20): a kiosk running live (a video file as its camera) on a broker; from
// another process, `dubravka monitor --frame` asks for what the camera sees and gets the newest frame as
// a JPEG: the very frame the camera delivered (its index names it), scaled as asked; camera frames
// themselves never cross the broker.
#include <gtest/gtest.h>

#include <future>
#include <regex>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "broker.hpp"
#include "cli_support.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/perception/snapshot.hpp"

namespace dubravka {
namespace {

using testing::Broker;
using testing::Collector;

const std::filesystem::path kSession = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions/welcome_second_visitor";

cv::Mat frame_of_clip(std::int64_t index, int width) {
  cv::VideoCapture clip((kSession / "camera_front.mp4").string());
  cv::Mat f;
  for (std::int64_t i = 0; i <= index; ++i)
    if (!clip.read(f)) return {};
  cv::Mat scaled;
  cv::resize(f, scaled, cv::Size(width, f.rows * width / f.cols), 0, 0, cv::INTER_AREA);
  return scaled;
}

TEST(MqttSnapshot, AFarClientGetsTheCamerasNewestFrameAsAJpegAndNoFrameCrosses) {
  Broker broker;
  mqtt::MqttBus far(broker.client("k1"));
  Collector seen;
  Subscription all = seen.collect(far);
  auto kiosk = std::async(std::launch::async, [&] {
    return test::run("run --headless --no-audio --seconds 9 --bus " + broker.url("k1") + " --camera device:" +
                     (kSession / "camera_front.mp4").string() + " --mic left=file:" + (kSession / "mic_left.wav").string());
  });
  const auto out = broker.dir() / "front.jpg";
  // Asked while the kiosk starts: the monitor asks again until the camera has a frame.
  const auto got = test::run("monitor --bus " + broker.url("k1") + " --frame front --width 160 --quality 90 --wait 20 --out " + out.string());
  const auto unknown = test::run("monitor --bus " + broker.url("k1") + " --frame side --out " + out.string() + ".2");
  const auto ran = kiosk.get();
  ASSERT_EQ(ran.status, 0) << ran.output;
  ASSERT_EQ(got.status, 0) << got.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(got.output, m, std::regex("camera front, frame (\\d+): 160x120 JPEG"))) << got.output;
  const cv::Mat picture = cv::imread(out.string());
  ASSERT_EQ(picture.cols, 160);
  ASSERT_EQ(picture.rows, 120);
  // The frame it names, as the clip has it: JPEG at quality 90 keeps it close (PSNR well above 30 dB);
  // the frame before or after differs where the visitor moves.
  const cv::Mat truth = frame_of_clip(std::stoll(m[1]), 160);
  ASSERT_FALSE(truth.empty());
  EXPECT_GT(cv::PSNR(picture, truth), 30.0);
  EXPECT_EQ(unknown.status, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("camera 'side' has delivered no frame; its cameras: front"), std::string::npos) << unknown.output;
  all.unsubscribe();
  far.shutdown();
  int snapshots = 0;
  for (const Message& message : seen.messages()) {
    EXPECT_NE(message.type, VideoFrame::kType);
    if (const auto* s = message.get<CameraSnapshot>(); s && s->error.empty()) {
      ++snapshots;
      EXPECT_EQ(cv::imdecode(s->jpeg, cv::IMREAD_COLOR).cols, 160);
    }
  }
  EXPECT_GE(snapshots, 1);  // asked again each second until answered
}

TEST(MqttSnapshot, TheJpegCrossesJsonIntactAndABrokenOneIsRefused) {
  CameraSnapshotRequest request;
  request.quality = 75;
  cv::Mat frame(48, 64, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(0), cv::Scalar::all(255));
  for (int width : {0, 32, 63}) {
    request.max_width = width;
    const CameraSnapshot s = perception::make_snapshot(request, "front", 7, frame);
    ASSERT_TRUE(s.error.empty()) << s.error;
    EXPECT_EQ(s.width, width == 0 ? 64 : width);
    const nlohmann::json j = s;
    const auto back = j.get<CameraSnapshot>();
    EXPECT_EQ(back.jpeg, s.jpeg);  // every byte value and length, through base64
    EXPECT_EQ(back.index, 7);
  }
  for (std::size_t n = 0; n < 5; ++n) {  // the three padding cases
    CameraSnapshot s;
    s.camera = "front";
    for (std::size_t i = 0; i < n; ++i) s.jpeg.push_back(static_cast<std::uint8_t>(250 + i));
    EXPECT_EQ(nlohmann::json(s).get<CameraSnapshot>().jpeg, s.jpeg) << n;
  }
  nlohmann::json bad = {{"camera", "front"}, {"jpeg", "ab$d"}};
  EXPECT_THROW(bad.get<CameraSnapshot>(), std::invalid_argument);
  bad["jpeg"] = "abc";
  EXPECT_THROW(bad.get<CameraSnapshot>(), std::invalid_argument);
  EXPECT_FALSE(perception::make_snapshot(request, "front", -1, cv::Mat()).error.empty());
  EXPECT_THROW((nlohmann::json{{"quality", 0}}.get<CameraSnapshotRequest>()), std::invalid_argument);
}

}  // namespace
}  // namespace dubravka
