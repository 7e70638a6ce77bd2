// Faults injected while a session plays through the live path (`dubravka run` with a video file as the
// camera and WAV files as the microphones): a camera file that ends early, black frames, a microphone
// that goes silent, one that delivers only clipping noise; and while a recorded session replays: the
// TTS failing one utterance. Each time the kiosk carries on with what still works, says what happened
// in the log and on the bus, and reports recovery when the fault ends.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "cli_support.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/health_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "ops_support.hpp"

using namespace dubravka;

namespace {

// Room tone at about -30 dBFS, with `silent` and `clipping` stretches (seconds).
std::vector<std::int16_t> mic_audio(double seconds, std::pair<double, double> silent = {-1, -1}, std::pair<double, double> clipping = {-1, -1}) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 1000);
  std::vector<std::int16_t> s(static_cast<std::size_t>(seconds * 16000));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / 16000;
    if (t >= silent.first && t < silent.second) s[i] = 0;
    else if (t >= clipping.first && t < clipping.second) s[i] = (rng() & 1) ? 32767 : -32768;
    else s[i] = static_cast<std::int16_t>(std::clamp(noise(rng), -32767.0, 32767.0));
  }
  return s;
}

struct KioskRun {
  test::CommandResult result;
  std::vector<Message> log;
  std::vector<std::pair<double, Health>> health;  // seconds from the first message
  std::vector<SourceStatus> statuses;
  int frames_after(double t) const {
    int n = 0;
    for (const auto& m : log) n += m.type == VideoFrame::kType && to_seconds(m.origin - log.front().origin) > t;
    return n;
  }
};

KioskRun run_kiosk(const std::filesystem::path& dir, const std::filesystem::path& video, const std::filesystem::path& left,
              const std::filesystem::path& right, double seconds) {
  KioskRun r;
  const auto log = dir / "events.jsonl";
  r.result = test::run("run --headless --no-audio --health-interval 1 --seconds " + std::to_string(seconds) + " --camera device:" +
                       video.string() + " --mic left=file:" + left.string() + " --mic right=file:" + right.string() + " --log " + log.string());
  r.log = test::read_log(log);
  for (const auto& m : r.log) {
    if (const auto* h = m.get<Health>()) r.health.emplace_back(to_seconds(m.origin - r.log.front().origin), *h);
    if (const auto* s = m.get<SourceStatus>()) r.statuses.push_back(*s);
  }
  return r;
}

std::vector<std::string> mic_states(const KioskRun& r, const std::string& mic) {
  std::vector<std::string> states;
  for (const auto& [t, h] : r.health)
    for (const auto& m : h.microphones)
      if (m.id == mic && (states.empty() || states.back() != m.state)) states.push_back(m.state);
  return states;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + " | ";
  return s;
}

TEST(Faults, AMicrophoneThatGoesSilentAndOneThatClipsAreReportedAndRecover) {
  const auto dir = test::ops_dir("fault_mics");
  test::write_video(dir / "cam.avi", 100, 10);
  test::write_wav16(dir / "left.wav", mic_audio(10, {2.5, 6}));
  test::write_wav16(dir / "right.wav", mic_audio(10, {-1, -1}, {2.5, 6}));
  const KioskRun r = run_kiosk(dir, dir / "cam.avi", dir / "left.wav", dir / "right.wav", 9);
  ASSERT_EQ(r.result.status, 0) << r.result.output;
  ASSERT_GE(r.health.size(), 6u);
  const auto left = mic_states(r, "left"), right = mic_states(r, "right");
  // running -> silent -> running, and running -> clipping -> running.
  ASSERT_GE(left.size(), 3u) << join(left);
  EXPECT_EQ(left[0], "running") << join(left);
  EXPECT_EQ(left[1], "silent") << join(left);
  EXPECT_EQ(left[2], "running") << join(left);
  ASSERT_GE(right.size(), 3u) << join(right);
  EXPECT_EQ(right[1], "clipping") << join(right);
  EXPECT_EQ(right[2], "running") << join(right);
  // The fault is in the report while it lasts; the camera went on throughout.
  bool named = false;
  for (const auto& [t, h] : r.health)
    for (const auto& f : h.faults) named = named || f.find("mic.right: clipping") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_GT(r.frames_after(7), 10);
}

