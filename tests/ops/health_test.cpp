// The kiosk's health report: rates and levels per device from what passes on the bus, stalled stages
// named, faults in force listed; the message goes through the registry and the event log.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message_registry.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/kiosk/health.hpp"

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

using namespace dubravka;
using namespace dubravka::kiosk;
using namespace std::chrono_literals;

namespace {

class HealthTest : public ::testing::Test {
 protected:
  HealthTest() : clock_(TimePoint(1000s)) {
    HealthOptions o;
    o.interval = 5s;
    o.cameras = {"front"};
    o.microphones = {"left", "right"};
    monitor_ = std::make_unique<HealthMonitor>(bus_, clock_, o);
    SubscribeOptions so;
    so.delivery = Delivery::Inline;
    sub_ = bus_.subscribe(std::string(Health::kType), [this](const Message& m) { published_.push_back(*m.get<Health>()); }, so);
  }
  template <class T>
  void send(T value, const std::string& source) {
    bus_.publish(make_message(std::move(value), source, clock_.now(), clock_));
  }
  void status(const std::string& device, SourceStatus::State state, const std::string& detail = "") {
    send(SourceStatus{device, state, detail}, device);
  }
  // `seconds` of a 10 fps camera (when `frames`) and 20 ms audio blocks at these amplitudes.
  void run(double seconds, bool frames, double left_amplitude, double right_amplitude) {
    for (int ms = 0; ms < seconds * 1000; ms += 20) {
      clock_.advance(20ms);
      if (frames && ms % 100 == 0) send(VideoFrame{"front", ms / 100, cv::Mat(8, 8, CV_8UC3, cv::Scalar(100, 100, 100))}, "camera.front");
      for (auto [mic, amplitude] : {std::pair{"left", left_amplitude}, std::pair{"right", right_amplitude}}) {
        if (amplitude < 0) continue;
        AudioBlock b;
        b.microphone = mic;
        b.area = mic;
        for (int i = 0; i < 320; ++i) {
          const double v = amplitude * std::sin(i * 0.2) * 32767;
          b.samples.push_back(static_cast<std::int16_t>(std::clamp(v, -32767.0, 32767.0)));
        }
        send(std::move(b), std::string("mic.") + mic);
      }
      monitor_->heartbeat();
    }
  }

