// `dubravka replay SESSION --check` and `dubravka run`: the bundled session through the whole pipeline (perception, ASR,
// dialogue, realizer), compared with its expected.json.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace {

using dubravka::test::CommandResult;
using dubravka::test::run;

const std::filesystem::path kSessions = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions";
// The unit-test fixture (a voiced test signal), and the realistic session `run` replays without a camera.
const std::filesystem::path kSession = kSessions / "synthetic_two_visitors";
const std::filesystem::path kBundled = kSessions / "welcome_second_visitor";

// The lines after "check against" (the verdicts), and the transcript lines.
std::string section(const std::string& output, const std::string& from) {
  auto at = output.find(from);
  return at == std::string::npos ? std::string() : output.substr(at);
}

// The output without the lines about the video (the second run draws none).
std::string without_view(const std::string& output) {
  std::istringstream in(output);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind("video: ", 0) != 0 && line.rfind("Dubravka seen and heard: ", 0) != 0) kept += line + "\n";
  return kept;
}

// `dubravka run` on a machine without a camera (this one) replays the bundled session, checked: a
// visitor welcomed, his answer heard, the tour begun, a second visitor welcomed and the story resumed.
TEST(ReplayCheck, TheBundledSessionMeetsItsExpectationsTheSameEveryRun) {
  if (std::filesystem::exists("/dev/video0")) GTEST_SKIP() << "a camera is present: dubravka run would go live";
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const CommandResult first = run("run --speed 0 --headless --size 160x90 --fps 5 --out " + (dir / "kiosk.mp4").string() +
                                   " --log " + (dir / "kiosk-events.jsonl").string());
  EXPECT_EQ(first.status, 0) << first.output;
  // Headless (as on a build machine), she is drawn into the video the last line names.
  const auto video = dir / "kiosk.mp4";
  EXPECT_NE(first.output.find("Dubravka seen and heard: " + video.string() + "\n"), std::string::npos) << first.output;
  EXPECT_TRUE(std::filesystem::exists(video));
  EXPECT_NE(first.output.find("no camera found: replaying the bundled session"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("replaying the bundled session " + kBundled.string()), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("520 frames perceived"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("all expectations met"), std::string::npos) << first.output;
  for (const char* said : {"Hello and welcome to Dubrovnik", "you are in for a treat", "Please join us", "As I was saying"})
    EXPECT_NE(first.output.find(said), std::string::npos) << said << "\n" << first.output;
  // A replay runs on the session's clock: the same messages at the same times, so the same transcript
  // and the same verdicts, whichever command runs it.
  const CommandResult second = run("replay " + kBundled.string() + " --check --transcript --timeline " + (dir / "replay.html").string());
  // (leaving out the lines naming the files each wrote)
  const std::regex files("(event log|timeline): [^\n]*\n");
  EXPECT_EQ(std::regex_replace(section(second.output, "inputs:"), files, ""), std::regex_replace(without_view(section(first.output, "inputs:")), files, ""));
  // Both drew the session's timeline (run beside its log), with the verdicts: the same page.
  auto page = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string from_run = page(dir / "kiosk-timeline.html"), from_replay = page(dir / "replay.html");
  EXPECT_NE(from_run.find("16 of 16 expectations met"), std::string::npos);
  EXPECT_NE(from_run.find("data-lane=\"agent · says\""), std::string::npos);
  EXPECT_EQ(from_run, from_replay);
  std::filesystem::remove_all(dir);
}

TEST(ReplayCheck, AMissedExpectationIsNamedAndFails) {
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka_replay_check_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::copy(kSession, dir);
  nlohmann::json expected = nlohmann::json::parse(std::ifstream(dir / "expected.json"));
  for (auto& s : expected["situations"])
    if (s["what"] == "arrival" && s["area"] == "left") s["from_s"] = 10.0, s["to_s"] = 11.0;  // too late
  std::ofstream(dir / "expected.json") << expected.dump(2);
  const CommandResult r = run("replay " + dir.string() + " --check --no-faces");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("arrival left 10-11 s: NOT MET (arrivals on left at 2."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 expectation(s) not met"), std::string::npos) << r.output;
  // Without expected.json, --check is refused.
  std::filesystem::remove(dir / "expected.json");
  nlohmann::json session = nlohmann::json::parse(std::ifstream(dir / "session.json"));
  session.erase("expected");
  std::ofstream(dir / "session.json") << session.dump(2);
  EXPECT_EQ(run("replay " + dir.string() + " --check --no-asr").status, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
