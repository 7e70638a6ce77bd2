// `dubravka play` (issue 6, the BML player): the thesis's speech + gesture + nod example end to end,
// headless into an mp4 with the speech beside it, and in a window under xvfb-run with scripted clicks;
// bad and missing BML files give clear errors. Also the strip's hit testing.
#include <cstdio>
#include <fstream>
#include <cmath>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/render/image_compare.hpp"
#include "dubravka/render/timeline_strip.hpp"
#include "cli_support.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

using dubravka::test::run_command;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
std::string play() { return std::string(DUBRAVKA_DUBRAVKA_EXE) + " play "; }
std::filesystem::path thesis_bml() { return test::data_dir() / "thesis_trust_me.xml"; }

// What the player says it realized: "realized FILE: N behaviours, F frames (D s), S s of speech" and one
// "  TYPE BLOCK:ID START .. END s" line per behaviour.
struct Summary {
  int frames = -1;
  double duration = 0, speech = 0;
  std::map<std::string, std::pair<double, double>> spans;  // "gesture bml2:g1" -> (start, end)
  std::set<std::string> types;
};

Summary summary(const std::string& out) {
  Summary s;
  std::smatch m;
  if (std::regex_search(out, m, std::regex(R"(realized .*: \d+ behaviours, (\d+) frames \(([0-9.e+-]+) s\), ([0-9.e+-]+) s of speech)"))) {
    s.frames = std::stoi(m[1]);
    s.duration = std::stod(m[2]);
    s.speech = std::stod(m[3]);
  }
  std::regex span(R"(\n  (\w+) (\S+) ([0-9.e+-]+) \.\. ([0-9.e+-]+) s)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), span); it != std::sregex_iterator(); ++it) {
    s.spans[(*it)[1].str() + " " + (*it)[2].str()] = {std::stod((*it)[3]), std::stod((*it)[4])};
    s.types.insert((*it)[1].str());
  }
  return s;
}

std::vector<cv::Mat> read_video(const std::filesystem::path& file) {
  std::vector<cv::Mat> frames;
  cv::VideoCapture video(file.string());
  cv::Mat f;
  while (video.read(f)) frames.push_back(f.clone());
  return frames;
}

double rms(const std::vector<std::int16_t>& s, std::size_t from, std::size_t to) {
  double sum = 0;
  to = std::min(to, s.size());
  for (std::size_t i = from; i < to; ++i) sum += double(s[i]) * s[i];
  return to > from ? std::sqrt(sum / double(to - from)) : 0.0;
}

TEST(Play, ThesisExampleHeadlessIntoMp4WithSpeech) {
  std::filesystem::create_directories(test::out_dir());
  auto video = test::out_dir() / "play_trust_me.mp4";
  auto wav = test::out_dir() / "play_trust_me.wav";
  std::filesystem::remove(video);
  std::filesystem::remove(wav);
  auto r = run_command(play() + q(thesis_bml()) + " --headless --out " + q(video) + " --size 320x240 --fps 10 --framing upper --no-mux");
  ASSERT_EQ(r.status, 0) << r.output;
  Summary s = summary(r.output);
  ASSERT_GT(s.frames, 10) << r.output;
  EXPECT_TRUE(s.types.count("speech") && s.types.count("gesture") && s.types.count("head")) << r.output;
  // The video holds every frame and lasts as long as the speech (plus the settling tail).
  EXPECT_EQ(s.frames, int(std::lround(s.duration * 10)) + 1);
  EXPECT_GE(s.duration, s.speech);
  std::vector<cv::Mat> frames = read_video(video);
  ASSERT_EQ(int(frames.size()), s.frames);
  EXPECT_EQ(frames.front().size(), cv::Size(320, 240));

  // The wav beside it is speech: as long as the summary says, and loud while the speech behaviour runs.
  std::string error;
  auto audio = realizer::speech::read_wav(wav, &error);
  ASSERT_TRUE(audio) << error;
  EXPECT_NEAR(audio->duration(), s.speech, 0.05);
  ASSERT_TRUE(s.spans.count("speech bml2:s1")) << r.output;
  auto [speech_start, speech_end] = s.spans["speech bml2:s1"];
  std::size_t rate = std::size_t(audio->sample_rate);
  EXPECT_GT(rms(audio->samples, std::size_t(speech_start * double(rate)), std::size_t(speech_end * double(rate))), 300.0);

  // Mid-gesture the picture is not the first frame's (the beat moves the arm, the nod the head).
  ASSERT_TRUE(s.spans.count("gesture bml2:g1")) << r.output;
  auto [g_start, g_end] = s.spans["gesture bml2:g1"];
  int mid = std::clamp(int(std::lround((g_start + g_end) / 2 * 10)), 0, s.frames - 1);
  test::save("play_trust_me_first", frames.front());
  test::save("play_trust_me_mid_gesture", frames[std::size_t(mid)]);
  EXPECT_GT(mean_abs_diff(frames[std::size_t(mid)], frames.front()), 0.3) << "frame " << mid;
}

