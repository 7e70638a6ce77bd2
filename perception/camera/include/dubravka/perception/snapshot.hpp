#pragma once
// Frames on request (issue 20): camera frames stay beside their camera (they never cross the broker);
// whoever needs to see what a camera sees (a monitor, the person who runs the kiosk from elsewhere)
// publishes input.camera.snapshot.request and this server, in the process that has the frames, answers
// with the camera's newest frame as a JPEG (input.camera.snapshot), scaled down if asked.
#include <map>
#include <mutex>
#include <string>

#include <opencv2/core/mat.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/media.hpp"

namespace dubravka::perception {

// Encodes `frame` as asked (quality, max width); an empty image gives an answer with an error.
CameraSnapshot make_snapshot(const CameraSnapshotRequest& request, const std::string& camera, std::int64_t index,
                             const cv::Mat& frame);

class SnapshotServer {
 public:
  SnapshotServer(Bus& bus, const Clock& clock);
  ~SnapshotServer();
  SnapshotServer(const SnapshotServer&) = delete;
  SnapshotServer& operator=(const SnapshotServer&) = delete;

  std::size_t answered() const;

 private:
  void answer(const CameraSnapshotRequest& request);
  struct Newest {
    std::int64_t index = -1;
    cv::Mat image;  // a reference to the frame as published (not copied: only encoded on request)
  };
  Bus& bus_;
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::map<std::string, Newest> newest_;  // by camera id
  std::size_t answered_ = 0;
  Subscription frames_;
  Subscription requests_;
};

}  // namespace dubravka::perception
