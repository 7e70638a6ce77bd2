// Camera sources and the runner: absent and broken devices, corrupt and truncated files, a camera
// that vanishes mid-run, black frames; failures reported on the bus and retried with backoff.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <mutex>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "clip.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/perception/camera.hpp"

using namespace dubravka;
using namespace dubravka::perception;
using namespace std::chrono_literals;

namespace {

struct Recorder {
  std::mutex mutex;
  std::vector<SourceStatus> statuses;
  std::vector<TimePoint> status_times;
  std::vector<std::int64_t> frames;
  Subscription sub;
  explicit Recorder(Bus& bus) {
    SubscribeOptions o;
    o.delivery = Delivery::Inline;
    sub = bus.subscribe("input.*", [this](const Message& m) {
      std::lock_guard lock(mutex);
      if (auto* s = m.get<SourceStatus>()) {
        statuses.push_back(*s);
        status_times.push_back(m.origin);
      }
      if (auto* f = m.get<VideoFrame>()) frames.push_back(f->index);
    }, o);
  }
  std::vector<SourceStatus::State> states() {
    std::lock_guard lock(mutex);
    std::vector<SourceStatus::State> out;
    for (auto& s : statuses) out.push_back(s.state);
    return out;
  }
};

// A device that delivers `first` frames, vanishes for `down` open attempts, then comes back.
class FlakySource final : public FrameSource {
 public:
  FlakySource(int first, int down, int after) : first_(first), down_(down), after_(after) {}
  const std::string& id() const override { return id_; }
  std::string describe() const override { return "flaky test camera"; }
  bool live() const override { return true; }
  bool open(std::string& error) override {
    ++opens;
    if (phase_ == 1 && down_left_ > 0) {
      --down_left_;
      error = "flaky test camera is unplugged";
      return false;
    }
    if (phase_ == 1) phase_ = 2;
    return true;
  }
  ReadResult read(CapturedFrame& f) override {
    const int limit = phase_ == 0 ? first_ : after_;
    if (served_ >= limit) {
      if (phase_ == 0) {
        phase_ = 1;
        down_left_ = down_;
        served_ = 0;
        return {ReadStatus::Failed, "flaky test camera went away"};
      }
      return {ReadStatus::End, "done"};
    }
    ++served_;
    f.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(100, 120, 140));
    f.index = index_++;
    f.time = TimePoint(std::chrono::milliseconds(index_ * 100));
    return {ReadStatus::Frame, ""};
  }
  void close() override {}
  std::atomic<int> opens{0};

 private:
  std::string id_ = "flaky";
  int first_, down_, after_;
  int phase_ = 0, down_left_ = 0, served_ = 0;
  std::int64_t index_ = 0;
};

// Advances a virtual clock until `done` or a bound, letting the runner's sleeps return.
void drive(VirtualClock& clock, const std::function<bool()>& done, Duration step = 100ms, int max_steps = 2000) {
  for (int i = 0; i < max_steps && !done(); ++i) {
    std::this_thread::sleep_for(1ms);
    clock.advance(step);
  }
}

}  // namespace

TEST(CameraSources, AbsentV4l2DeviceSaysSo) {
  SystemClock clock;
  auto src = make_v4l2_source("front", "/dev/video_dubravka_absent", clock);
  std::string error;
  EXPECT_FALSE(src->open(error));
  EXPECT_NE(error.find("no camera at /dev/video_dubravka_absent"), std::string::npos) << error;
  EXPECT_EQ(src->describe(), "v4l2 /dev/video_dubravka_absent");
  CapturedFrame f;
  EXPECT_EQ(src->read(f).status, ReadStatus::Failed);
}

TEST(CameraSources, NonV4l2NodesAreRejected) {
  SystemClock clock;
  std::string error;
  auto tmp = test::temp_dir("v4l2") / "fake_video0";
  std::ofstream(tmp) << "not a device";
  EXPECT_FALSE(make_v4l2_source("front", tmp, clock)->open(error));
  EXPECT_NE(error.find("not a device node"), std::string::npos) << error;
  EXPECT_FALSE(make_v4l2_source("front", "/dev/null", clock)->open(error));
  EXPECT_NE(error.find("not a V4L2 device"), std::string::npos) << error;
}

TEST(CameraSources, LibcameraWithoutCamerasFailsGracefully) {
  SystemClock clock;
  auto src = make_libcamera_source("front", "", clock);
  std::string error;
  if (src->open(error)) GTEST_SKIP() << "this machine has a libcamera camera";
  EXPECT_NE(error.find("libcamera"), std::string::npos) << error;
  auto named = make_libcamera_source("front", "no-such-camera", clock);
  EXPECT_FALSE(named->open(error));
  EXPECT_FALSE(error.empty());
}

