// Dubravka seen and heard (issue 17 item 1): `replay --out` draws the bundled session into an mp4 whose
// sound track is her voice, at the session's times; two replays give the same pictures; `replay
// --window` draws her in a window (under xvfb-run).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_support.hpp"

namespace dubravka {
namespace {

using test::run_command;

const std::filesystem::path kSession = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions" / "synthetic_two_visitors";

std::filesystem::path out_dir() {
  auto dir = std::filesystem::temp_directory_path() / "dubravka_view_test";
  std::filesystem::create_directories(dir);
  return dir;
}
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
bool have(const char* program) { return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0; }

std::vector<cv::Mat> read_video(const std::filesystem::path& file) {
  std::vector<cv::Mat> frames;
  cv::VideoCapture video(file.string());
  cv::Mat f;
  while (video.read(f)) frames.push_back(f.clone());
  return frames;
}

std::vector<std::int16_t> read_samples(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::int16_t> samples(bytes.size() / 2);
  std::memcpy(samples.data(), bytes.data(), samples.size() * 2);
  return samples;
}

double rms(const std::vector<std::int16_t>& s, double from_s, double to_s, int rate) {
  const std::size_t from = std::size_t(std::max(0.0, from_s) * rate), to = std::min(s.size(), std::size_t(to_s * rate));
  double sum = 0;
  for (std::size_t i = from; i < to; ++i) sum += double(s[i]) * s[i];
  return to > from ? std::sqrt(sum / double(to - from)) : 0.0;
}

// The utterance start times of the transcript ("  [12.3 s] to left: ...").
std::vector<double> utterance_times(const std::string& out) {
  std::vector<double> times;
  std::regex line(R"(\n  \[([0-9.]+) s\] to \w+: \S)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1]));
  return times;
}

// Share of pixels in the frame's middle third that differ clearly from the same frame blurred over a wide
// window: the character's edges and detail (the backdrop there is soft and plain at this size).
double detail_in_middle(const cv::Mat& frame) {
  cv::Mat grey, blurred, diff;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect middle(frame.cols / 3, frame.rows / 4, frame.cols / 3, frame.rows / 2);
  cv::GaussianBlur(grey, blurred, cv::Size(0, 0), 6);
  cv::absdiff(grey(middle), blurred(middle), diff);
  return double(cv::countNonZero(diff > 12)) / double(middle.area());
}

TEST(View, ReplayOutIsAVideoWithHerVoice) {
  if (!have("ffmpeg") || !have("ffprobe")) GTEST_SKIP() << "no ffmpeg";
  const auto video = out_dir() / "replay.mp4";
  std::filesystem::remove(video);
  auto r = run_command(std::string(DUBRAVKA_DUBRAVKA_EXE) + " replay " + q(kSession) + " --out " + q(video) +
                  " --size 320x180 --fps 10 --inset --transcript");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("with her voice"), std::string::npos) << r.output;

  // One video and one audio stream.
  auto probe = run_command("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " + q(video));
  EXPECT_NE(probe.output.find("video"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("audio"), std::string::npos) << probe.output;

  // Frame k at session time k / fps: the 24 s session is 241 frames at 10 frames/s.
  const std::vector<cv::Mat> frames = read_video(video);
  ASSERT_EQ(frames.size(), 241u);
  EXPECT_EQ(frames.front().size(), cv::Size(320, 180));
  for (std::size_t k : {std::size_t(0), std::size_t(120), std::size_t(240)})
    EXPECT_GT(detail_in_middle(frames[k]), 0.02) << "frame " << k << ": no character in the middle";

  // The sound track, decoded: loud in the second after each line starts, as the transcript times it.
  const auto raw = out_dir() / "replay_track.s16";
  ASSERT_EQ(run_command("ffmpeg -y -v error -i " + q(video) + " -vn -ac 1 -ar 16000 -f s16le " + q(raw)).status, 0);
  const std::vector<std::int16_t> track = read_samples(raw);
  const int rate = 16000;
  EXPECT_NEAR(double(track.size()) / rate, 24.0, 0.3);
  const std::vector<double> said = utterance_times(r.output);
  ASSERT_FALSE(said.empty()) << r.output;
  // She speaks within a second of her first line's start, and not before it.
  EXPECT_GT(rms(track, said.front(), said.front() + 1.0, rate), 300.0) << "first line at " << said.front() << " s";
  EXPECT_LT(rms(track, 0, std::max(0.0, said.front() - 0.1), rate), 30.0);
  // The sound track is the voice written beside the video, at the same times: their loudness in 100 ms
  // steps agrees (a shift of a step or more would not).
  const auto beside = out_dir() / "replay_beside.s16";
  ASSERT_EQ(run_command("ffmpeg -y -v error -i " + q(out_dir() / "replay.wav") + " -ac 1 -ar 16000 -f s16le " + q(beside)).status, 0);
  const std::vector<std::int16_t> voice = read_samples(beside);
  int loud = 0, agree = 0;
  for (double t = 0; t + 0.1 < 24.0; t += 0.1) {
    const bool a = rms(track, t, t + 0.1, rate) > 300, b = rms(voice, t, t + 0.1, rate) > 300;
    loud += a;
    agree += a == b;
  }
  EXPECT_GT(loud, 50) << "less than 5 s of her voice in the track";
  EXPECT_GE(agree, 235) << "of 239 steps";
}

TEST(View, TwoReplaysDrawTheSamePictures) {
  std::vector<std::vector<cv::Mat>> runs;
  for (int i = 0; i < 2; ++i) {
    const auto video = out_dir() / ("same" + std::to_string(i) + ".mp4");
    auto r = run_command(std::string(DUBRAVKA_DUBRAVKA_EXE) + " replay " + q(kSession) + " --out " + q(video) +
                         " --size 160x90 --fps 5 --inset");
    ASSERT_EQ(r.status, 0) << r.output;
    runs.push_back(read_video(video));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  ASSERT_EQ(runs[0].size(), 121u);
  for (std::size_t k = 0; k < runs[0].size(); ++k)
    ASSERT_EQ(cv::norm(runs[0][k], runs[1][k], cv::NORM_INF), 0.0) << "frame " << k;
}

TEST(View, ReplayInAWindowUnderXvfb) {
  if (!have("xvfb-run")) GTEST_SKIP() << "no xvfb-run";
  const auto shot = out_dir() / "window.png";
  std::filesystem::remove(shot);
  auto r = run_command("xvfb-run -a -s '-screen 0 640x480x24' " + std::string(DUBRAVKA_DUBRAVKA_EXE) + " replay " +
                       q(kSession) + " --window --size 320x180 --speed 4 --screenshot " + q(shot));
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(window: (\d+) frames drawn)"))) << r.output;
  EXPECT_GT(std::stoi(m[1]), 10) << r.output;
  const cv::Mat image = cv::imread(shot.string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.size(), cv::Size(320, 180));
  EXPECT_GT(detail_in_middle(image), 0.02);
}

TEST(View, BadViewOptionsAreNamed) {
  auto r = run_command(std::string(DUBRAVKA_DUBRAVKA_EXE) + " replay " + q(kSession) + " --out " +
                       q(out_dir() / "bad.mp4") + " --size 12by7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("12by7"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dubravka
