#pragma once
// Faces on a camera's frames: detection, landmarks, head pose, tracking (each face keeps its identity
// and its user area) and attention (at the agent, at the other visitor, away).
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/perception/face_detector.hpp"
#include "dubravka/perception/head_pose.hpp"

namespace dubravka::perception {

struct FaceConfig {
  // See make_detector(). dlib's HOG on the image doubled, its threshold 0.6 lower: 97 % of the rendered
  // visitors within +-45 degrees of yaw found (perception/README.md); dlib's own threshold finds 89 %.
  std::string detector = "dlib-up@-0.6";
  int detect_width = 320;            // a cascade looks for new faces on the frame shrunk to at most this width
  int min_face = 24;                 // smallest face, pixels of the original frame (the dlib-sized box: eyebrows to chin); 2.5 m away: ~27
  int detect_every = 5;              // look for new faces every n-th frame while faces are tracked (1: always)
  int search_tracked_every = 6;      // ... and in the areas whose face is tracked only every n-th time
  double horizontal_fov = 60;        // degrees, for the camera model
  cv::Vec3d agent_position{0, 0, 0};  // the agent's screen centre relative to the camera, cm (x right, y down)
  // |yaw| and |pitch| (relative to the line to the agent) within these: the visitor looks at the agent.
  // The agent is a screen, not a point: a visitor 0.5 m to its side facing it squarely (not turning to
  // its centre) is 18 degrees off the line, and the pose is a few degrees off again (rendered visitors
  // facing the screen measure 18-34 degrees, turned to each other 37-47).
  double agent_yaw = 35;
  double agent_pitch = 20;
  double other_yaw = 35;             // turned at least this far towards the other visitor: looks at them
  double other_keep_yaw = 25;        // ... and one who does keeps looking while still turned this far
  Duration lose_after = std::chrono::milliseconds(400);  // a track no detector confirms for this long ends
  double smoothing = 0.5;            // weight of the newest pose in the running angles
  double max_reprojection = 0.2;     // mean reprojection error over face width above which a fit is rejected
};

// One face on one image, without tracking (photos, ground-truth frames).
struct FaceAnalysis {
  FaceBox detection;
  Landmarks landmarks{};
  HeadPose pose;
};

// The calling thread's CPU time: stage times stay meaningful on a loaded machine (benchmarks).
struct ThreadCpuClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<ThreadCpuClock>;
  static constexpr bool is_steady = true;
  static time_point now() noexcept;
};

// Per-stage CPU time of the calling thread.
struct StageTimes {
  Duration detect{}, landmarks{}, pose{};
  std::int64_t detections = 0;  // detector runs
  std::int64_t fits = 0;        // landmark fits
};

// Detection + landmarks + pose on single images.
class FaceAnalyzer {
 public:
  FaceAnalyzer(FaceConfig config, std::shared_ptr<const LandmarkModel> landmarks);
  // Faces in `region` (empty: everywhere) no smaller than min_face; `near_size` > 0 looks only for a
  // face of about that size (re-finding a tracked face), at full resolution.
  std::vector<FaceBox> detect(const cv::Mat& grey, const cv::Rect& region, StageTimes* times = nullptr, int near_size = 0);
  FaceAnalysis fit(const cv::Mat& grey, const FaceBox& box, const CameraModel& camera, const HeadPose* previous = nullptr,
                   StageTimes* times = nullptr) const;
  // Everything on one BGR image: every face found, largest first.
  std::vector<FaceAnalysis> analyze(const cv::Mat& bgr);
  const FaceConfig& config() const { return config_; }
  const LandmarkModel& landmark_model() const { return *landmarks_; }

 private:
  FaceConfig config_;
  std::unique_ptr<FaceDetector> detector_;
  std::shared_ptr<const LandmarkModel> landmarks_;
};

struct Track {
  int id = 0;
  cv::Rect box;               // dlib-convention box in frame pixels
  cv::Point2d velocity;       // pixels per frame, for predicting the next box
  double size = 0;            // box size from the last detection (landmark fits between move the box, not its size)
  Landmarks landmarks{};
  HeadPose pose;              // of the latest fit
  double yaw = 0, pitch = 0, roll = 0;  // smoothed, relative to the line to the agent
  std::string area;
  std::string attention;
  bool frontal = false;
  double confidence = 0;
  TimePoint first_seen{}, last_confirmed{};
  int confirmations = 0;
};

class FaceTracker {
 public:
  FaceTracker(std::string camera, std::vector<UserArea> areas, FaceConfig config,
              std::shared_ptr<const LandmarkModel> landmarks);

  // The faces on this frame (one message per live track). `occupied` names the areas where motion
  // says somebody is (used to decide where the other visitor stands when their face is not seen).
  std::vector<FaceOrientation> process(const cv::Mat& bgr, TimePoint time, const std::vector<std::string>& occupied = {});
  const std::vector<Track>& tracks() const { return tracks_; }
  const StageTimes& times() const { return times_; }
  const FaceConfig& config() const { return analyzer_.config(); }
  const std::vector<UserArea>& areas() const { return areas_; }

 private:
  std::string area_of(const cv::Rect& box) const;
  std::vector<cv::Rect> search_regions(bool everywhere) const;
  void update_attention(Track& t, const std::vector<std::string>& occupied) const;

  std::string camera_;
  std::vector<UserArea> areas_;
  FaceAnalyzer analyzer_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  std::int64_t frame_ = 0;
  std::int64_t searches_ = 0;  // searches for new faces so far
  StageTimes times_;
  cv::Rect region_;  // where faces are looked for: the union of the areas
};

// Attention from a bearing-corrected head turn: "agent", "other" or "away". `other_side` is +1 when
// the other visitor stands to the image's right of this one, -1 to the left, 0 when nobody is there.
// `previous`: the track's attention so far ("other" holds down to other_keep_yaw, a hysteresis).
std::string classify_attention(double yaw, double pitch, int other_side, const FaceConfig& config,
                               const std::string& previous = "");

}  // namespace dubravka::perception