TEST(Faults, BlackFramesAreReportedAndThePictureComingBackToo) {
  const auto dir = test::ops_dir("fault_black");
  test::write_video(dir / "cam.avi", 100, 10, 30, 60);  // black from 3 s to 6 s
  test::write_wav16(dir / "mic.wav", mic_audio(10));
  const KioskRun r = run_kiosk(dir, dir / "cam.avi", dir / "mic.wav", dir / "mic.wav", 9);
  ASSERT_EQ(r.result.status, 0) << r.result.output;
  std::vector<std::string> states;
  for (const auto& s : r.statuses)
    if (s.device == "camera.front") states.push_back(s.detail);
  ASSERT_GE(states.size(), 3u) << join(states);
  EXPECT_NE(states[1].find("black frames"), std::string::npos) << join(states);
  EXPECT_NE(states[2].find("picture is back"), std::string::npos) << join(states);
  EXPECT_NE(r.result.output.find("delivers black frames"), std::string::npos) << r.result.output;  // in the log
  bool black = false, running_after = false;
  for (const auto& [t, h] : r.health) {
    if (h.cameras.at(0).state == "black") black = true;
    else if (black && h.cameras.at(0).state == "running") running_after = true;
  }
  EXPECT_TRUE(black);
  EXPECT_TRUE(running_after);
}

TEST(Faults, ACameraFileThatEndsEarlyLeavesTheMicrophonesWorking) {
  const auto dir = test::ops_dir("fault_short");
  test::write_video(dir / "cam.avi", 30, 10);  // 3 s of a 9 s run
  test::write_wav16(dir / "mic.wav", mic_audio(10));
  const KioskRun r = run_kiosk(dir, dir / "cam.avi", dir / "mic.wav", dir / "mic.wav", 9);
  ASSERT_EQ(r.result.status, 0) << r.result.output;
  bool ended = false;
  for (const auto& s : r.statuses) ended = ended || (s.device == "camera.front" && s.state == SourceStatus::State::Ended);
  EXPECT_TRUE(ended);
  EXPECT_NE(r.result.output.find("camera.front ended (end of"), std::string::npos) << r.result.output;
  // Later reports: the camera ended, the microphones still running, nothing named as stalled.
  ASSERT_FALSE(r.health.empty());
  const Health& last = r.health.back().second;
  EXPECT_EQ(last.cameras.at(0).state, "ended");
  EXPECT_EQ(last.microphones.at(0).state, "running");
  EXPECT_TRUE(last.stalled.empty()) << join(last.stalled);
  int blocks_late = 0;
  for (const auto& m : r.log) blocks_late += m.type == AudioBlock::kType && to_seconds(m.origin - r.log.front().origin) > 6;
  EXPECT_GT(blocks_late, 50);
}

// The real espeak-ng synthesis of her second line is stopped (--fail-utterance 2): that line is not
// heard, the realizer says so in its feedback, the kiosk raises a kiosk.fault for "speech" and clears
// it when her next line is heard; the dialogue goes on (this session has five lines).
TEST(Faults, TheTtsFailingOneUtteranceIsReportedAndTheNextLinesAreSpoken) {
  const auto dir = test::ops_dir("fault_tts");
  const std::string session = (test::kSessions / "welcome_second_visitor").string();
  const auto r = test::run("replay " + session + " --speed 0 --fail-utterance 2 --log " + (dir / "events.jsonl").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto log = test::read_log(dir / "events.jsonl");
  std::vector<TimePoint> lines, heard;
  int failures = 0;
  std::optional<TimePoint> failed_at, recovered_at;
  for (const auto& m : log) {
    if (m.type == Utterance::kType) lines.push_back(m.origin);
    if (m.type == AgentAudio::kType) heard.push_back(m.origin);
    if (const auto* f = m.get<RealizerFeedback>(); f && f->xml.find("SPEECH_FAILED") != std::string::npos) ++failures;
    if (const auto* f = m.get<Fault>(); f && f->stage == "speech") {
      if (f->active && !failed_at) failed_at = m.origin;
      if (!f->active && failed_at && !recovered_at) recovered_at = m.origin;
    }
  }
  ASSERT_EQ(lines.size(), 5u) << r.output;
  // Every line but the second was heard, the second one not: the first heard after the fault is the third.
  ASSERT_EQ(heard.size(), 4u) << r.output;
  EXPECT_EQ(failures, 1);
  ASSERT_TRUE(failed_at) << r.output;
  ASSERT_TRUE(recovered_at) << r.output;
  EXPECT_LT(heard[0], *failed_at);
  EXPECT_GT(heard[1], *failed_at);
  EXPECT_EQ(*recovered_at, heard[1]);  // cleared when she is heard again
  EXPECT_NE(r.output.find("kiosk: speech: "), std::string::npos) << r.output;  // in the log (journal)
  EXPECT_NE(r.output.find("synthesis stopped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("agent: 5 utterance(s)"), std::string::npos) << r.output;
}

}  // namespace