  LocalBus bus_;
  VirtualClock clock_;
  std::unique_ptr<HealthMonitor> monitor_;
  Subscription sub_;
  std::vector<Health> published_;
};

TEST_F(HealthTest, RatesLevelsAndStatesOfEachDevice) {
  Health h = monitor_->report();
  ASSERT_EQ(h.cameras.size(), 1u);
  EXPECT_EQ(h.cameras[0].state, "waiting");  // expected but not started yet
  status("camera.front", SourceStatus::State::Started);
  status("mic.left", SourceStatus::State::Started);
  status("mic.right", SourceStatus::State::Started);
  run(5, true, 0.1, 20.0);  // left: a tone at -23 dBFS; right: clipped all the time
  h = monitor_->report();
  EXPECT_NEAR(h.interval_s, 5, 0.01);
  EXPECT_NEAR(h.cameras[0].fps, 10, 0.3);
  EXPECT_EQ(h.cameras[0].state, "running");
  ASSERT_EQ(h.microphones.size(), 2u);
  EXPECT_EQ(h.microphones[0].id, "left");
  EXPECT_NEAR(h.microphones[0].level_db, -23, 1);
  EXPECT_EQ(h.microphones[0].state, "running");
  EXPECT_EQ(h.microphones[1].state, "clipping");
  EXPECT_GT(h.microphones[1].clipped, 0.5);
  EXPECT_TRUE(h.stalled.empty());
  EXPECT_EQ(h.recognizer, "idle");
  EXPECT_GT(h.rss_mb, 1);
  ASSERT_EQ(published_.size(), 2u);
  EXPECT_EQ(published_.back(), h);
  // Silence on the left is reported as such.
  run(5, true, 0.0, 0.1);
  h = monitor_->report();
  EXPECT_EQ(h.microphones[0].state, "silent");
  EXPECT_EQ(h.microphones[1].state, "running");
}

TEST_F(HealthTest, AStageThatStopsMovingIsNamed) {
  status("camera.front", SourceStatus::State::Started);
  status("mic.left", SourceStatus::State::Started);
  run(2, true, 0.1, -1);
  clock_.advance(5s);  // nothing for 5 s: no frame, no audio, no tick of the pipeline loop
  const Health h = monitor_->report();
  EXPECT_EQ(h.cameras[0].state, "stalled");
  EXPECT_EQ(h.microphones[0].state, "stalled");
  std::string all;
  for (const auto& s : h.stalled) all += s + "\n";
  EXPECT_NE(all.find("camera.front: no frame for 5 s"), std::string::npos) << all;
  EXPECT_NE(all.find("mic.left: no audio for 5 s"), std::string::npos) << all;
  EXPECT_NE(all.find("pipeline: has not ticked for 5 s"), std::string::npos) << all;
  // It moves again: nothing stalled.
  run(1, true, 0.1, -1);
  EXPECT_TRUE(monitor_->report().stalled.empty());
}

TEST_F(HealthTest, FaultsAndFailedDevicesAreListedUntilTheyEnd) {
  status("camera.front", SourceStatus::State::Started);
  status("camera.front", SourceStatus::State::Failed, "video file x delivers black frames (lens covered, lights off or no signal)");
  report_fault(bus_, clock_, "script", true, "scripts/new.aiml refused: 2 problems");
  Health h = monitor_->report();
  EXPECT_EQ(h.cameras[0].state, "black");
  ASSERT_EQ(h.faults.size(), 2u);
  EXPECT_EQ(h.faults[1], "script: scripts/new.aiml refused: 2 problems");
  status("camera.front", SourceStatus::State::Recovered, "picture is back");
  report_fault(bus_, clock_, "script", false, "scripts/new.aiml took over");
  run(1, true, -1, -1);
  h = monitor_->report();
  EXPECT_EQ(h.cameras[0].state, "running");
  EXPECT_TRUE(h.faults.empty());
}

// What the journal keeps: the kiosk's default level is warn (dubravka --log-level).
class JournalAtWarn {
 public:
  JournalAtWarn() : previous_(spdlog::default_logger()) {
    auto logger = std::make_shared<spdlog::logger>("journal", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_));
    logger->set_level(spdlog::level::warn);
    spdlog::set_default_logger(logger);
  }
  ~JournalAtWarn() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

// The split kiosk's render component draws in another process and sends its count once a second.
TEST_F(HealthTest, FramesCountedInAnotherProcessAreTheRenderRate) {
  for (int i = 0; i < 5; ++i) {
    clock_.advance(1s);
    monitor_->frames_drawn(30);
    monitor_->heartbeat();
  }
  const Health h = monitor_->report();
  EXPECT_NEAR(h.render_fps, 30, 0.1);
  EXPECT_TRUE(h.stalled.empty());
}

TEST_F(HealthTest, TheRenderRateIsReportedAndAStalledRenderNamed) {
  EXPECT_EQ(monitor_->report().render_fps, 0);  // nothing draws: no rate, no stall
  EXPECT_TRUE(monitor_->report().stalled.empty());
  JournalAtWarn journal;
  for (int i = 0; i < 150; ++i) {  // 30 frames a second for 5 s
    clock_.advance(std::chrono::microseconds(33'333));
    monitor_->frame_drawn();
    monitor_->heartbeat();
  }
  clock_.advance(5s - 150 * std::chrono::microseconds(33'333));
  Health h = monitor_->report();
  EXPECT_NEAR(h.render_fps, 30, 0.1);
  EXPECT_TRUE(h.stalled.empty());
  clock_.advance(4s);  // the view stops drawing; the pipeline goes on
  monitor_->heartbeat();
  h = monitor_->report();
  EXPECT_EQ(h.render_fps, 0);
  ASSERT_EQ(h.stalled.size(), 1u);
  EXPECT_EQ(h.stalled[0], "render: no frame drawn for 4 s");
  EXPECT_NE(journal.text().find("stalled: render: no frame drawn for 4 s"), std::string::npos) << journal.text();
  monitor_->frame_drawn();
  monitor_->heartbeat();
  EXPECT_TRUE(monitor_->report().stalled.empty());
  EXPECT_NE(journal.text().find("render is moving again"), std::string::npos) << journal.text();
}

TEST_F(HealthTest, RecoveriesReachTheJournalAtItsDefaultLevel) {
  JournalAtWarn journal;
  report_fault(bus_, clock_, "speech", true, "utterance 2 failed");
  report_fault(bus_, clock_, "speech", false, "utterance 3 spoken");
  status("camera.front", SourceStatus::State::Failed, "video file x delivers black frames");
  status("camera.front", SourceStatus::State::Recovered, "picture is back after 40 black frames");
  const std::string text = journal.text();
  EXPECT_NE(text.find("speech: utterance 2 failed"), std::string::npos) << text;
  EXPECT_NE(text.find("speech is back: utterance 3 spoken"), std::string::npos) << text;
  EXPECT_NE(text.find("camera.front is back (picture is back after 40 black frames)"), std::string::npos) << text;
}

TEST(HealthMessage, GoesThroughTheRegistryAndTheEventLog) {
  Health h;
  h.interval_s = 5;
  h.cameras = {{"front", 9.9, "running"}};
  h.microphones = {{"left", -31.5, 0.01, "running"}};
  h.recognizer = "hearing left";
  h.realizer_queue = 1;
  h.pose_fps = 25;
  h.render_fps = 59.9;
  h.rss_mb = 512.5;
  h.stalled = {"mic.right: no audio for 4 s"};
  VirtualClock clock(TimePoint(5s));
  const Message m = make_message(h, "health", clock.now(), clock);
  std::istringstream in("{\"dubravka_event_log\":1}\n" + encode_event_line(m) + "\n" +
                        encode_event_line(make_message(Fault{"event log", true, "read-only"}, "kiosk", clock.now(), clock)) + "\n");
  const MessageRegistry registry = MessageRegistry::with_core_types();
  EventLogReader reader(in, "log", registry);
  auto back = reader.next();
  ASSERT_TRUE(back);
  ASSERT_NE(back->get<Health>(), nullptr) << "kiosk.health is not a registered type";
  EXPECT_EQ(*back->get<Health>(), h);
  back = reader.next();
  ASSERT_TRUE(back && back->get<Fault>());
  EXPECT_EQ(back->get<Fault>()->detail, "read-only");
  EXPECT_TRUE(reader.problems().empty());
}

}  // namespace
