// Faults injected while a session plays through the live path (`dubravka run` with a video file as the
// camera and WAV files as the microphones): a camera file that ends early, black frames, a microphone
// that goes silent, one that delivers only clipping noise; and while a recorded session replays: the
// TTS failing one utterance; and the log folder turning read-only mid-run. Each time the kiosk carries on with what still works, says what happened
// in the log and on the bus, and reports recovery when the fault ends.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <thread>

#include <unistd.h>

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
    if (const auto* a = m.get<AgentAudio>(); a && a->from == 0) heard.push_back(m.origin);  // a line's first piece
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

// The log folder is an ext4 disk (a loop-mounted image) that the kernel turns read-only mid-run, as it
// does on a disk error (errors=remount-ro; ext4's trigger_fs_error is that error). Permissions cannot
// stand in for it: the kiosk's file is open, and root ignores them. The kiosk carries on, counts what
// it could not write, says so in the journal, and writes again once a repaired disk is mounted there.
struct LoopDisk {
  std::filesystem::path dir, mount;
  int mounts = 0;
  static int sh(const std::string& command) { return test::run_command(command).status; }
  ~LoopDisk() {
    for (; mounts > 0; --mounts) sh("umount -l " + mount.string());
  }
};

TEST(Faults, TheLogFolderTurningReadOnlyLosesCountedMessagesAndWritingResumes) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to loop-mount an ext4 image";
  const auto dir = test::ops_dir("fault_log_ro");
  LoopDisk disk{dir, dir / "logs"};
  std::filesystem::create_directories(disk.mount);
  const std::string img = (dir / "disk.img").string(), mnt = disk.mount.string();
  ASSERT_EQ(LoopDisk::sh("truncate -s 64M " + img + " && mkfs.ext4 -q -F " + img), 0);
  if (LoopDisk::sh("mount -o loop,errors=remount-ro " + img + " " + mnt) != 0) GTEST_SKIP() << "cannot loop-mount here";
  disk.mounts = 1;
  const auto source = test::run_command("findmnt -n -o SOURCE --target " + mnt).output;
  const std::string device = std::filesystem::path(source.substr(0, source.find('\n'))).filename().string();
  const std::filesystem::path trigger = "/sys/fs/ext4/" + device + "/trigger_fs_error";
  if (!std::filesystem::exists(trigger)) GTEST_SKIP() << "no " << trigger;
  test::write_video(dir / "cam.avi", 140, 10);
  test::write_wav16(dir / "mic.wav", mic_audio(14));
  const auto log = disk.mount / "events.jsonl";
  test::CommandResult r;
  std::thread kiosk([&] {
    r = test::run("run --headless --no-audio --health-interval 1 --seconds 12 --camera device:" + (dir / "cam.avi").string() +
                  " --mic left=file:" + (dir / "mic.wav").string() + " --mic right=file:" + (dir / "mic.wav").string() + " --log " + log.string());
  });
  // Once the log has begun: what is on the disk so far is kept (sync), then the disk error.
  for (int i = 0; i < 100 && (!std::filesystem::exists(log) || std::filesystem::file_size(log) < 100000); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_EQ(LoopDisk::sh("sync -f " + mnt + " && echo 1 > " + trigger.string()), 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  // The repaired disk (a checked copy of the image) mounted over the folder: the path is writable again.
  const std::string fixed = (dir / "fixed.img").string();
  LoopDisk::sh("cp " + img + " " + fixed + "; e2fsck -fy " + fixed);
  EXPECT_EQ(LoopDisk::sh("mount -o loop " + fixed + " " + mnt), 0);
  disk.mounts = 2;
  kiosk.join();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("kiosk: event log: write failed (Read-only file system)"), std::string::npos) << r.output;
  const auto messages = test::read_log(log);
  std::optional<TimePoint> back;
  std::uint64_t lost = 0;
  for (const auto& m : messages)
    if (const auto* f = m.get<Fault>(); f && f->stage == "event log" && !f->active && !back) {
      back = m.origin;
      lost = std::stoull(f->detail.substr(f->detail.find("; ") + 2));
    }
  ASSERT_TRUE(back) << r.output;  // the end of the fault is in the log (its start could not be)
  EXPECT_GT(lost, 100u);  // about 3 s of frames and audio blocks
  int health_after = 0, frames_after = 0;
  for (const auto& m : messages) {
    health_after += m.type == Health::kType && m.origin > *back;
    frames_after += m.type == VideoFrame::kType && m.origin > *back;
  }
  EXPECT_GE(health_after, 2);
  EXPECT_GT(frames_after, 20);
}

}  // namespace