TEST(Play, HeadlessTimelineStripShowsAMovingPlayhead) {
  auto video = test::out_dir() / "play_timeline.mp4";
  auto r = run_command(play() + q(thesis_bml()) + " --headless --timeline --out " + q(video) + " --size 480x320 --fps 5 --no-mux");
  ASSERT_EQ(r.status, 0) << r.output;
  Summary s = summary(r.output);
  std::vector<cv::Mat> frames = read_video(video);
  ASSERT_EQ(int(frames.size()), s.frames);
  ASSERT_GE(frames.size(), 3u);
  TimelineStrip strip(480, 320, int(s.types.size()));
  cv::Rect region(0, int(std::ceil(strip.top())), 480, 320 - int(std::ceil(strip.top())));
  test::save("play_timeline_last", frames.back());
  // The strip darkens the bottom of the frame, and the playhead moves along it.
  cv::Scalar strip_mean = cv::mean(frames.front()(region));
  EXPECT_LT(strip_mean[0] + strip_mean[1] + strip_mean[2], 3 * 90.0);
  EXPECT_GT(mean_abs_diff(frames.front()(region), frames.back()(region)), 0.2);
  // The play button's face has the button grey (B, G, R about 84, 71, 64) away from its glyph.
  glm::vec4 b = strip.button(StripControl::Play);
  cv::Vec3b px = frames.front().at<cv::Vec3b>(int(b.y + 3), int(b.x + 3));
  EXPECT_NEAR(px[0], 84, 20);
  EXPECT_NEAR(px[2], 64, 20);
}

TEST(Play, WindowUnderXvfbWithScriptedClicks) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  auto shot = test::out_dir() / "play_window.png";
  std::filesystem::remove(shot);
  // Clicks by frame count (a loaded machine may draw a frame a second): pause, play on, stop, quit. A long
  // tail keeps the end out of reach, so the resumed position must be the paused one.
  auto r = run_command("xvfb-run -a -s '-screen 0 640x480x24' " + play() + q(thesis_bml()) +
                    " --size 480x320 --tail 30 --quit-after 120 --actions '#2:click-pause,#4:click-play,#6:click-stop,#7:quit'"
                    " --screenshot " + q(shot));
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch paused;
  ASSERT_TRUE(std::regex_search(r.output, paused, std::regex(R"(pause: paused at ([0-9.]+) s)"))) << r.output;
  EXPECT_GT(std::stod(paused[1]), 0.0) << r.output;
  EXPECT_NE(r.output.find("play: playing at " + paused[1].str() + " s"), std::string::npos) << "resumed elsewhere: " << r.output;
  EXPECT_NE(r.output.find("stop: stopped at 0.00 s"), std::string::npos) << r.output;
  // In a window the default quality (auto) is fast on a software rasteriser, full on a GPU.
  std::smatch drawing;
  ASSERT_TRUE(std::regex_search(r.output, drawing, std::regex(R"(drawing at (\w+) quality on (.*))"))) << r.output;
  EXPECT_EQ(drawing[1].str(), drawing[2].str().find("llvmpipe") != std::string::npos ? "fast" : "full") << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(closed after [0-9.]+ s: (\d+) frames drawn .*position ([0-9.]+) s, (\w+))"))) << r.output;
  EXPECT_GE(std::stoi(m[1]), 7);
  EXPECT_EQ(m[3].str(), "stopped");
  cv::Mat image = cv::imread(shot.string());
  ASSERT_FALSE(image.empty()) << r.output;
  EXPECT_EQ(image.size(), cv::Size(480, 320));
  Summary s = summary(r.output);
  TimelineStrip strip(480, 320, int(s.types.size()));
  glm::vec4 b = strip.button(StripControl::Stop);
  cv::Vec3b px = image.at<cv::Vec3b>(int(b.y + 3), int(b.x + 3));
  EXPECT_NEAR(px[0], 84, 20);
  EXPECT_NEAR(px[2], 64, 20);
}

