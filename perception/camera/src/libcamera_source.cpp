// A libcamera camera. One CameraManager per process (libcamera allows no more), shared by every
// source. Frames are requested as RGB888, which libcamera stores B, G, R in memory: OpenCV's BGR.
#include <sys/mman.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>

#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/logging.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>

#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {
namespace {

std::mutex manager_mutex;

std::shared_ptr<libcamera::CameraManager> camera_manager(std::string& error) {
  static std::weak_ptr<libcamera::CameraManager> shared;
  std::lock_guard lock(manager_mutex);
  if (auto m = shared.lock()) return m;
  libcamera::logSetLevel("*", "ERROR");
  auto m = std::make_shared<libcamera::CameraManager>();
  if (const int r = m->start(); r != 0) {
    error = "libcamera: cannot start the camera manager (error " + std::to_string(r) + ")";
    return nullptr;
  }
  shared = m;
  return m;
}

class LibcameraSource final : public FrameSource {
 public:
  LibcameraSource(std::string id, std::string camera_id, Clock& clock, DeviceOptions options)
      : id_(std::move(id)), camera_id_(std::move(camera_id)), clock_(clock), options_(options) {}
  ~LibcameraSource() override { close(); }

  const std::string& id() const override { return id_; }
  std::string describe() const override { return "libcamera " + (camera_id_.empty() ? std::string("(first camera)") : camera_id_); }
  bool live() const override { return true; }

  bool open(std::string& error) override {
    close();
    manager_ = camera_manager(error);
    if (!manager_) return false;
    auto cameras = manager_->cameras();
    if (cameras.empty()) {
      error = "libcamera finds no camera (none connected, or none it supports)";
      return false;
    }
    camera_ = camera_id_.empty() ? cameras.front() : manager_->get(camera_id_);
    if (!camera_) {
      std::string names;
      for (const auto& c : cameras) names += (names.empty() ? "" : ", ") + c->id();
      error = "libcamera has no camera '" + camera_id_ + "' (it has: " + names + ")";
      return false;
    }
    if (camera_->acquire() != 0) {
      error = "libcamera camera " + camera_->id() + " is in use by another program";
      camera_.reset();
      return false;
    }
    acquired_ = true;
    config_ = camera_->generateConfiguration({libcamera::StreamRole::Viewfinder});
    if (!config_ || config_->empty()) return fail(error, "cannot configure a viewfinder stream");
    libcamera::StreamConfiguration& sc = config_->at(0);
    sc.pixelFormat = libcamera::formats::RGB888;
    sc.size = {static_cast<unsigned>(options_.width), static_cast<unsigned>(options_.height)};
    sc.bufferCount = 4;
    if (config_->validate() == libcamera::CameraConfiguration::Invalid)
      return fail(error, "the camera offers no usable configuration");
    if (sc.pixelFormat != libcamera::formats::RGB888) return fail(error, "the camera cannot deliver RGB888 frames");
    if (camera_->configure(config_.get()) != 0) return fail(error, "configuring the camera failed");
    stream_ = sc.stream();
    width_ = static_cast<int>(sc.size.width);
    height_ = static_cast<int>(sc.size.height);
    stride_ = sc.stride;
    allocator_ = std::make_unique<libcamera::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0) return fail(error, "cannot allocate frame buffers");
    for (const auto& buffer : allocator_->buffers(stream_)) {
      const auto& plane = buffer->planes().front();
      void* p = ::mmap(nullptr, plane.offset + plane.length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
      if (p == MAP_FAILED) return fail(error, "cannot map frame buffers");
      maps_[buffer.get()] = {static_cast<std::uint8_t*>(p), plane.offset + plane.length, plane.offset};
      auto request = camera_->createRequest();
      if (!request || request->addBuffer(stream_, buffer.get()) != 0) return fail(error, "cannot create capture requests");
      requests_.push_back(std::move(request));
    }
    camera_->requestCompleted.connect(this, &LibcameraSource::completed);
    if (camera_->start() != 0) return fail(error, "cannot start the camera");
    started_ = true;
    for (auto& r : requests_) camera_->queueRequest(r.get());
    return true;
  }

  ReadResult read(CapturedFrame& frame) override {
    if (!started_) return {ReadStatus::Failed, "not open"};
    std::unique_lock lock(mutex_);
    // The stall timeout is measured on the steady clock of this thread: libcamera delivers on its own.
    if (!ready_.wait_for(lock, options_.stall_timeout, [&] { return !done_.empty(); }))
      return {ReadStatus::Failed, describe() + " stalled: no frame for " + std::to_string(to_seconds(options_.stall_timeout)) + " s"};
    libcamera::Request* request = done_.front();
    done_.pop_front();
    lock.unlock();
    if (request->status() == libcamera::Request::RequestCancelled) return {ReadStatus::Failed, describe() + " went away"};
    libcamera::FrameBuffer* buffer = request->buffers().begin()->second;
    const Map& m = maps_.at(buffer);
    frame.image = cv::Mat(height_, width_, CV_8UC3, m.data + m.offset, stride_).clone();
    frame.time = clock_.now();
    frame.index = index_++;
    request->reuse(libcamera::Request::ReuseBuffers);
    camera_->queueRequest(request);
    return {ReadStatus::Frame, ""};
  }

  void close() override {
    if (camera_) {
      if (started_) camera_->stop();
      camera_->requestCompleted.disconnect(this, &LibcameraSource::completed);
    }
    started_ = false;
    requests_.clear();
    for (auto& [buffer, m] : maps_) ::munmap(m.data, m.size);
    maps_.clear();
    if (allocator_ && stream_) allocator_->free(stream_);
    allocator_.reset();
    config_.reset();
    if (camera_ && acquired_) camera_->release();
    acquired_ = false;
    camera_.reset();
    stream_ = nullptr;
    std::lock_guard lock(mutex_);
    done_.clear();
  }

 private:
  struct Map {
    std::uint8_t* data;
    std::size_t size;
    std::size_t offset;
  };
  bool fail(std::string& error, const std::string& what) {
    error = "libcamera camera " + (camera_ ? camera_->id() : camera_id_) + ": " + what;
    close();
    return false;
  }
  void completed(libcamera::Request* request) {
    std::lock_guard lock(mutex_);
    done_.push_back(request);
    ready_.notify_one();
  }

  std::string id_;
  std::string camera_id_;
  Clock& clock_;
  DeviceOptions options_;
  std::shared_ptr<libcamera::CameraManager> manager_;
  std::shared_ptr<libcamera::Camera> camera_;
  std::unique_ptr<libcamera::CameraConfiguration> config_;
  std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
  libcamera::Stream* stream_ = nullptr;
  std::vector<std::unique_ptr<libcamera::Request>> requests_;
  std::map<const libcamera::FrameBuffer*, Map> maps_;
  bool acquired_ = false, started_ = false;
  int width_ = 0, height_ = 0;
  std::size_t stride_ = 0;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<libcamera::Request*> done_;
  std::int64_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> make_libcamera_source(std::string id, std::string camera_id, Clock& clock,
                                                   DeviceOptions options) {
  return std::make_unique<LibcameraSource>(std::move(id), std::move(camera_id), clock, options);
}

}  // namespace dubravka::perception
