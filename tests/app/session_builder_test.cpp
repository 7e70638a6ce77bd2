// `dubravka session build`: realistic sessions from scenario files, and the sessions built with it in
// tests/recorded_sessions/ (every one passes `session check`; replayed through perception and ASR they
// show the situations their ground truth says).
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "dubravka/core/paths.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using dubravka::test::CommandResult;
using dubravka::test::run;
using dubravka::test::run_command;

const fs::path kData = fs::path(DUBRAVKA_TEST_DATA);
const fs::path kSessions = kData / "recorded_sessions";
// What the whole kiosk does not do yet on a session, by session and the line of its expected.json
// (the check's "expected.json:LINE" prefix when it was listed) and the check's description of it,
// which is what is matched. Everything else each session expects,
// situations and agent actions, is met: a regression fails the test. The closing notes give the count.
const std::map<std::string, std::map<std::string, std::string>> kNotYet = {
    // Held out (measured only, not diagnosed): side talk is no longer answered, but "not interested" is not
    // said in its window; the history question is met with typed9's examples and kiosk8, not after hesit9 and typed9b.
    // kiosk10 (the offer interrupts; Choice offers again): both still not met.
    {"attention_history", {{"expected.json:88", "utterance not interested 44-60 s"}, {"expected.json:95", "utterance left seventh century 62.42-65.42 s"}}},
    // Held out: "Excuse me, is the old pharmacy still open?" is heard over her now, but misheard ("excuse
    // me evening old are you with the feel open"): she asks to repeat, so no 1317 and no prompt resumption.
    // kiosk10 (a 4 s resume timer after "please repeat"): both still not met.
    {"interruption", {{"expected.json:49", "utterance right 1317 54.69-57.69 s"}, {"expected.json:62", "utterance right As I was saying 57.69-69.69 s"}}},
    // Held out: "Um... where is the... the cathedral?" (heard as "home where is the the cathedral" before).
    // Answered on main with typed9's examples and kiosk8, not after hesit9's and typed9b's merges (not
    // diagnosed on this session, to keep it held out). kiosk10: hesitant_where shows the kind (matching's).
    {"hesitant_long_stay", {{"expected.json:131", "utterance right behind the Rector's Palace 58.63-61.63 s"}}},
    // lead11, authored, voices never used before: recognition. "Yes, it is." (en-029+f4) heard as "i am
    // leaving"; "Excuse me, when was the Minceta tower built?" as "... the means that tell ambulance" (in
    // FirstTime, still); the hesitant ticket question heard (no longer dropped as a tone) but misheard.
    {"midstop_questions", {{"expected.json:52", "utterance left treat 16.74-19.74 s"}, {"expected.json:59", "utterance left 1464 32.92-35.92 s"},
                           {"expected.json:66", "utterance As I was saying 32.92-52.92 s"}, {"expected.json:72", "utterance left thirty-five 66.5-69.5 s"}}},
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("dubravka_builder_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// The sessions built from a scenario (the synthetic one is a unit-test fixture of its own).
std::vector<std::string> built_sessions() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSessions))
    if (fs::exists(e.path() / "scenario.json")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// A shared recording cut off (a half-copied file) was read as far as it went: the line silently shorter.
TEST(SessionBuilder, ACutOffRecordingIsRefusedNamingTheFile) {
  const auto dir = temp_dir("cut");
  fs::create_directories(dir);
  const std::string whole = slurp(dubravka::shared_assets_dir() / "speech" / "speech_commands" / "yes.wav");
  ASSERT_GT(whole.size(), 2000u);
  const fs::path cut = dir / "yes_cut.wav";
  std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() / 2);
  const fs::path scenario = dir / "cut.json";
  std::ofstream(scenario) << R"({"format": "dubravka-scenario", "name": "cut", "duration_s": 2, "seed": 1,
    "cameras": [{"id": "front", "background": "/usr/share/doc/opencv-doc/examples/data/leuvenA.jpg",
                 "areas": {"left": [0, 0, 160, 240], "right": [160, 0, 160, 240]}}],
    "visitors": [{"id": "ana", "character": "Asian_F_1_Casual.glb", "area": "left", "enter_s": 0.2,
                  "lines": [{"at_s": 0.5, "recording": ")" << cut.string() << R"("}]}]})";
  const CommandResult r = run("session build " + scenario.string() + " " + (dir / "out").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(cut.string() + ": truncated"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(SessionBuilder, AScenarioBuiltTwiceGivesIdenticalFiles) {
  const auto scenario = kData / "data" / "scenarios" / "short.json";
  const auto a = temp_dir("a"), b = temp_dir("b");
  const CommandResult first = run("session build " + scenario.string() + " " + a.string());
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("(5 s, 1 camera(s),"), std::string::npos) << first.output;
  // The second build starts from other heap contents (glibc fills every fresh allocation with a pattern):
  // a file that depends on memory nobody wrote (as x264's SIMD macroblock tree did) differs then, not
  // only when thread timing on a loaded machine happens to change the heap.
  const CommandResult second = run_command("MALLOC_PERTURB_=165 " + std::string(DUBRAVKA_DUBRAVKA_EXE) + " session build " +
                                           scenario.string() + " " + b.string());
  ASSERT_EQ(second.status, 0) << second.output;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(a)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"session.json", "camera_front.mp4", "mic_left.wav", "mic_right.wav", "expected.json"}));
  // Not EXPECT_EQ: that would print both files.
  for (const auto& f : files) EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f << " differs between two builds";

  // The ground truth: she walks into the left area, speaks there, turns to the other side and back.
  const auto expected = nlohmann::json::parse(slurp(a / "expected.json"));
  std::set<std::string> kinds;
  for (const auto& s : expected["situations"]) kinds.insert(s["what"].get<std::string>() + " " + s.value("area", ""));
  EXPECT_EQ(kinds, (std::set<std::string>{"arrival left", "users ", "speech left", "attention left"})) << expected.dump(1);
  for (const auto& s : expected["situations"])
    if (s["what"] == "arrival") {
      EXPECT_NEAR(s["from_s"].get<double>(), 1.2, 0.4) << "her head crosses into the area about 1.5 s after she starts";
    }
  // The action's window is anchored at the end of her line and cut at the session's end.
  ASSERT_EQ(expected["actions"].size(), 1u);
  const auto& act = expected["actions"][0];
  EXPECT_EQ(act["text_contains"], "metres");
  EXPECT_GT(act["from_s"].get<double>(), 3.0);
  EXPECT_LT(act["from_s"].get<double>(), 4.5);
  EXPECT_EQ(act["to_s"].get<double>(), 5.0);
  EXPECT_EQ(run("session check " + a.string()).status, 0);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SessionBuilder, ABadScenarioIsNamedWithItsLineAndReason) {
  const auto dir = temp_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.json") << R"({
  "format": "dubravka-scenario",
  "duration_s": 5,
  "cameras": [{"id": "front", "background": "/nonexistent/plate.jpg", "areas": {"middle": [0, 0, 10, 10]}}],
  "visitors": [{"id": "x", "character": "Nobody.glb", "area": "left", "enter_s": 1,
                "lines": [{"at_s": 2, "text": "hi", "rate": 9000}]}],
  "actions": [{"what": "utterance", "after": "y.line1"}]
})";
  const CommandResult r = run("session build " + (dir / "scenario.json").string() + " " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  const std::string f = (dir / "scenario.json").string();
  EXPECT_NE(r.output.find(f + ":4: cameras[0].background: no such image: /nonexistent/plate.jpg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(f + ":4: cameras[0].areas.middle: area 'middle': must be left or right"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(f + ":5: visitors[0].character: no shared visitor character"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(f + ":6: visitors[0].lines[0].rate: 9000 is outside [80, 450]"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "session.json"));
  // Not JSON at all: the line and column of the mistake.
  std::ofstream(dir / "scenario.json") << "{\n  \"format\": \"dubravka-scenario\",\n  \"duration_s\": ,\n}";
  const CommandResult syntax = run("session build " + (dir / "scenario.json").string() + " " + (dir / "out").string());
  EXPECT_EQ(syntax.status, 2);
  EXPECT_NE(syntax.output.find(f + ":3:"), std::string::npos) << syntax.output;
  fs::remove_all(dir);
}

TEST(RecordedSessions, TenOrMoreBuiltSessionsEachPassSessionCheck) {
  const auto names = built_sessions();
  EXPECT_GE(names.size(), 10u);
  int heldout = 0;
  for (const auto& n : names) {
    const CommandResult r = run("session check " + (kSessions / n).string());
    EXPECT_EQ(r.status, 0) << n << ":\n" << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << n << ":\n" << r.output;
    const auto session = nlohmann::json::parse(slurp(kSessions / n / "session.json"));
    heldout += session.value("heldout", false);
    const auto expected = nlohmann::json::parse(slurp(kSessions / n / "expected.json"));
    EXPECT_FALSE(expected["actions"].empty()) << n << ": every session says what the agent should do";
  }
  EXPECT_GE(heldout, 2);
}

// Each built session through the whole kiosk (perception, ASR, dialogue, realizer with her voice and
// poses), checked against its expected.json: every situation and agent action is met but those listed
// in kNotYet.
class BuiltSessionReplay : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltSessionReplay, MeetsItsExpectations) {
  const fs::path dir = kSessions / GetParam();
  const CommandResult r = run("replay " + dir.string() + " --check");
  ASSERT_NE(r.status, 2) << r.output;
  const auto at = r.output.find("check against");
  ASSERT_NE(at, std::string::npos) << r.output;
  std::istringstream lines(r.output.substr(at));
  std::string line;
  int checked = 0, met = 0;
  const auto known = kNotYet.find(GetParam());
  while (std::getline(lines, line)) {
    if (line.rfind("expected.json:", 0) != 0) continue;
    ++checked;
    // Listed by its description (the line number is where it stood when listed: a field added to the
    // sessions' expected.json, like the speech situations' end_s, moves the lines).
    bool listed = false;
    if (known != kNotYet.end())
      for (const auto& [at, what] : known->second)
        if (line.find(": " + what + ": ") != std::string::npos) listed = true;
    if (line.find(": met") != std::string::npos) {
      ++met;
      // A replay is deterministic: an entry that is met now must leave the list, or a later
      // regression on it would go unseen.
      if (listed) ADD_FAILURE() << GetParam() << ": " << line << " (listed in kNotYet: remove it)";
      continue;
    }
    if (listed) continue;
    ADD_FAILURE() << GetParam() << ": " << line;
  }
  EXPECT_GT(checked, 0) << r.output;
  // The count only (a held-out session's lines are not to be read): the closing notes sum them per half.
  const bool heldout = nlohmann::json::parse(slurp(dir / "session.json")).value("heldout", false);
  std::printf("%s %s: %d of %d expectations met\n", heldout ? "held out" : "authored", GetParam().c_str(), met, checked);
}

INSTANTIATE_TEST_SUITE_P(RecordedSessions, BuiltSessionReplay, ::testing::ValuesIn(built_sessions()),
                         [](const auto& info) { return info.param; });
