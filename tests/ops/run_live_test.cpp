// `dubravka run` with a video file and WAV files standing in for the camera and microphones (this
// machine has neither): frames arrive at the file's rate, the visitor is seen, nothing repeats.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "ops_support.hpp"

using namespace dubravka;

namespace {

int occurrences(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}

TEST(RunLive, AVideoFileAsTheCameraIsPlayedAtItsRateAndTheVisitorIsSeen) {
  const auto dir = test::ops_dir("run_live");
  const auto session = test::kSessions / "welcome_second_visitor";
  const auto log = dir / "events.jsonl";
  const auto r = test::run("run --headless --no-audio --seconds 7 --camera device:" + (session / "camera_front.mp4").string() +
                           " --mic left=file:" + (session / "mic_left.wav").string() + " --mic right=file:" +
                           (session / "mic_right.wav").string() + " --log " + log.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("delivers no frames"), std::string::npos) << r.output;
  EXPECT_LE(occurrences(r.output, "goes on silently"), 1) << r.output;
  const auto messages = test::read_log(log);
  std::vector<TimePoint> frames;
  bool arrival = false;
  for (const auto& m : messages) {
    if (m.type == VideoFrame::kType) frames.push_back(m.origin);
    if (const auto* u = m.get<Users>(); u && u->event == "arrival" && u->area == "left") arrival = true;
  }
  // 10 frames per second of the run, not the whole 52 s file in a burst.
  ASSERT_GE(frames.size(), 55u);
  EXPECT_LE(frames.size(), 75u);
  const double span = to_seconds(frames.back() - frames.front());
  EXPECT_NEAR(span, (static_cast<double>(frames.size()) - 1) / 10, 0.05);
  EXPECT_TRUE(arrival) << "the visitor who walks in at 3 s was never seen";
  EXPECT_GT(test::count_type(messages, std::string(AudioBlock::kType)), 500);  // 2 x 50 blocks/s
  // Health every 5 s: the camera at about 10 frames/s, both microphones running.
  std::vector<Health> health;
  for (const auto& m : messages)
    if (const auto* h = m.get<Health>()) health.push_back(*h);
  ASSERT_GE(health.size(), 1u);
  ASSERT_EQ(health[0].cameras.size(), 1u);
  EXPECT_NEAR(health[0].cameras[0].fps, 10, 1.5);
  ASSERT_EQ(health[0].microphones.size(), 2u);
  EXPECT_NE(health[0].microphones[0].state.find("running"), std::string::npos) << health[0].microphones[0].state;
  EXPECT_TRUE(health[0].stalled.empty());
}

}  // namespace
