#include "view_encoder.hpp"

#include <cstdlib>
#include <stdexcept>

namespace dubravka::kiosk {
ViewEncoder::ViewEncoder(const std::filesystem::path& path, double fps, cv::Size size, const std::string& preset)
    : path_(path), size_(size) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::string ext = path.extension().string();
  if (ext != ".mp4" || std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    fallback_ = std::make_unique<render::FrameWriter>(path, fps, size);
    return;
  }
  // cpu-independent: x264's SIMD macroblock-tree code (AVX-512 at least) reads memory it never wrote, so
  // without it the bitstream depends on what the heap held, which differs between runs when threads allocate
  // in another order (a loaded machine). x264's canonical code depends on the frames only.
  const std::string command = "ffmpeg -y -nostdin -loglevel error -f rawvideo -pix_fmt bgr24 -s " +
                              std::to_string(size.width) + "x" + std::to_string(size.height) + " -r " + std::to_string(fps) +
                              " -i - -c:v libx264 -preset " + preset + " -crf 23 -x264-params cpu-independent=1" +
                              " -pix_fmt yuv420p -movflags +faststart " + render::shell_quoted(path);
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_) throw std::runtime_error("cannot start ffmpeg to write " + path.string());
}

ViewEncoder::~ViewEncoder() {
  try {
    close();
  } catch (const std::exception&) {
    // close() reported it when called; a destructor only cleans up
  }
}

void ViewEncoder::write(const cv::Mat& bgr) {
  if (fallback_) return fallback_->write(bgr);
  if (!pipe_) throw std::runtime_error(path_.string() + ": the encoder is closed");
  if (bgr.size() != size_ || bgr.type() != CV_8UC3) throw std::runtime_error("frame size differs from the video's");
  const cv::Mat frame = bgr.isContinuous() ? bgr : bgr.clone();
  if (std::fwrite(frame.data, 1, frame.total() * 3, pipe_) != frame.total() * 3)
    throw std::runtime_error("ffmpeg stopped taking frames for " + path_.string());
}

void ViewEncoder::close() {
  if (fallback_) return fallback_->close();
  if (!pipe_) return;
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) throw std::runtime_error("ffmpeg could not write " + path_.string());
}

std::string ViewEncoder::describe() const {
  return fallback_ ? fallback_->describe() : "video " + path_.string() + " (H.264, ffmpeg)";
}

}  // namespace dubravka::kiosk
