// The kiosk's configuration file: the example parses, every bad field is named with its line and
// reason, unknown fields and device numbers are refused, and `dubravka run --check-config` says what
// would be opened.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/kiosk/config.hpp"
#include "ops_support.hpp"

using namespace dubravka;
using namespace dubravka::kiosk;

namespace {

const std::filesystem::path kConfig = test::kTests / "../config";

std::vector<Diagnostic> problems_of(const std::string& text) {
  try {
    parse_kiosk_config(text, "/etc/dubravka/kiosk.json");
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

bool has(const std::vector<Diagnostic>& problems, int line, const std::string& part) {
  for (const auto& d : problems)
    if (d.line == line && d.reason.find(part) != std::string::npos) return true;
  return false;
}

std::string dump(const std::vector<Diagnostic>& problems) {
  std::string s;
  for (const auto& d : problems) s += d.to_string() + "\n";
  return s;
}

TEST(KioskConfig, TheExampleParsesWithEveryPart) {
  const KioskConfig c = load_kiosk_config(kConfig / "kiosk.example.json");
  ASSERT_EQ(c.cameras.size(), 1u);
  EXPECT_EQ(c.cameras[0].id, "front");
  EXPECT_EQ(c.cameras[0].source.rfind("v4l2:/dev/v4l/by-id/", 0), 0u);
  ASSERT_EQ(c.cameras[0].areas.size(), 2u);
  EXPECT_EQ(c.cameras[0].areas[1].rect, (Rect{320, 0, 320, 480}));
  ASSERT_EQ(c.microphones.size(), 2u);
  EXPECT_EQ(c.microphones[1].device, "USB Audio");
  EXPECT_EQ(c.microphones[1].channel, 1);
  EXPECT_EQ(c.screen, "fullscreen");
  EXPECT_EQ(c.loudspeaker_device, "HDA Intel PCH");
  EXPECT_FALSE(c.record);
  EXPECT_EQ(c.health_interval_s, 5);
  // Relative paths are the configuration file's folder's.
  EXPECT_EQ(c.script.lexically_normal(), (kConfig / "../scripts/dubrovnik.aiml").lexically_normal());
  EXPECT_TRUE(std::filesystem::exists(c.script));
}

TEST(KioskConfig, EveryBadFieldIsNamedWithItsLineAndAllAreListed) {
  const std::string text = R"({
  "format": "dubravka-kiosk",
  "version": 1,
  "cameras": [
    {"source": "/dev/video0", "fps": 500,
     "areas": {"middle": [0, 0, 10, 10], "left": [0, 0, 900, 10]}}
  ],
  "microphones": [
    {"area": "left", "device": "2", "chanel": 1},
    {"area": "left", "file": "a.wav", "device": "USB"}
  ],
  "screen": {"mode": "big", "size": "huge"},
  "loudspeakr": {},
  "character": "nobody",
  "health_interval_s": "often"
})";
  const auto p = problems_of(text);
  EXPECT_TRUE(has(p, 5, "changes across reboots")) << dump(p);
  EXPECT_TRUE(has(p, 5, "outside [1, 240]")) << dump(p);
  EXPECT_TRUE(has(p, 6, "must be left or right")) << dump(p);
  EXPECT_TRUE(has(p, 6, "outside the 640x480 frame")) << dump(p);
  EXPECT_TRUE(has(p, 9, "device number")) << dump(p);
  EXPECT_TRUE(has(p, 9, "unknown field 'chanel'")) << dump(p);
  EXPECT_TRUE(has(p, 10, "two microphones serve area 'left'")) << dump(p);
  EXPECT_TRUE(has(p, 10, "either 'device' or 'file'")) << dump(p);
  EXPECT_TRUE(has(p, 12, "must be window, fullscreen or none")) << dump(p);
  EXPECT_TRUE(has(p, 12, "WIDTHxHEIGHT")) << dump(p);
  EXPECT_TRUE(has(p, 13, "unknown field 'loudspeakr'")) << dump(p);
  EXPECT_TRUE(has(p, 14, "no rig profile 'nobody'")) << dump(p);
  EXPECT_TRUE(has(p, 15, "must be a number")) << dump(p);
  for (const auto& d : p) EXPECT_EQ(d.file, "/etc/dubravka/kiosk.json");
}

// The recognizer's thresholds by the names of `dubravka asr --asr-option`: given ones reach the
// options the kiosk's ASR is built with, the rest keep the recognizer's defaults, and an unknown name
// or a value that is not a number is named with its line.
TEST(KioskConfig, TheRecognizerThresholdsAreSetByNameAndCheckedWithTheirLine) {
  const auto options = [](const KioskConfig& c) {
    asr::RecognizerOptions o;
    for (const auto& s : c.recognizer_settings) asr::set_recognizer_option(o, s);
    return o;
  };
  const KioskConfig example_config = load_kiosk_config(kConfig / "kiosk.example.json");
  const asr::RecognizerOptions defaults, example = options(example_config);
  EXPECT_FALSE(example_config.recognizer_settings.empty());
  EXPECT_EQ(example.lm_max_speech_left_out, defaults.lm_max_speech_left_out);
  EXPECT_EQ(example.lm_anchor_rank, defaults.lm_anchor_rank);
  EXPECT_EQ(example.noise_floor_db, defaults.noise_floor_db);
  const std::string text = R"({
  "format": "dubravka-kiosk", "version": 1,
  "microphones": [{"area": "left", "device": "USB Audio"}],
  "recognizer": {"closed_margin": -9, "lm_left_out": 0.5}
})";
  const KioskConfig c = parse_kiosk_config(text, "/etc/dubravka/kiosk.json");
  const asr::RecognizerOptions o = options(c);
  EXPECT_EQ(o.closed_margin, -9);
  EXPECT_EQ(o.lm_max_speech_left_out, 0.5);
  EXPECT_EQ(o.max_utterance_llr, defaults.max_utterance_llr);
  EXPECT_EQ(c.recognizer_settings, (std::vector<std::string>{"closed_margin=-9", "lm_left_out=0.5"}));
  EXPECT_NE(describe(c).find("recognizer: closed_margin=-9, lm_left_out=0.5"), std::string::npos) << describe(c);
  const auto p = problems_of(R"({
  "format": "dubravka-kiosk", "version": 1,
  "microphones": [{"area": "left", "device": "USB Audio"}],
  "recognizer": {"closed_margn": 1,
                 "lm_left_out": "long"}
})");
  EXPECT_TRUE(has(p, 4, "unknown recognizer option 'closed_margn'")) << dump(p);
  EXPECT_TRUE(has(p, 4, "lm_anchor_rank")) << dump(p);  // the known names are listed
  EXPECT_TRUE(has(p, 5, "must be a number")) << dump(p);
  EXPECT_TRUE(has(problems_of(R"({"format": "dubravka-kiosk", "version": 1, "microphones": [{"area": "left"}], "recognizer": 3})"), 1, "must be an object"));
}