TEST(Play, WindowQuitsAfterTheGivenSeconds) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  auto r = run_command("xvfb-run -a -s '-screen 0 640x480x24' " + play() + q(thesis_bml()) + " --size 320x240 --quit-after 1");
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(closed after ([0-9.]+) s: (\d+) frames drawn)"))) << r.output;
  EXPECT_GE(std::stod(m[1]), 1.0);
  EXPECT_GE(std::stoi(m[2]), 1);
}

TEST(Play, HeadlessMp4CarriesTheSpeechAsItsSoundTrack) {
  if (std::system("command -v ffprobe >/dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  auto video = test::out_dir() / "play_with_sound.mp4";
  std::filesystem::create_directories(test::out_dir());
  std::filesystem::remove(video);
  auto r = run_command(play() + q(thesis_bml()) + " --headless --out " + q(video) + " --size 160x120 --fps 5 --quality fast");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("muxed the speech into"), std::string::npos) << r.output;
  auto probe = run_command("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " + q(video));
  EXPECT_NE(probe.output.find("video"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("audio"), std::string::npos) << probe.output;
  EXPECT_EQ(read_video(video).size(), std::size_t(summary(r.output).frames));  // the pictures are all still there
}

TEST(Play, BadAndMissingBmlFilesAreClearErrors) {
  auto bad = test::out_dir() / "play_bad.xml";
  std::filesystem::create_directories(test::out_dir());
  std::ofstream(bad) << "<bml id=\"b1\"><speech id=\"s1\"><text>unclosed";
  auto r = run_command(play() + q(bad) + " --headless --out " + q(test::out_dir() / "play_bad.mp4"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not well-formed"), std::string::npos) << r.output;

  auto empty = test::out_dir() / "play_empty.xml";
  std::ofstream(empty) << "<act><note/></act>";
  r = run_command(play() + q(empty) + " --headless --out " + q(test::out_dir() / "play_empty.mp4"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no BML block"), std::string::npos) << r.output;

  auto missing = test::out_dir() / "no_such_file.xml";
  r = run_command(play() + q(missing));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(missing.string() + ": cannot read"), std::string::npos) << r.output;

  r = run_command(play() + q(thesis_bml()) + " --headless");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST(TimelineStrip, HitTestsButtonsAndSeeks) {
  TimelineStrip strip(1280, 720, 3);
  EXPECT_GT(strip.top(), 500.0f);
  for (StripControl c : {StripControl::Play, StripControl::Pause, StripControl::Stop, StripControl::Replay}) {
    glm::vec4 b = strip.button(c);
    EXPECT_EQ(strip.hit(b.x + b.z / 2, b.y + b.w / 2, 10.0), c);
  }
  double t = -1;
  float x = strip.x_of(2.5, 10.0);
  EXPECT_EQ(strip.hit(x, 715, 10.0, &t), StripControl::Seek);
  EXPECT_NEAR(t, 2.5, 0.01);
  EXPECT_EQ(strip.hit(640, 100, 10.0), StripControl::None);
}

}  // namespace
}  // namespace dubravka::render
