#pragma once
// One camera's perception: motion in the user areas, faces and their attention, and the fused users,
// published on the bus (input.motion.area, input.face.orientation, input.users) with each frame's
// capture time as origin.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/perception/face_tracker.hpp"
#include "dubravka/perception/motion_detector.hpp"
#include "dubravka/perception/user_fusion.hpp"

namespace dubravka::perception {

struct PipelineConfig {
  MotionConfig motion;
  FaceConfig face;
  FusionConfig fusion;
  bool faces = true;  // false: motion and fusion only (no landmark model needed)
};

struct PipelineOutput {
  std::vector<MotionArea> motion;
  std::vector<FaceOrientation> faces;
  std::vector<Users> users;  // changes on this frame
};

struct PipelineTimes {
  Duration motion{}, detect{}, landmarks{}, pose{}, fusion{};
  std::int64_t frames = 0, detections = 0, fits = 0;
};

class PerceptionPipeline {
 public:
  // `landmarks` may be shared between pipelines; nullptr loads the default model (when faces are on).
  PerceptionPipeline(std::string camera, std::vector<UserArea> areas, PipelineConfig config = {},
                     std::shared_ptr<const LandmarkModel> landmarks = nullptr);

  PipelineOutput process(const cv::Mat& bgr, TimePoint time);
  // The output as messages: sources "motion.<camera>", "faces.<camera>", "users.<camera>".
  void publish(const PipelineOutput& output, TimePoint origin, Bus& bus, const Clock& clock) const;
  // Subscribes to this camera's input.camera.frame and publishes what each frame shows. Live cameras
  // use Queued delivery with a small drop-oldest queue (stale frames go first); replays use Inline.
  Subscription attach(Bus& bus, const Clock& clock, Delivery delivery = Delivery::Inline);

  // Draws areas, foreground, faces, landmarks, angles, attention and the user count.
  void annotate(cv::Mat& bgr) const;

  const std::string& camera() const { return camera_; }
  const std::vector<UserArea>& areas() const { return areas_; }
  PipelineTimes times() const;
  Users users() const { return fusion_.state(); }
  const MotionDetector& motion() const { return motion_; }
  MotionDetector& motion() { return motion_; }  // e.g. keep_alive from a face tracker of one's own
  const FaceTracker* faces() const { return faces_.get(); }

 private:
  std::string camera_;
  std::vector<UserArea> areas_;
  PipelineConfig config_;
  MotionDetector motion_;
  std::unique_ptr<FaceTracker> faces_;
  UserFusion fusion_;
  std::vector<AreaMotion> last_motion_;
  mutable std::mutex times_mutex_;
  PipelineTimes times_;
};

}  // namespace dubravka::perception
