#include "dubravka/perception/snapshot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace dubravka::perception {

CameraSnapshot make_snapshot(const CameraSnapshotRequest& request, const std::string& camera, std::int64_t index,
                             const cv::Mat& frame) {
  CameraSnapshot s;
  s.camera = camera;
  s.id = request.id;
  if (frame.empty()) {
    s.error = camera.empty() ? "no camera has delivered a frame yet" : "camera '" + camera + "' has delivered no frame";
    return s;
  }
  cv::Mat picture = frame;
  if (request.max_width > 0 && frame.cols > request.max_width) {
    const int height = std::max(1, static_cast<int>(static_cast<long long>(frame.rows) * request.max_width / frame.cols));
    cv::resize(frame, picture, cv::Size(request.max_width, height), 0, 0, cv::INTER_AREA);
  }
  if (!cv::imencode(".jpg", picture, s.jpeg, {cv::IMWRITE_JPEG_QUALITY, request.quality})) {
    s.error = "the frame could not be encoded as JPEG";
    s.jpeg.clear();
    return s;
  }
  s.index = index;
  s.width = picture.cols;
  s.height = picture.rows;
  return s;
}

SnapshotServer::SnapshotServer(Bus& bus, const Clock& clock) : bus_(bus), clock_(clock) {
  SubscribeOptions inline_options;
  inline_options.name = "snapshot: newest frames";
  inline_options.delivery = Delivery::Inline;  // only keeps a reference: no work on the camera's thread
  frames_ = bus_.subscribe(std::string(VideoFrame::kType), [this](const Message& m) {
    const auto* f = m.get<VideoFrame>();
    if (!f || f->image.empty()) return;
    std::lock_guard lock(mutex_);
    newest_[f->camera] = {f->index, f->image};
  }, inline_options);
  SubscribeOptions queued;
  queued.name = "snapshot: requests";
  queued.delivery = Delivery::Queued;  // encoding takes milliseconds: never on the publisher's thread
  requests_ = bus_.subscribe(std::string(CameraSnapshotRequest::kType), [this](const Message& m) {
    if (const auto* r = m.get<CameraSnapshotRequest>()) answer(*r);
  }, queued);
}

SnapshotServer::~SnapshotServer() {
  requests_.unsubscribe();
  frames_.unsubscribe();
}

void SnapshotServer::answer(const CameraSnapshotRequest& request) {
  std::string camera = request.camera;
  Newest newest;
  std::vector<std::string> cameras;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, frame] : newest_) cameras.push_back(id);
    auto it = camera.empty() ? newest_.begin() : newest_.find(camera);
    if (it != newest_.end()) {
      camera = it->first;
      newest = it->second;
    }
  }
  CameraSnapshot s = make_snapshot(request, camera, newest.index, newest.image);
  s.cameras = std::move(cameras);
  bus_.publish(make_message(std::move(s), "snapshot", clock_.now(), clock_));
  std::lock_guard lock(mutex_);
  ++answered_;
}

std::size_t SnapshotServer::answered() const {
  std::lock_guard lock(mutex_);
  return answered_;
}

}  // namespace dubravka::perception
