#pragma once
// The view's video encoder: raw BGR frames piped into the ffmpeg program (H.264, x264's veryfast preset:
// a quarter of the CPU time of OpenCV's writer at 640x360, which matters on a machine drawing with
// llvmpipe), or render::FrameWriter when there is no ffmpeg. The same frames give the same file: x264
// runs with cpu-independent (view_encoder.cpp says why); OpenCV's writer cannot be told to, so the
// FrameWriter fallback does not promise that.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "dubravka/render/frame_writer.hpp"

namespace dubravka::kiosk {

class ViewEncoder {
 public:
  // Throws std::runtime_error naming the file when it cannot be written. `preset`: x264's speed preset
  // ("medium" is x264's own default, what OpenCV's writer uses).
  ViewEncoder(const std::filesystem::path& path, double fps, cv::Size size, const std::string& preset = "veryfast");
  ~ViewEncoder();
  ViewEncoder(const ViewEncoder&) = delete;
  ViewEncoder& operator=(const ViewEncoder&) = delete;
  void write(const cv::Mat& bgr);
  void close();  // throws when ffmpeg failed
  std::string describe() const;

 private:
  std::filesystem::path path_;
  cv::Size size_;
  FILE* pipe_ = nullptr;
  std::unique_ptr<render::FrameWriter> fallback_;
};

}  // namespace dubravka::kiosk
