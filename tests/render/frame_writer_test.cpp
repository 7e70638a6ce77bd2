#include <gtest/gtest.h>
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
