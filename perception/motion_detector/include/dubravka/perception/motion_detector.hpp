#pragma once
// Motion and presence in each user area of one camera (thesis ch. 5: the motion detector tells that
// somebody arrived or left, also when the face detector has lost them).
//
// Each frame is reduced to a small blurred grey image. Two differences are taken against it: with the
// previous frame (frame differencing: what moves, `activity`) and with a background model learnt from
// the frames where nothing was there (what is there, moving or not: `occupied`). Both are thresholded
// adaptively at a multiple of the sensor noise, which is measured on every frame; a global gain
// correction takes out lighting changes; blobs smaller than a minimum size are dropped; and an area
// changes state only after the evidence has held for a while, with separate enter and exit levels
// (hysteresis). Black frames (lens covered, lights off) leave the state as it was.
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka::perception {

struct MotionConfig {
  int process_width = 160;              // frames are shrunk to this width first
  double blur_sigma = 1.2;              // Gaussian blur on the shrunk frame (pixels)
  double noise_k = 5.0;                 // threshold = max(min_threshold, noise_k * measured noise sigma)
  double min_threshold = 10;            // grey levels
  double min_blob = 0.006;              // blobs under this share of the area's pixels are noise
  double enter_share = 0.04;            // occupied share of the area at which somebody may be there
  double exit_share = 0.015;            // ... and under which nobody is (hysteresis)
  double exit_relative = 0.4;           // ... or under this share of what the user covered while there
  double enter_activity = 0.01;         // moving share that also counts as somebody there
  Duration arrive_after = std::chrono::milliseconds(200);   // evidence held this long: arrival
  Duration depart_after = std::chrono::milliseconds(250);   // no evidence this long: departure
  Duration warmup = std::chrono::milliseconds(300);         // learn the background before any event
  double background_rate = 0.05;        // per frame, where nothing is there (never inside an occupied area)
  Duration absorb_time = std::chrono::seconds(60);          // a still object this long in the foreground becomes background
  int life_pixels = 2;                  // moving pixels in an area (before the opening) that show somebody is alive there
  double black_level = 10.0;            // mean grey under which a frame carries no picture
  double light_jump = 0.35;             // a gain change larger than this share: lights switched, relearn
};

struct AreaMotion {
  std::string area;
  bool present = false;
  std::string event;       // "arrival", "departure" or ""
  double activity = 0.0;   // moving share of the area's pixels on this frame
  double occupied = 0.0;   // share that differs from the background (after blob filtering)
  double extent = 0.0;     // width of the area's upright figure, share of the frame's width (0: none, or wide)
  bool cut = false;        // the area's largest blob runs off the picture's side (extent: the part in view)
};

class MotionDetector {
 public:
  MotionDetector(std::string camera, std::vector<UserArea> areas, MotionConfig config = {});

  // One result per area, in the order the areas were given.
  std::vector<AreaMotion> process(const cv::Mat& bgr, TimePoint time);
  // The same as bus payloads (input.motion.area).
  std::vector<MotionArea> to_messages(const std::vector<AreaMotion>& results) const;

  const std::vector<UserArea>& areas() const { return areas_; }
  const std::string& camera() const { return camera_; }
  const MotionConfig& config() const { return config_; }
  bool dark() const { return dark_; }
  double noise_sigma() const { return noise_sigma_; }
  // The last foreground mask at process_width (for annotation); empty before the first frame.
  const cv::Mat& foreground() const { return foreground_; }
  // Forget the background (the next frame starts a new one) but keep who is present.
  void relearn();
  // Somebody is seen alive in `area` (a tracked face): what is there is not absorbed into the background.
  void keep_alive(const std::string& area, TimePoint time);

 private:
  struct AreaState {
    cv::Rect rect;             // in the shrunk frame
    bool present = false;
    double level = 0;          // the occupied share while present (running mean)
    bool evidence_since_valid = false;
    TimePoint evidence_since{};
    bool quiet_since_valid = false;
    TimePoint quiet_since{};
    bool life_valid = false;
    TimePoint life_last{};     // the last motion (or face) in the area
  };

  std::string camera_;
  std::vector<UserArea> areas_;
  MotionConfig config_;
  std::vector<AreaState> state_;
  cv::Size frame_size_;
  double scale_ = 1.0;
  cv::Mat previous_;    // CV_32F
  cv::Mat background_;  // CV_32F
  cv::Mat reference_;   // CV_32F: the scene without what was absorbed into the background
  cv::Mat foreground_;  // CV_8U
  cv::Mat fg_age_;      // CV_32F: seconds each pixel has been in the foreground
  TimePoint started_{};
  bool started_valid_ = false;
  bool dark_ = false;
  double noise_sigma_ = 2.0;
  double fps_estimate_ = 15;
  TimePoint last_time_{};
};

}  // namespace dubravka::perception
