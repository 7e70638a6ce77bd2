// Issue 19, part 1: a video file as a live camera and a WAV file as a live microphone, delivered at
// their own rate on a clock (not as fast as they decode), looping on request; a device that opens but
// delivers nothing is reported once and backs off.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "dubravka/asr/audio_source.hpp"
#include "dubravka/asr/capture.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/perception/camera.hpp"
#include "ops_support.hpp"

using namespace dubravka;
using namespace dubravka::perception;
using namespace std::chrono_literals;

namespace {

// Moves a virtual clock in small steps on its own thread, as time passes for a live source.
class Driver {
 public:
  explicit Driver(VirtualClock& clock, Duration step = 5ms) : clock_(clock) {
    thread_ = std::thread([this, step] {
      while (!stop_) {
        std::this_thread::sleep_for(200us);
        clock_.advance(step);
      }
    });
  }
  ~Driver() {
    stop_ = true;
    thread_.join();
  }

 private:
  VirtualClock& clock_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(FileCamera, AVideoNamedAsADeviceIsDeliveredAtItsOwnRateOnTheClock) {
  const auto file = test::ops_dir("paced") / "clip.avi";
  test::write_video(file, 12, 10);
  VirtualClock clock(TimePoint(100s));
  auto src = make_source("device:" + file.string(), "front", clock);
  EXPECT_NE(src->describe().find("as a camera"), std::string::npos) << src->describe();
  std::string error;
  ASSERT_TRUE(src->open(error)) << error;
  Driver driver(clock);
  CapturedFrame f;
  int n = 0;
  while (src->read(f).status == ReadStatus::Frame) {
    // Stamped 100 ms apart from the first open, and handed over only once the clock got there.
    EXPECT_EQ(f.time, TimePoint(100s) + n * 100ms);
    EXPECT_GE(clock.now(), f.time);
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(FileCamera, ALoopStartsAgainAndItsFramesGoOnInTime) {
  const auto file = test::ops_dir("loop") / "clip.avi";
  test::write_video(file, 5, 10);
  VirtualClock clock(TimePoint(0s));
  auto src = make_source("loop:" + file.string(), "front", clock);
  std::string error;
  ASSERT_TRUE(src->open(error)) << error;
  Driver driver(clock);
  CapturedFrame f;
  for (int n = 0; n < 17; ++n) {
    ASSERT_EQ(src->read(f).status, ReadStatus::Frame) << "frame " << n;
    EXPECT_EQ(f.index, n);
    EXPECT_EQ(f.time, TimePoint(0s) + n * 100ms);
  }
}

TEST(FileCamera, SpecsNameTheirFiles) {
  EXPECT_EQ(video_file_of("file:a.mp4"), "a.mp4");
  EXPECT_EQ(video_file_of("loop:a.mp4"), "a.mp4");
  EXPECT_EQ(video_file_of("a.mp4"), "a.mp4");
  EXPECT_TRUE(video_file_of("/dev/video0").empty());
  EXPECT_TRUE(video_file_of("device:0").empty());
  EXPECT_TRUE(video_file_of("v4l2:/dev/video1").empty());
}

// A device that opens every time but never delivers a frame (a camera that enumerates but is dead).
class DarkDevice final : public FrameSource {
 public:
  const std::string& id() const override { return id_; }
  std::string describe() const override { return "dark test camera"; }
  bool live() const override { return true; }
  bool open(std::string&) override {
    ++opens;
    return true;
  }
  ReadResult read(CapturedFrame&) override { return {ReadStatus::Failed, "dark test camera delivers no frames (disconnected?)"}; }
  void close() override {}
  std::atomic<int> opens{0};

 private:
  std::string id_ = "dark";
};

TEST(CameraRunner, ADeviceThatOpensButDeliversNothingIsReportedOnceAndBacksOff) {
  LocalBus bus;
  std::mutex mutex;
  std::vector<SourceStatus> statuses;
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  auto sub = bus.subscribe(std::string(SourceStatus::kType), [&](const Message& m) {
    std::lock_guard lock(mutex);
    statuses.push_back(*m.get<SourceStatus>());
  }, o);
  VirtualClock clock(TimePoint(0s));
  auto dark = std::make_unique<DarkDevice>();
  DarkDevice* raw = dark.get();
  CameraRunnerOptions ro;
  ro.retry_initial = 1s;
  ro.retry_max = 8s;
  CameraRunner runner(std::move(dark), bus, clock, ro);
  runner.start();
  // 60 s of clock time: with waits of 1, 2, 4, 8, 8, ... s that is about 10 attempts, not 60.
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(1ms);
    clock.advance(100ms);
  }
  runner.stop();
  clock.interrupt();
  runner.join();
  EXPECT_LE(raw->opens.load(), 12);
  EXPECT_GE(raw->opens.load(), 6);
  std::lock_guard lock(mutex);
  ASSERT_EQ(statuses.size(), 2u) << "started, then failed once; no repeats";
  EXPECT_EQ(statuses[0].state, SourceStatus::State::Started);
  EXPECT_EQ(statuses[1].state, SourceStatus::State::Failed);
  EXPECT_EQ(runner.stats().failures, 1);
}

std::vector<std::int16_t> ramp(int n) {
  std::vector<std::int16_t> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(i % 1000);
  return s;
}

TEST(FileMicrophone, AWavIsDeliveredInRealTimeAndLoops) {
  const auto file = test::ops_dir("mic") / "mic.wav";
  test::write_wav16(file, ramp(8000));  // half a second
  VirtualClock clock(TimePoint(10s));
  asr::FileDeviceSource mic(file, {"left", "left"}, clock, -1, true);
  EXPECT_TRUE(mic.live());
  mic.open();
  Driver driver(clock, 1ms);
  std::int64_t next = 0;
  for (int i = 0; i < 75; ++i) {  // 1.5 s: three passes over the file
    auto c = mic.read();
    ASSERT_TRUE(c);
    EXPECT_EQ(c->first_sample, next);
    EXPECT_EQ(c->time, TimePoint(10s) + Duration(next * 62'500));
    // A block is handed over once its last sample is due.
    EXPECT_GE(clock.now(), c->time + 20ms);
    EXPECT_EQ(c->samples.front(), static_cast<std::int16_t>((next % 8000) % 1000));
    next += static_cast<std::int64_t>(c->samples.size());
  }
  EXPECT_EQ(next, 24000);
}

TEST(FileMicrophone, AMissingFileFailsLikeAnAbsentDeviceAndIsRetried) {
  const auto dir = test::ops_dir("mic_missing");
  VirtualClock clock(TimePoint(0s));
  LocalBus bus;
  std::mutex mutex;
  std::vector<SourceStatus> statuses;
  SubscribeOptions o;
  o.delivery = Delivery::Inline;
  auto sub = bus.subscribe(std::string(SourceStatus::kType), [&](const Message& m) {
    std::lock_guard lock(mutex);
    statuses.push_back(*m.get<SourceStatus>());
  }, o);
  asr::CaptureOptions co;
  co.retry = 1s;
  asr::Capture capture(bus, clock, co);
  capture.add(std::make_unique<asr::FileDeviceSource>(dir / "mic.wav", asr::SourceSpec{"left", "left"}, clock));
  capture.start();
  for (int i = 0; i < 300; ++i) {  // 3 s without the file, then it appears (the device is plugged in)
    std::this_thread::sleep_for(200us);
    clock.advance(10ms);
  }
  test::write_wav16(dir / "mic.tmp", ramp(1600));
  std::filesystem::rename(dir / "mic.tmp", dir / "mic.wav");
  for (int i = 0; i < 300 && capture.stats().blocks < 5; ++i) {
    std::this_thread::sleep_for(1ms);
    clock.advance(10ms);
  }
  clock.interrupt();  // a paced read sleeps on the clock, which no longer moves
  capture.stop();
  EXPECT_GE(capture.stats().blocks, 5);
  std::lock_guard lock(mutex);
  ASSERT_GE(statuses.size(), 2u);
  EXPECT_EQ(statuses[0].state, SourceStatus::State::Failed);
  EXPECT_EQ(statuses[1].state, SourceStatus::State::Recovered);
}

}  // namespace