TEST(KioskConfig, SyntaxErrorsGiveLineAndColumn) {
  const auto p = problems_of("{\n  \"format\": \"dubravka-kiosk\",\n  \"version\": 1\n  \"cameras\": []\n}\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].line, 4) << dump(p);
  EXPECT_GT(p[0].column, 0);
  EXPECT_NE(p[0].reason.find("not valid JSON"), std::string::npos);
  EXPECT_EQ(problems_of("").size(), 1u);
  // Found by the fuzzer: a number beyond a double's range threw past the parser's error handling.
  const auto huge = problems_of("{\n  \"version\": 1,\n  \"health_interval_s\": 8880.80E249571729\n}");
  ASSERT_EQ(huge.size(), 1u);
  EXPECT_EQ(huge[0].line, 3) << dump(huge);
  EXPECT_NE(huge[0].reason.find("number overflow"), std::string::npos) << dump(huge);
  EXPECT_EQ(problems_of("[]").size(), 1u);
  EXPECT_TRUE(has(problems_of(R"({"format": "dubravka-kiosk", "version": 2, "cameras": [{"source": "file:a.mp4"}]})"), 1, "version 2"));
  EXPECT_TRUE(has(problems_of(R"({"format": "dubravka-kiosk", "version": 1})"), 1, "no camera and no microphone"));
}

TEST(KioskConfig, CheckConfigPrintsWhatWouldBeOpenedAndExits) {
  auto r = test::run("run --config " + (kConfig / "kiosk.files.json").string() + " --check-config");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("camera front: loop:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("looping"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("microphone left: audio file"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("recording: off (nothing is stored)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("configuration ok"), std::string::npos) << r.output;
  // A device that is not there now is a warning about this machine, not an error in the file.
  r = test::run("run --config " + (kConfig / "kiosk.example.json").string() + " --check-config");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("is not there now"), std::string::npos) << r.output;
  // A bad file: exit 2, every problem as file:line: reason.
  const auto bad = test::ops_dir("config") / "bad.json";
  std::ofstream(bad) << "{\n  \"format\": \"dubravka-kiosk\",\n  \"version\": 1,\n  \"cameras\": [{\"source\": \"device:0\"}],\n  \"colour\": 1\n}\n";
  r = test::run("run --config " + bad.string() + " --check-config");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":4: cameras[0].source"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":5: colour: unknown field"), std::string::npos) << r.output;
}

}  // namespace
