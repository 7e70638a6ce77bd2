// `dubravka record`: the live path (a video file as the camera, WAV files as the microphones) into a
// session folder that `session check` accepts and that replays to the source's situations; owner-only
// files, no overwriting, and a full disk that stops the recording with what was recorded still valid.
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "ops_support.hpp"

using namespace dubravka;

namespace {

const std::filesystem::path kSource = test::kSessions / "welcome_second_visitor";

std::string devices_of(const std::filesystem::path& session, const std::string& camera_prefix = "device:") {
  return "--camera " + camera_prefix + (session / "camera_front.mp4").string() + " --mic left=file:" + (session / "mic_left.wav").string() +
         " --mic right=file:" + (session / "mic_right.wav").string();
}

unsigned mode_of(const std::filesystem::path& p) {
  struct stat st {};
  ::stat(p.c_str(), &st);
  return st.st_mode & 0777;
}

TEST(Record, FilesAreTheOwnersOnlyAndNothingIsOverwritten) {
  const auto dir = test::ops_dir("record_modes") / "session";
  auto r = test::run("record " + dir.string() + " " + devices_of(kSource) + " --seconds 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(mode_of(dir), 0700u);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(mode_of(e.path()), 0600u) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 5);  // session.json, front.mjpeg, front.ts, mic_left.wav, mic_right.wav
  r = test::run("session check " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  const auto before = std::filesystem::file_size(dir / "front.mjpeg");
  r = test::run("record " + dir.string() + " " + devices_of(kSource) + " --seconds 1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("refusing to overwrite"), std::string::npos) << r.output;
  EXPECT_EQ(std::filesystem::file_size(dir / "front.mjpeg"), before);
}

TEST(Record, AFullDiskStopsTheRecordingAndWhatWasRecordedIsValid) {
  const auto mnt = test::ops_dir("record_full");
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=1m") != 0) GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  const auto dir = mnt / "session";
  // A looping camera and microphones: only the disk can end this recording (1 MB holds about 1 s).
  const auto r = test::run("record " + dir.string() + " " + devices_of(kSource, "loop:") + " --seconds 30");
  const auto check = test::run("session check " + dir.string());
  const auto info = test::run("session info " + dir.string());
  // --quick takes the frame count from the file: raw MJPEG declares none, so it is counted anyway.
  const auto quick = test::run("replay " + dir.string() + " --quick");
  ::umount(mnt.c_str());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("stopped early: writing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_NE(info.output.find("\"frame_count\""), std::string::npos) << info.output;
  EXPECT_EQ(quick.status, 0) << quick.output;
}

TEST(Record, ARecordingOfASessionPlayedLiveReplaysToItsSituations) {
  const auto dir = test::ops_dir("record_replay") / "welcome";
  // The whole 52 s session, in real time, as a camera and two microphones would deliver it; the
  // recording ends when the files do.
  auto r = test::run("record " + dir.string() + " " + devices_of(kSource) + " --seconds 80");
  ASSERT_EQ(r.status, 0) << r.output;
  // What the source session expects to be recognised (its situations; the agent's actions depend on
  // the dialogue, not on the recording).
  nlohmann::json expected = nlohmann::json::parse(std::ifstream(kSource / "expected.json"));
  expected.erase("actions");
  expected["actions"] = nlohmann::json::array();
  std::ofstream(dir / "expected.json") << expected.dump(2);
  r = test::run("session check " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = test::run("replay " + dir.string() + " --check");
  EXPECT_NE(r.output.find("all expectations met"), std::string::npos) << r.output;
}

}  // namespace