TEST(CameraSources, MakeSourceChoosesByPrefix) {
  SystemClock clock;
  EXPECT_EQ(make_source("/dev/video7", "a", clock)->describe(), "v4l2 /dev/video7");
  EXPECT_EQ(make_source("v4l2:/dev/video1", "a", clock)->describe(), "v4l2 /dev/video1");
  EXPECT_EQ(make_source("libcamera", "a", clock)->describe(), "libcamera (first camera)");
  EXPECT_EQ(make_source("device:3", "a", clock)->describe(), "capture device 3");
  EXPECT_EQ(make_source("clip.mp4", "a", clock)->describe(), "video file clip.mp4");
  EXPECT_THROW(make_source("", "a", clock), std::invalid_argument);
}

TEST(CameraSources, MissingEmptyAndCorruptFiles) {
  const auto dir = test::temp_dir("files");
  std::string error;
  EXPECT_FALSE(make_file_source("f", dir / "missing.mp4")->open(error));
  EXPECT_NE(error.find("no such file"), std::string::npos) << error;
  std::ofstream(dir / "empty.mp4").close();
  EXPECT_FALSE(make_file_source("f", dir / "empty.mp4")->open(error));
  EXPECT_NE(error.find("is empty"), std::string::npos) << error;
  {
    std::ofstream out(dir / "corrupt.mp4", std::ios::binary);
    cv::RNG rng(5);
    for (int i = 0; i < 20000; ++i) out.put(static_cast<char>(rng.uniform(0, 256)));
  }
  EXPECT_FALSE(make_file_source("f", dir / "corrupt.mp4")->open(error));
  EXPECT_NE(error.find("cannot"), std::string::npos) << error;
  EXPECT_FALSE(make_file_source("f", dir)->open(error));
  EXPECT_NE(error.find("folder"), std::string::npos) << error;
}

TEST(CameraSources, FileFramesAreStampedFromTheirIndex) {
  const auto file = test::temp_dir("stamps") / "small.avi";
  {
    cv::VideoWriter w(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 12; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 10, 50, 50)));
  }
  FileOptions fo;
  fo.start = TimePoint(std::chrono::seconds(100));
  auto src = make_file_source("f", file, fo);
  std::string error;
  ASSERT_TRUE(src->open(error)) << error;
  CapturedFrame f;
  int n = 0;
  while (src->read(f).status == ReadStatus::Frame) {
    EXPECT_EQ(f.index, n);
    EXPECT_EQ(f.time, fo.start + n * 100ms);
    EXPECT_EQ(f.image.type(), CV_8UC3);
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(CameraRunner, TruncatedFileEndsWithAFailureNotACrash) {
  const auto dir = test::temp_dir("trunc");
  const auto file = dir / "cut.avi";
  {
    cv::VideoWriter w(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(160, 120));
    cv::RNG rng(1);
    for (int i = 0; i < 60; ++i) {
      cv::Mat m(120, 160, CV_8UC3);
      rng.fill(m, cv::RNG::UNIFORM, 0, 255);
      w.write(m);
    }
  }
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size / 2);  // cut in the middle: the index at the end is gone too
  LocalBus bus;
  Recorder rec(bus);
  VirtualClock clock;
  CameraRunner runner(make_file_source("cut", file), bus, clock);
  runner.run();
  const auto st = runner.stats();
  EXPECT_GT(st.frames, 5);
  EXPECT_LT(st.frames, 60);
  const auto states = rec.states();
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.front(), SourceStatus::State::Started);
  // Either the container said 60 frames (a failure naming the cut) or it did not know (a plain end).
  EXPECT_TRUE(states.back() == SourceStatus::State::Failed || states.back() == SourceStatus::State::Ended);
  if (states.back() == SourceStatus::State::Failed) {
    EXPECT_NE(rec.statuses.back().detail.find("truncated"), std::string::npos);
  }
}

