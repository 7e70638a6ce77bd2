// A V4L2 camera through libv4l2: libv4l2 converts whatever the device offers (YUYV, MJPEG, ...) to
// BGR24. Memory-mapped streaming; select() with the stall timeout detects a camera that stops.
#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <time.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(std::string id, std::filesystem::path device, Clock& clock, DeviceOptions options)
      : id_(std::move(id)), device_(std::move(device)), clock_(clock), options_(options) {}
  ~V4l2Source() override { close(); }

  const std::string& id() const override { return id_; }
  std::string describe() const override { return "v4l2 " + device_.string(); }
  bool live() const override { return true; }

  bool open(std::string& error) override {
    close();
    struct stat st {};
    if (::stat(device_.c_str(), &st) != 0) {
      error = "no camera at " + device_.string() + " (" + errno_text(errno) + "): not connected?";
      return false;
    }
    if (!S_ISCHR(st.st_mode)) {
      error = device_.string() + " is not a device node";
      return false;
    }
    fd_ = v4l2_open(device_.c_str(), O_RDWR | O_NONBLOCK);
    if (fd_ < 0) {
      const int e = errno;
      error = (e == ENOTTY || e == EINVAL) ? device_.string() + " is not a V4L2 device (" + errno_text(e) + ")"
                                           : "cannot open " + device_.string() + ": " + errno_text(e);
      return false;
    }
    v4l2_capability cap{};
    if (xioctl(VIDIOC_QUERYCAP, &cap) != 0) {
      error = device_.string() + " is not a V4L2 device (" + errno_text(errno) + ")";
      close();
      return false;
    }
    const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
      error = device_.string() + " (" + reinterpret_cast<const char*>(cap.card) + ") cannot stream video capture";
      close();
      return false;
    }
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_BGR24;
    fmt.fmt.pix.field = V4L2_FIELD_ANY;
    if (xioctl(VIDIOC_S_FMT, &fmt) != 0 || fmt.fmt.pix.pixelformat != V4L2_PIX_FMT_BGR24) {
      error = device_.string() + ": cannot capture BGR24 at " + std::to_string(options_.width) + "x" +
              std::to_string(options_.height) + " (" + errno_text(errno) + ")";
      close();
      return false;
    }
    width_ = static_cast<int>(fmt.fmt.pix.width);
    height_ = static_cast<int>(fmt.fmt.pix.height);
    stride_ = fmt.fmt.pix.bytesperline ? fmt.fmt.pix.bytesperline : static_cast<std::uint32_t>(width_ * 3);
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(options_.fps * 1000);
    xioctl(VIDIOC_S_PARM, &parm);  // not every camera sets its rate; that is fine

    v4l2_requestbuffers req{};
    req.count = 4;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_REQBUFS, &req) != 0 || req.count < 2) {
      error = device_.string() + ": cannot get capture buffers (" + errno_text(errno) + ")";
      close();
      return false;
    }
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer buf{};
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      buf.index = i;
      if (xioctl(VIDIOC_QUERYBUF, &buf) != 0) {
        error = device_.string() + ": VIDIOC_QUERYBUF failed (" + errno_text(errno) + ")";
        close();
        return false;
      }
      void* p = v4l2_mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
      if (p == MAP_FAILED) {
        error = device_.string() + ": cannot map capture buffers (" + errno_text(errno) + ")";
        close();
        return false;
      }
      buffers_.push_back({p, buf.length});
      if (xioctl(VIDIOC_QBUF, &buf) != 0) {
        error = device_.string() + ": VIDIOC_QBUF failed (" + errno_text(errno) + ")";
        close();
        return false;
      }
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_STREAMON, &type) != 0) {
      error = device_.string() + ": cannot start streaming (" + errno_text(errno) + ")";
      close();
      return false;
    }
    streaming_ = true;
    return true;
  }

  ReadResult read(CapturedFrame& frame) override {
    if (fd_ < 0) return {ReadStatus::Failed, "not open"};
    for (;;) {
      fd_set fds;
      FD_ZERO(&fds);
      FD_SET(fd_, &fds);
      const auto us = std::chrono::duration_cast<std::chrono::microseconds>(options_.stall_timeout).count();
      timeval tv{static_cast<time_t>(us / 1000000), static_cast<suseconds_t>(us % 1000000)};
      const int r = ::select(fd_ + 1, &fds, nullptr, nullptr, &tv);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return {ReadStatus::Failed, describe() + ": " + errno_text(errno)};
      if (r == 0)
        return {ReadStatus::Failed, describe() + " stalled: no frame for " +
                                        std::to_string(to_seconds(options_.stall_timeout)) + " s"};
      v4l2_buffer buf{};
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      if (xioctl(VIDIOC_DQBUF, &buf) != 0) {
        if (errno == EAGAIN) continue;
        return {ReadStatus::Failed, describe() + " went away (" + errno_text(errno) + ")"};
      }
      const TimePoint now = clock_.now();
      const cv::Mat view(height_, width_, CV_8UC3, buffers_[buf.index].start, stride_);
      frame.image = view.clone();
      // The driver stamps buffers on CLOCK_MONOTONIC: take off how long ago that was.
      timespec mono{};
      clock_gettime(CLOCK_MONOTONIC, &mono);
      const std::int64_t stamp = static_cast<std::int64_t>(buf.timestamp.tv_sec) * 1'000'000'000 + buf.timestamp.tv_usec * 1000;
      const std::int64_t mono_now = static_cast<std::int64_t>(mono.tv_sec) * 1'000'000'000 + mono.tv_nsec;
      const std::int64_t age = mono_now - stamp;
      frame.time = (stamp > 0 && age >= 0 && age < 1'000'000'000) ? now - Duration(age) : now;
      frame.index = index_++;
      xioctl(VIDIOC_QBUF, &buf);
      return {ReadStatus::Frame, ""};
    }
  }

  void close() override {
    if (fd_ < 0) return;
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      xioctl(VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (auto& b : buffers_) v4l2_munmap(b.start, b.length);
    buffers_.clear();
    v4l2_close(fd_);
    fd_ = -1;
  }

 private:
  struct Buffer {
    void* start;
    std::size_t length;
  };
  int xioctl(unsigned long request, void* arg) {
    int r;
    do r = v4l2_ioctl(fd_, request, arg);
    while (r == -1 && errno == EINTR);
    return r;
  }

  std::string id_;
  std::filesystem::path device_;
  Clock& clock_;
  DeviceOptions options_;
  int fd_ = -1;
  bool streaming_ = false;
  int width_ = 0, height_ = 0;
  std::size_t stride_ = 0;
  std::vector<Buffer> buffers_;
  std::int64_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> make_v4l2_source(std::string id, std::filesystem::path device, Clock& clock,
                                              DeviceOptions options) {
  return std::make_unique<V4l2Source>(std::move(id), std::move(device), clock, options);
}

}  // namespace dubravka::perception
