#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sndfile.h>

#include "dubravka/kiosk/synthetic_session.hpp"
#include "dubravka/core/session.hpp"
#include "test_support.hpp"

using namespace dubravka;
using dubravka::testing::TempDir;
using dubravka::testing::bundled_session;
using dubravka::testing::read_text;
using dubravka::testing::write_text;

namespace {

// A copy of the bundled session that a test may break.
std::filesystem::path copy_bundled(const TempDir& dir) {
  const auto to = dir / "session";
  std::filesystem::copy(bundled_session(), to, std::filesystem::copy_options::recursive);
  return to;
}

// Every diagnostic's text, one per line.
std::string load_error(const std::filesystem::path& dir) {
  try {
    load_session(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& text) {
  try {
    parse_session(text, "/x/session.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void write_wav(const std::filesystem::path& file, int rate, int channels, int frames) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* sf = sf_open(file.c_str(), SFM_WRITE, &info);
  ASSERT_NE(sf, nullptr);
  std::vector<short> samples(static_cast<std::size_t>(frames * channels), 100);
  sf_write_short(sf, samples.data(), static_cast<sf_count_t>(samples.size()));
  sf_close(sf);
}

const char* kMinimal = R"({
  "format": "dubravka-session",
  "version": 1,
  "start_time": "2026-12-13T10:00:00Z",
  "microphones": [
    {"id": "left", "file": "left.wav", "sample_rate": 16000, "area": "left"}
  ]
})";

}  // namespace

TEST(Session, TheBundledSessionLoadsWithItsExpectations) {
  Session s = load_session(bundled_session());
  EXPECT_EQ(s.name, "synthetic_two_visitors");
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].frame_count, 240);
  EXPECT_EQ(s.cameras[0].areas.size(), 2u);
  ASSERT_NE(s.find_area("right"), nullptr);
  EXPECT_EQ(s.find_area("right")->rect, (Rect{160, 0, 160, 240}));
  ASSERT_EQ(s.microphones.size(), 2u);
  EXPECT_EQ(s.microphones[1].sample_count, 24 * 16000);
  EXPECT_EQ(s.duration, std::chrono::seconds(24));
  EXPECT_EQ(format_iso8601(s.start), "2026-12-13T10:00:00.000000000Z");
  ASSERT_TRUE(s.expected);
  EXPECT_EQ(s.expected->situations.size(), 13u);
  EXPECT_EQ(s.expected->situations[0].what, "arrival");
  EXPECT_EQ(s.expected->situations[0].attributes["area"], "left");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Session, GeneratorIsDeterministic) {
  TempDir a, b;
  kiosk::SyntheticSessionOptions options;
  options.seconds = 10;
  kiosk::write_synthetic_session(a / "s", options);
  kiosk::write_synthetic_session(b / "s", options);
  for (const char* f : {"mic_left.wav", "mic_right.wav", "expected.json"})
    EXPECT_EQ(read_text(a / "s" / f), read_text(b / "s" / f)) << f;
  EXPECT_EQ(load_session(a / "s").cameras[0].frame_count, 100);
}

TEST(Session, MissingVideoNamesTheFile) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  std::filesystem::remove(s / "camera_front.mp4");
  const std::string error = load_error(s);
  EXPECT_NE(error.find("camera_front.mp4: camera 'front' video not found"), std::string::npos) << error;
}

TEST(Session, MissingSessionJsonIsNamed) {
  TempDir dir;
  const std::string error = load_error(dir.path());
  EXPECT_NE(error.find("session.json: session description not found"), std::string::npos) << error;
}

TEST(Session, TruncatedMp4IsRefused) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  std::filesystem::resize_file(s / "camera_front.mp4", std::filesystem::file_size(s / "camera_front.mp4") / 2);
  const std::string error = load_error(s);
  EXPECT_NE(error.find("camera_front.mp4: camera 'front'"), std::string::npos) << error;
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(Session, TruncatedAviReportsHowManyFramesSurvive) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  {
    // MJPG in AVI keeps its frame count in the header, so a cut file still opens.
    cv::VideoWriter w((s / "camera_front.avi").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      cv::Size(320, 240));
    ASSERT_TRUE(w.isOpened());
    cv::RNG rng(1);
    for (int i = 0; i < 240; ++i) {
      cv::Mat m(240, 320, CV_8UC3);
      rng.fill(m, cv::RNG::UNIFORM, 0, 255);
      w.write(m);
    }
  }
  std::filesystem::resize_file(s / "camera_front.avi", std::filesystem::file_size(s / "camera_front.avi") / 2);
  std::string json = read_text(s / "session.json");
  json.replace(json.find("camera_front.mp4"), 16, "camera_front.avi");
  write_text(s / "session.json", json);
  const std::string error = load_error(s);
  EXPECT_NE(error.find("camera_front.avi: camera 'front'"), std::string::npos) << error;
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(Session, GarbageInsteadOfVideo) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  write_text(s / "camera_front.mp4", "this is not a video");
  const std::string error = load_error(s);
  EXPECT_NE(error.find("camera_front.mp4: camera 'front': not a video OpenCV can open"), std::string::npos) << error;
}

TEST(Session, WrongSampleRateInTheFile) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  write_wav(s / "mic_left.wav", 44100, 1, 44100);
  const std::string error = load_error(s);
  EXPECT_NE(error.find("mic_left.wav: microphone 'left': sample rate is 44100 Hz; recordings must be 16000 Hz"),
            std::string::npos)
      << error;
}