TEST(CameraRunner, AbsentCameraIsReportedOnceAndRetriedWithBackoff) {
  LocalBus bus;
  Recorder rec(bus);
  VirtualClock clock(TimePoint(std::chrono::seconds(1000)));
  CameraRunnerOptions o;
  o.retry_initial = 1s;
  o.retry_max = 8s;
  CameraRunner runner(make_v4l2_source("front", "/dev/video_dubravka_absent", clock), bus, clock, o);
  runner.start();
  // Attempts at 0, 1, 3, 7, 15, 23 s: the waits double up to the maximum.
  drive(clock, [&] { return runner.stats().open_failures >= 6; });
  const TimePoint reached = clock.now();
  runner.stop();
  clock.interrupt();
  runner.join();
  EXPECT_GE(runner.stats().open_failures, 6);
  EXPECT_GE(reached - TimePoint(std::chrono::seconds(1000)), 23s);
  EXPECT_LE(reached - TimePoint(std::chrono::seconds(1000)), 24s);
  const auto states = rec.states();
  ASSERT_EQ(states.size(), 1u) << "a camera that stays absent is reported once";
  EXPECT_EQ(states[0], SourceStatus::State::Failed);
  EXPECT_EQ(rec.statuses[0].device, "camera.front");
  EXPECT_NE(rec.statuses[0].detail.find("no camera at"), std::string::npos);
}

TEST(CameraRunner, CameraThatVanishesMidRunIsReportedAndRecovers) {
  LocalBus bus;
  Recorder rec(bus);
  VirtualClock clock;
  auto flaky = std::make_unique<FlakySource>(10, 2, 5);
  FlakySource* raw = flaky.get();
  CameraRunnerOptions o;
  o.retry_initial = 500ms;
  CameraRunner runner(std::move(flaky), bus, clock, o);
  runner.start();
  drive(clock, [&] { return runner.stats().frames >= 15; });
  runner.stop();
  clock.interrupt();
  runner.join();
  const auto st = runner.stats();
  EXPECT_EQ(st.frames, 15);
  EXPECT_EQ(st.failures, 1);
  EXPECT_EQ(st.recoveries, 1);
  EXPECT_EQ(raw->opens, 4);  // first open, two failed reopenings, the one that works
  const auto states = rec.states();
  ASSERT_GE(states.size(), 3u);
  EXPECT_EQ(states[0], SourceStatus::State::Started);
  EXPECT_EQ(states[1], SourceStatus::State::Failed);
  EXPECT_NE(rec.statuses[1].detail.find("went away"), std::string::npos);
  EXPECT_EQ(states[2], SourceStatus::State::Recovered);
  // Frame numbers go on where they stopped.
  for (std::size_t i = 0; i < rec.frames.size(); ++i) EXPECT_EQ(rec.frames[i], static_cast<std::int64_t>(i));
}

TEST(CameraRunner, BlackFramesAreReportedAndTheirEndToo) {
  const auto file = test::temp_dir("black") / "black.avi";
  {
    cv::VideoWriter w(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(160, 120));
    for (int i = 0; i < 40; ++i) {
      const bool black = i >= 10 && i < 25;
      w.write(cv::Mat(120, 160, CV_8UC3, black ? cv::Scalar(0, 0, 0) : cv::Scalar(90, 120, 150)));
    }
  }
  LocalBus bus;
  Recorder rec(bus);
  VirtualClock clock;
  CameraRunnerOptions o;
  o.follow = &clock;
  CameraRunner runner(make_file_source("cam", file), bus, clock, o);
  runner.run();
  EXPECT_EQ(runner.stats().frames, 40);
  EXPECT_EQ(runner.stats().black_frames, 15);
  const auto states = rec.states();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[1], SourceStatus::State::Failed);
  EXPECT_NE(rec.statuses[1].detail.find("black frames"), std::string::npos);
  EXPECT_EQ(states[2], SourceStatus::State::Recovered);
  EXPECT_EQ(states[3], SourceStatus::State::Ended);
  // Reported at the third black frame, recovered at the first good one.
  EXPECT_EQ(rec.status_times[1], TimePoint(1200ms));
  EXPECT_EQ(rec.status_times[2], TimePoint(2500ms));
}

TEST(CameraSources, SessionSourceServesTheRecordingWithItsTimes) {
  Session s = load_session(std::filesystem::path(DUBRAVKA_TEST_DATA) / ".." / "recorded_sessions" / "synthetic_two_visitors");
  VirtualClock clock;
  auto src = make_session_source(s, "front", clock);
  std::string error;
  ASSERT_TRUE(src->open(error)) << error;
  CapturedFrame f;
  int n = 0;
  while (src->read(f).status == ReadStatus::Frame) {
    EXPECT_EQ(f.time, s.start + s.cameras[0].frame_time(n));
    EXPECT_EQ(clock.now(), f.time);
    ++n;
  }
  EXPECT_EQ(n, 240);
  EXPECT_FALSE(make_session_source(s, "back", clock)->open(error));
  EXPECT_NE(error.find("no camera 'back'"), std::string::npos);
}
