// OpenCV VideoCapture sources: video files (stamped from the frame index) and other devices or URLs
// (stamped by the clock when the frame arrives).
#include <cmath>
#include <optional>
#include <system_error>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {
namespace {

class FileSource final : public FrameSource {
 public:
  FileSource(std::string id, std::filesystem::path file, FileOptions options)
      : id_(std::move(id)), file_(std::move(file)), options_(options) {}

  const std::string& id() const override { return id_; }
  std::string describe() const override {
    if (!options_.pace) return "video file " + file_.string();
    return "video file " + file_.string() + " as a camera" + (options_.loop ? " (looping)" : "");
  }
  bool live() const override { return false; }

  bool open(std::string& error) override {
    close();
    std::error_code ec;
    if (!std::filesystem::exists(file_, ec)) {
      error = "no such file: " + file_.string();
      return false;
    }
    if (std::filesystem::is_directory(file_, ec)) {
      error = file_.string() + " is a folder, not a video";
      return false;
    }
    if (std::filesystem::file_size(file_, ec) == 0) {
      error = file_.string() + " is empty";
      return false;
    }
    if (!video_.open(file_.string(), cv::CAP_FFMPEG)) {
      error = "cannot read " + file_.string() + " as a video (not a container and codec OpenCV's FFMPEG backend decodes, or corrupt)";
      return false;
    }
    fps_ = options_.fps > 0 ? options_.fps : video_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0 && fps_ < 1000)) fps_ = 25;
    const double count = video_.get(cv::CAP_PROP_FRAME_COUNT);
    expected_frames_ = count > 0 && count < 1e9 ? static_cast<std::int64_t>(count) : 0;
    // A file whose first frame does not decode is corrupt, whatever its header says.
    if (!video_.read(first_) || first_.empty()) {
      video_.release();
      error = "cannot decode any frame of " + file_.string() + " (corrupt or not a video)";
      return false;
    }
    position_ = 0;
    if (options_.pace && !paced_from_) paced_from_ = options_.pace->now();
    return true;
  }

  ReadResult read(CapturedFrame& frame) override {
    if (!video_.isOpened()) return {ReadStatus::Failed, "not open"};
    cv::Mat image;
    if (!first_.empty()) {
      image = std::move(first_);
      first_ = cv::Mat();
    } else if (!video_.read(image) || image.empty()) {
      // Fewer frames than the container announced (beyond a rounding slack): the file was cut short.
      if (expected_frames_ > 0 && position_ + 2 < expected_frames_) {
        const std::string detail = file_.string() + " ends after " + std::to_string(position_) + " of " +
                                   std::to_string(expected_frames_) + " frames (truncated or corrupt)";
        video_.release();
        return {ReadStatus::Failed, detail};
      }
      if (options_.loop && position_ > 0) {
        std::string error;
        const std::int64_t next = index_;
        if (!open(error)) return {ReadStatus::Failed, error};
        index_ = next;
        return read(frame);
      }
      return {ReadStatus::End, "end of " + file_.string() + " after " + std::to_string(position_) + " frames"};
    }
    if (image.type() != CV_8UC3) {
      cv::Mat converted;
      if (image.channels() == 1) cv::cvtColor(image, converted, cv::COLOR_GRAY2BGR);
      else if (image.channels() == 4) cv::cvtColor(image, converted, cv::COLOR_BGRA2BGR);
      else image.convertTo(converted, CV_8UC3);
      image = converted;
    }
    frame.image = std::move(image);
    frame.index = index_;
    if (options_.pace) {
      // Like a camera: the frame arrives at its time on the clock (the first open is frame 0).
      frame.time = *paced_from_ + from_seconds(static_cast<double>(index_) / fps_);
      if (!options_.pace->sleep_until(frame.time)) return {ReadStatus::End, "stopped"};
    } else {
      frame.time = options_.start + from_seconds(static_cast<double>(index_) / fps_);
    }
    ++index_;
    ++position_;
    return {ReadStatus::Frame, ""};
  }

  void close() override {
    video_.release();
    first_ = cv::Mat();
  }

 private:
  std::string id_;
  std::filesystem::path file_;
  FileOptions options_;
  cv::VideoCapture video_;
  cv::Mat first_;
  double fps_ = 25;
  std::int64_t expected_frames_ = 0;
  std::int64_t position_ = 0;  // frames read since the last open
  std::int64_t index_ = 0;     // frames served since construction
  std::optional<TimePoint> paced_from_;  // pace: the clock's time of frame 0
};

class CaptureDeviceSource final : public FrameSource {
 public:
  CaptureDeviceSource(std::string id, std::string target, Clock& clock, DeviceOptions options)
      : id_(std::move(id)), target_(std::move(target)), clock_(clock), options_(options) {}

  const std::string& id() const override { return id_; }
  std::string describe() const override { return "capture device " + target_; }
  bool live() const override { return true; }

  bool open(std::string& error) override {
    close();
    bool ok = false;
    char* end = nullptr;
    const long index = std::strtol(target_.c_str(), &end, 10);
    if (!target_.empty() && end && *end == '\0')
      ok = video_.open(static_cast<int>(index));
    else
      ok = video_.open(target_);
    if (!ok) {
      error = "cannot open capture device " + target_ + " (not connected, busy, or not supported by OpenCV)";
      return false;
    }
    video_.set(cv::CAP_PROP_FRAME_WIDTH, options_.width);
    video_.set(cv::CAP_PROP_FRAME_HEIGHT, options_.height);
    video_.set(cv::CAP_PROP_FPS, options_.fps);
    return true;
  }

  ReadResult read(CapturedFrame& frame) override {
    cv::Mat image;
    if (!video_.isOpened() || !video_.read(image) || image.empty())
      return {ReadStatus::Failed, "capture device " + target_ + " delivers no frames (disconnected?)"};
    frame.image = std::move(image);
    frame.time = clock_.now();
    frame.index = index_++;
    return {ReadStatus::Frame, ""};
  }

  void close() override { video_.release(); }

 private:
  std::string id_;
  std::string target_;
  Clock& clock_;
  DeviceOptions options_;
  cv::VideoCapture video_;
  std::int64_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> make_file_source(std::string id, std::filesystem::path file, FileOptions options) {
  return std::make_unique<FileSource>(std::move(id), std::move(file), options);
}

std::unique_ptr<FrameSource> make_capture_device_source(std::string id, std::string target, Clock& clock,
                                                        DeviceOptions options) {
  return std::make_unique<CaptureDeviceSource>(std::move(id), std::move(target), clock, options);
}

}  // namespace dubravka::perception