TEST(Session, WrongSampleRateDeclared) {
  std::string text = kMinimal;
  text.replace(text.find("16000"), 5, "48000");
  const std::string error = parse_error(text);
  EXPECT_NE(error.find("/x/session.json:6: microphones[0].sample_rate: is 48000 Hz"), std::string::npos) << error;
}

TEST(Session, StereoAndTruncatedWavs) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  write_wav(s / "mic_left.wav", 16000, 2, 16000);
  std::filesystem::resize_file(s / "mic_right.wav", 1000);
  const std::string error = load_error(s);
  EXPECT_NE(error.find("mic_left.wav: microphone 'left': has 2 channels"), std::string::npos) << error;
  EXPECT_NE(error.find("mic_right.wav: microphone 'right': truncated"), std::string::npos) << error;
}

TEST(Session, BadJsonGivesLineAndColumn) {
  const std::string error = parse_error("{\n  \"format\": \"dubravka-session\",\n  \"version\": 1,,\n}");
  EXPECT_NE(error.find("/x/session.json:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("invalid JSON"), std::string::npos) << error;
}

TEST(Session, EveryProblemIsListedWithItsLine) {
  const std::string text = R"({
  "format": "something-else",
  "version": 3,
  "start_time": "yesterday",
  "cameras": [
    {"id": "front", "file": "c.mp4", "fps": 0, "width": 320, "height": 240,
     "areas": {"left": [0, 0, 400, 240]}}
  ],
  "microphones": [
    {"id": "m", "file": "m.wav", "sample_rate": 16000, "area": "middle"},
    {"id": "m", "file": "m2.wav", "sample_rate": 16000}
  ]
})";
  const std::string error = parse_error(text);
  for (const char* expected :
       {"session.json:2: format: is 'something-else'", "session.json:3: version: version 3 is not supported",
        "session.json:4: start_time: 'yesterday' is not an ISO 8601", "session.json:6: cameras[0].fps: must lie in (0, 240]",
        "session.json:7: cameras[0].areas.left: lies outside the 320x240 frame", "session.json:11: microphones[1].id: 'm' is used twice",
        "session.json:11: microphones[1].area: missing (required)",
        "session.json:10: microphones[0].area: 'middle' is not an area of any camera"})
    EXPECT_NE(error.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << error;
}

TEST(Session, WrongKindsAreNamed) {
  std::string text = kMinimal;
  text.replace(text.find("\"left.wav\""), 10, "42");
  const std::string error = parse_error(text);
  EXPECT_NE(error.find("microphones[0].file: must be a string, not number"), std::string::npos) << error;
  EXPECT_NE(parse_error("[1,2]").find("must hold a JSON object"), std::string::npos);
  EXPECT_NE(parse_error(R"({"format":"dubravka-session","version":1,"start_time":"2026-12-13T10:00:00Z"})")
                .find("needs at least one camera or microphone"),
            std::string::npos);
}

TEST(Session, ResolutionMismatch) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  std::string json = read_text(s / "session.json");
  json.replace(json.find("\"width\": 320"), 12, "\"width\": 640");
  write_text(s / "session.json", json);
  const std::string error = load_error(s);
  EXPECT_NE(error.find("video is 320x240, session.json says 640x240"), std::string::npos) << error;
}

TEST(Session, BadExpectations) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  write_text(s / "expected.json", "{\n \"version\": 1,\n \"situations\": [\n  {\"what\": \"arrival\", \"from_s\": 5, \"to_s\": 2}\n ]\n}");
  std::string error = load_error(s);
  EXPECT_NE(error.find("expected.json:4: situations[0]: the window [from_s, to_s] must satisfy"), std::string::npos) << error;
  write_text(s / "expected.json", "{\"version\": 1, \"actions\": [{\"from_s\": 1, \"to_s\": 2}]}");
  error = load_error(s);
  EXPECT_NE(error.find("actions[0].what: missing (required)"), std::string::npos) << error;
  std::filesystem::remove(s / "expected.json");
  error = load_error(s);
  EXPECT_NE(error.find("expected.json: expectations file not found"), std::string::npos) << error;
}

TEST(Session, TimestampsFileGivesFrameTimes) {
  TempDir dir;
  const auto s = copy_bundled(dir);
  std::string times;
  for (int i = 0; i < 240; ++i) times += std::to_string(i * 0.1 + (i % 2 ? 0.01 : 0.0)) + "\n";
  write_text(s / "front.ts", times);
  std::string json = read_text(s / "session.json");
  json.replace(json.find("\"id\": \"front\""), 13, "\"id\": \"front\", \"timestamps\": \"front.ts\"");
  write_text(s / "session.json", json);
  Session session = load_session(s);
  EXPECT_EQ(session.cameras[0].frame_time(1), from_seconds(0.11));
  write_text(s / "front.ts", "0\n0.2\n0.1\n");
  const std::string error = load_error(s);
  EXPECT_NE(error.find("front.ts:3:1: times must not decrease"), std::string::npos) << error;
}

TEST(Session, DescriptionRoundTripsThroughJson) {
  Session s = load_session(bundled_session());
  Session again = parse_session(session_to_json(s).dump(2), s.file);
  EXPECT_EQ(again.cameras[0].file, s.cameras[0].file);
  EXPECT_EQ(again.cameras[0].areas[1].rect, s.cameras[0].areas[1].rect);
  EXPECT_EQ(again.microphones[1].area, "right");
  EXPECT_EQ(again.start, s.start);
  EXPECT_EQ(again.duration, s.duration);
}
