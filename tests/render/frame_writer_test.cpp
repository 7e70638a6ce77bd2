#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <vector>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/render/frame_writer.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

cv::Mat frame(int i) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 100, 200 - 10 * i)); }

TEST(RenderFrameWriter, Mp4) {
  auto file = test::out_dir() / "writer_test.mp4";
  std::filesystem::remove(file);
  {
    FrameWriter w(file, 25, {64, 48});
    EXPECT_TRUE(w.is_video());
    for (int i = 0; i < 10; ++i) w.write(frame(i));
    EXPECT_EQ(w.frames(), 10);
  }
  cv::VideoCapture cap(file.string());
  ASSERT_TRUE(cap.isOpened());
  int n = 0;
  for (cv::Mat f; cap.read(f);) ++n;
  EXPECT_EQ(n, 10);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The same frames give the same bytes (x264 told to be CPU-independent), written twice in one process
// whose heap differs between the two writes.
TEST(RenderFrameWriter, TheSameFramesGiveTheSameFile) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg program: OpenCV's writer makes no such promise";
  std::vector<std::string> files;
  std::vector<std::unique_ptr<char[]>> clutter;
  for (int run = 0; run < 2; ++run) {
    auto file = test::out_dir() / ("writer_same_" + std::to_string(run) + ".mp4");
    {
      FrameWriter w(file, 25, {64, 48});
      EXPECT_EQ(w.describe(), "video " + file.string() + " (H.264, ffmpeg)");
      for (int i = 0; i < 12; ++i) w.write(frame(i));
    }
    files.push_back(slurp(file));
    clutter.emplace_back(new char[1 << 20]);
  }
  ASSERT_GT(files[0].size(), 100u);
  EXPECT_TRUE(files[0] == files[1]);
}

// ffmpeg dying (here: its output is a folder) is an error the caller sees, not a SIGPIPE ending the program.
TEST(RenderFrameWriter, AnEncoderThatDiesIsReportedNotFatal) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg program";
  auto folder = test::out_dir() / "writer_is_a_folder.mp4";
  std::filesystem::create_directories(folder);
  FrameWriter w(folder, 25, {64, 48});
  bool failed = false;
  try {
    for (int i = 0; i < 2000; ++i) w.write(frame(i % 20));
  } catch (const std::runtime_error& e) {
    failed = true;
    EXPECT_NE(std::string(e.what()).find("writer_is_a_folder.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(failed);
  EXPECT_THROW(w.close(), std::runtime_error);
}

TEST(RenderFrameWriter, PngFolderAndPattern) {
  auto dir = test::out_dir() / "writer_frames";
  std::filesystem::remove_all(dir);
  {
    FrameWriter w(dir, 25, {64, 48});
    for (int i = 0; i < 3; ++i) w.write(frame(i));
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_00002.png"));
  {
    FrameWriter w(dir / "f%03d.png", 25, {64, 48});
    w.write(frame(0));
    w.write(frame(1));
  }
  cv::Mat back = cv::imread((dir / "f001.png").string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), frame(1).at<cv::Vec3b>(0, 0));
  FrameWriter single(dir / "one.png", 25, {64, 48});
  single.write(frame(0));
  EXPECT_THROW(single.write(frame(1)), std::runtime_error);
  EXPECT_THROW(single.write(cv::Mat(10, 10, CV_8UC3)), std::runtime_error);
}

}  // namespace
}  // namespace dubravka::render
