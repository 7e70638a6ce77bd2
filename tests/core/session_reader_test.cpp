#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session_reader.hpp"
#include "test_support.hpp"

using namespace dubravka;
using dubravka::testing::TempDir;
using dubravka::testing::bundled_session;
using dubravka::testing::read_text;

TEST(SessionReader, ServesEverythingInTimeOrderOnTheVirtualClock) {
  const Session session = load_session(bundled_session());
  VirtualClock clock;
  SessionReader reader(session, clock);
  EXPECT_EQ(clock.now(), session.start);
  TimePoint last = session.start;
  std::int64_t frames = 0, samples = 0, blocks = 0;
  std::map<std::string, std::int64_t> next_sample;
  while (auto e = reader.next()) {
    ASSERT_GE(e->time, last);
    EXPECT_EQ(clock.now(), e->time);  // the clock follows the recording's stamps
    last = e->time;
    if (auto* f = std::get_if<VideoFrame>(&e->data)) {
      EXPECT_EQ(f->index, frames);
      EXPECT_EQ(e->time, session.start + from_seconds(frames * 0.1));
      EXPECT_EQ(f->image.cols, 320);
      EXPECT_EQ(f->image.type(), CV_8UC3);
      ++frames;
    } else {
      const auto& b = std::get<AudioBlock>(e->data);
      EXPECT_EQ(b.first_sample, next_sample[b.microphone]);
      EXPECT_EQ(e->time, session.start + Duration(b.first_sample * 62500));  // 1/16000 s = 62500 ns
      next_sample[b.microphone] += static_cast<std::int64_t>(b.samples.size());
      samples += static_cast<std::int64_t>(b.samples.size());
      ++blocks;
    }
  }
  EXPECT_EQ(frames, 240);
  EXPECT_EQ(samples, 2 * 24 * 16000);
  EXPECT_EQ(blocks, 2 * 24 * 50);  // 20 ms blocks
  EXPECT_TRUE(reader.problems().empty());
}

TEST(SessionReader, TheRecordedPictureIsThere) {
  const Session session = load_session(bundled_session());
  VirtualClock clock;
  SessionReader reader(session, clock);
  // At 10 s both visitors stand in their areas: the middle of each area differs from the empty
  // first frame, the strip between them hardly.
  cv::Mat first, at_ten;
  while (auto e = reader.next()) {
    if (auto* f = std::get_if<VideoFrame>(&e->data)) {
      if (f->index == 0) first = f->image.clone();
      if (f->index == 100) at_ten = f->image.clone();
    }
  }
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(at_ten.empty());
  auto change = [&](cv::Rect r) { return cv::norm(first(r), at_ten(r), cv::NORM_L1) / r.area(); };
  EXPECT_GT(change({60, 100, 40, 80}), 40.0);
  EXPECT_GT(change({220, 100, 40, 80}), 40.0);
  EXPECT_LT(change({150, 100, 20, 80}), 15.0);
}

TEST(Replay, PublishesCaptureTimesAndIsTheSameEveryRun) {
  auto run = [](const std::filesystem::path& log_file) {
    const Session session = load_session(bundled_session());
    VirtualClock clock;
    LocalBus bus;
    EventLogWriter log(log_file);
    log.attach(bus);
    std::vector<std::int64_t> frame_origins;
    SubscribeOptions inline_options;
    inline_options.delivery = Delivery::Inline;
    auto frames = bus.subscribe(std::string(VideoFrame::kType), [&](const Message& m) {
      frame_origins.push_back(to_ns(m.origin) - to_ns(session.start));
    }, inline_options);
    ReplayStats stats = replay_session(session, bus, clock);
    bus.shutdown();
    log.close();
    EXPECT_EQ(stats.frames, 240);
    EXPECT_EQ(stats.audio_blocks, 2400);
    EXPECT_TRUE(stats.problems.empty());
    EXPECT_EQ(frame_origins.at(10), 1'000'000'000);
    EXPECT_EQ(bus.stats().total_dropped(), 0u);
    return stats;
  };
  TempDir dir;
  run(dir / "a.jsonl");
  run(dir / "b.jsonl");
  const std::string a = read_text(dir / "a.jsonl");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, read_text(dir / "b.jsonl"));  // virtual time: byte-identical logs
  const auto messages = read_event_log(dir / "a.jsonl", MessageRegistry::with_core_types());
  ASSERT_GE(messages.size(), 3u);
  EXPECT_EQ(messages[0].type, "input.source.status");
  std::size_t ended = 0;
  for (const auto& m : messages)
    if (auto* s = m.get<SourceStatus>(); s && s->state == SourceStatus::State::Ended) ++ended;
  EXPECT_EQ(ended, 3u);  // one camera, two microphones
}

TEST(Replay, AStreamThatFailsMidwayEndsAloneAndIsReported) {
  TempDir dir;
  const auto s = dir / "session";
  std::filesystem::copy(bundled_session(), s, std::filesystem::copy_options::recursive);
  Session session = load_session(s);
  // The file breaks after loading (a disk error, a camera that vanished mid-recording).
  std::filesystem::resize_file(s / "mic_right.wav", 44 + 16000 * 2 * 3);
  VirtualClock clock;
  LocalBus bus;
  std::vector<SourceStatus> statuses;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto sub = bus.subscribe(std::string(SourceStatus::kType), [&](const Message& m) { statuses.push_back(*m.get<SourceStatus>()); },
                           inline_options);
  ReplayStats stats = replay_session(session, bus, clock);
  bus.shutdown();
  EXPECT_EQ(stats.frames, 240);                   // the camera went on
  EXPECT_EQ(stats.audio_samples, 24 * 16000 + 3 * 16000);  // left whole, right until the cut
  bool right_ended = false;
  for (const auto& st : statuses) right_ended |= st.device == "mic.right" && st.state != SourceStatus::State::Started;
  EXPECT_TRUE(right_ended);
}

TEST(Replay, PacedReplayFollowsTheWallClock) {
  TempDir dir;
  const auto s = dir / "session";
  std::filesystem::copy(bundled_session(), s, std::filesystem::copy_options::recursive);
  Session session = load_session(s);
  VirtualClock clock;
  VirtualClock wall(from_ns(0));  // a wall clock we move ourselves
  LocalBus bus;
  ReplayOptions options;
  options.speed = 2.0;
  options.wall = &wall;
  std::atomic<bool> done{false};
  std::atomic<int> published{0};
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto counter = bus.subscribe("*", [&](const Message&) { ++published; }, inline_options);
  std::thread replay([&] {
    replay_session(session, bus, clock, options);
    done = true;
  });
  while (published.load() == 0) std::this_thread::yield();  // the replay has read its start time
  // At speed 2, five wall seconds bring the session to ten seconds and no further.
  wall.set(from_ns(5'000'000'000));
  while (clock.now() < session.start + std::chrono::seconds(10)) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_LE(clock.now(), session.start + std::chrono::seconds(10));
  EXPECT_FALSE(done.load());
  wall.set(from_ns(20'000'000'000));
  replay.join();
  EXPECT_TRUE(done.load());
  bus.shutdown();
}
