#pragma once
// Camera sources behind one interface (issue 7): V4L2 (libv4l2), libcamera, OpenCV VideoCapture for
// files and other devices, and the recorded-session reader. Each delivers BGR frames stamped with the
// time they were captured. The CameraRunner publishes them on the bus as input.camera.frame, and
// reports a source that fails, stalls or turns black as input.source.status, retrying with backoff on
// the Clock while the rest of the system goes on.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core/mat.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::perception {

struct CapturedFrame {
  cv::Mat image;           // BGR, 8 bit
  TimePoint time;          // when it was captured
  std::int64_t index = 0;  // frame number from 0 since the source was first opened
};

enum class ReadStatus {
  Frame,   // `frame` holds a new image
  End,     // a file or recording has no more frames (normal end)
  Failed,  // the source broke (device gone, stalled, file cut short): close and open again
};

struct ReadResult {
  ReadStatus status = ReadStatus::Frame;
  std::string detail;  // why, for End and Failed
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The camera id; its frames go on the bus from source "camera.<id>".
  virtual const std::string& id() const = 0;
  // What it is, for messages: "v4l2 /dev/video0", "file camera.mp4", ...
  virtual std::string describe() const = 0;
  // Opens (or opens again) the source. On failure returns false and says why in `error`.
  virtual bool open(std::string& error) = 0;
  // Waits for the next frame (at most the source's stall timeout).
  virtual ReadResult read(CapturedFrame& frame) = 0;
  virtual void close() = 0;
  // A live device is retried when it fails; a file or recording ends.
  virtual bool live() const = 0;
};

struct DeviceOptions {
  int width = 640;
  int height = 480;
  double fps = 30;
  Duration stall_timeout = std::chrono::seconds(2);  // no frame for this long: the camera stalled
};

// A V4L2 device through libv4l2 (which converts any pixel format the camera offers to BGR24).
std::unique_ptr<FrameSource> make_v4l2_source(std::string id, std::filesystem::path device, Clock& clock,
                                              DeviceOptions options = {});
// A libcamera camera: `camera_id` empty takes the first one libcamera lists.
std::unique_ptr<FrameSource> make_libcamera_source(std::string id, std::string camera_id, Clock& clock,
                                                   DeviceOptions options = {});

struct FileOptions {
  TimePoint start{};          // the time of frame 0 (frame i is at start + i / fps)
  double fps = 0;             // 0: the container's rate (25 when it does not say)
  bool loop = false;          // start again at the end (demos, soak tests)
  // A file standing in for a live camera: frame i is delivered when `pace` reaches the time of the
  // first open + i / fps (read() sleeps on it) and is stamped with that time; `start` is then unused.
  Clock* pace = nullptr;
};
// A video file through OpenCV's VideoCapture (FFMPEG backend). Frames are stamped from their index.
std::unique_ptr<FrameSource> make_file_source(std::string id, std::filesystem::path file, FileOptions options = {});
// Any other device or stream OpenCV opens (an index "0" or a URL); frames are stamped by `clock`.
std::unique_ptr<FrameSource> make_capture_device_source(std::string id, std::string target, Clock& clock,
                                                        DeviceOptions options = {});
// One camera of a recorded session, through the foundation's SessionReader: frames carry the
// recording's capture times and `clock` is moved to each (as in a replay).
std::unique_ptr<FrameSource> make_session_source(const Session& session, std::string camera_id, VirtualClock& clock);

// "v4l2:/dev/video0", "libcamera:" or "libcamera:<id>", "device:0" or "device:<url>", "file:<path>",
// or a plain path (a /dev/video* node is V4L2, anything else a file). "device:<video file>" is that
// file as a live camera (paced on `clock` at its own frame rate) and "loop:<video file>" the same,
// starting again at its end. Throws std::invalid_argument.
std::unique_ptr<FrameSource> make_source(const std::string& spec, std::string id, Clock& clock,
                                         DeviceOptions device = {}, FileOptions file = {});

// The video file a spec names when it is one ("file:", "loop:", "device:<file>", a plain path that is
// not a /dev/video node); empty for devices.
std::filesystem::path video_file_of(const std::string& spec);
// The size of a video file's frames (from its first frame); nullopt when it cannot be read.
std::optional<std::pair<int, int>> video_file_size(const std::filesystem::path& file);

// A frame that carries no picture (lens covered, lights off, no signal): mean brightness under `level`.
bool is_black_frame(const cv::Mat& bgr, double level = 10.0);

struct CameraRunnerOptions {
  Duration retry_initial = std::chrono::seconds(1);  // first wait after a failure
  Duration retry_max = std::chrono::seconds(30);     // the wait doubles up to this
  int max_attempts = 0;                              // 0: retry live sources for ever
  bool retry_files = false;                          // a file that fails to open is retried too
  double black_level = 10.0;                         // see is_black_frame
  int black_frames_to_report = 3;                    // consecutive black frames before it is reported
  // Replays and files: move this virtual clock to each frame's capture time before publishing.
  VirtualClock* follow = nullptr;
};

struct CameraRunnerStats {
  std::int64_t frames = 0;
  std::int64_t black_frames = 0;
  int open_failures = 0;
  int failures = 0;    // a source that was running broke
  int recoveries = 0;  // it came back
  Duration decode{};   // time spent in read() (steady clock, for benchmarks)
};

// Drives one source: opens it, publishes every frame, reports and retries failures. run() blocks
// until the source ends (files), stop() is called, or the attempts are used up; start() runs it on its
// own thread.
class CameraRunner {
 public:
  CameraRunner(std::unique_ptr<FrameSource> source, Bus& bus, Clock& clock, CameraRunnerOptions options = {});
  ~CameraRunner();
  CameraRunner(const CameraRunner&) = delete;
  CameraRunner& operator=(const CameraRunner&) = delete;

  void run();
  void start();
  // Ends run() at the next frame or retry (interrupts no clock: a sleeping retry wakes at its time, or
  // at once when the clock is interrupted).
  void stop();
  void join();
  CameraRunnerStats stats() const;
  const FrameSource& source() const { return *source_; }

 private:
  void publish_status(SourceStatus::State state, const std::string& detail);
  bool wait_retry(int attempt);

  std::unique_ptr<FrameSource> source_;
  Bus& bus_;
  Clock& clock_;
  CameraRunnerOptions options_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex stats_mutex_;
  CameraRunnerStats stats_;
};

}  // namespace dubravka::perception
