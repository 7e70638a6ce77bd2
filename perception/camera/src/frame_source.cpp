// Choosing a source from a command-line spec, and the black-frame test.
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {

std::unique_ptr<FrameSource> make_source(const std::string& spec, std::string id, Clock& clock, DeviceOptions device,
                                         FileOptions file) {
  auto rest = [&](std::string_view prefix) { return spec.substr(prefix.size()); };
  if (spec.empty()) throw std::invalid_argument("empty camera source");
  if (spec.starts_with("v4l2:")) return make_v4l2_source(std::move(id), rest("v4l2:"), clock, device);
  if (spec.starts_with("libcamera:")) return make_libcamera_source(std::move(id), rest("libcamera:"), clock, device);
  if (spec == "libcamera") return make_libcamera_source(std::move(id), "", clock, device);
  // A video file named as a device or a loop: delivered like a camera, at its own rate.
  auto as_camera = [&](std::string_view prefix, bool loop) {
    FileOptions paced = file;
    paced.pace = &clock;
    paced.loop = loop;
    return make_file_source(std::move(id), rest(prefix), paced);
  };
  if (spec.starts_with("loop:")) return as_camera("loop:", true);
  if (spec.starts_with("device:")) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(rest("device:"), ec)) return as_camera("device:", false);
    return make_capture_device_source(std::move(id), rest("device:"), clock, device);
  }
  if (spec.starts_with("file:")) return make_file_source(std::move(id), rest("file:"), file);
  if (spec.starts_with("/dev/video")) return make_v4l2_source(std::move(id), spec, clock, device);
  return make_file_source(std::move(id), spec, file);
}

std::filesystem::path video_file_of(const std::string& spec) {
  for (std::string_view prefix : {"file:", "loop:"})
    if (spec.starts_with(prefix)) return spec.substr(prefix.size());
  if (spec.starts_with("device:")) {
    std::error_code ec;
    const std::filesystem::path p = spec.substr(7);
    return std::filesystem::is_regular_file(p, ec) ? p : std::filesystem::path();
  }
  if (spec.empty() || spec.starts_with("v4l2:") || spec.starts_with("libcamera") || spec.starts_with("/dev/video")) return {};
  return spec;
}

std::optional<std::pair<int, int>> video_file_size(const std::filesystem::path& file) {
  cv::VideoCapture video;
  cv::Mat first;
  if (!video.open(file.string(), cv::CAP_FFMPEG) || !video.read(first) || first.empty()) return std::nullopt;
  return std::make_pair(first.cols, first.rows);
}

bool is_black_frame(const cv::Mat& bgr, double level) {
  if (bgr.empty()) return true;
  // A coarse look is enough: every 8th pixel of every 8th row.
  double sum = 0;
  std::int64_t n = 0;
  const int channels = bgr.channels();
  for (int y = 0; y < bgr.rows; y += 8) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; x += 8)
      for (int c = 0; c < channels; ++c) sum += row[x * channels + c];
    n += (bgr.cols + 7) / 8 * channels;
  }
  return n == 0 || sum / static_cast<double>(n) < level;
}

}  // namespace dubravka::perception
