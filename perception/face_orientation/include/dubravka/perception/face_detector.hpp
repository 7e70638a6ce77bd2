#pragma once
// Face detection and 68-point landmarks. Two detectors: OpenCV's cascades (opencv-data) and dlib's
// HOG detector; landmarks with dlib's 68-point shape predictor (libdlib-data). perception/README.md
// gives the measurements that chose the default.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace dubravka::perception {

struct FaceBox {
  cv::Rect box;             // in the image given to detect()
  double confidence = 0.0;  // 0..1
  std::string detector;     // "cascade", "dlib", "profile"
};

class FaceDetector {
 public:
  virtual ~FaceDetector() = default;
  // Faces in an 8-bit grey image, none smaller than min_size pixels across (nor larger than max_size
  // when it is above 0).
  virtual std::vector<FaceBox> detect(const cv::Mat& grey, int min_size, int max_size = 0) = 0;
  virtual std::string name() const = 0;
  // The smallest face it finds on an image of its own resolution, pixels (0: it rescales by itself).
  virtual int window() const = 0;
};

// Where the data packages put their files (overridable: DUBRAVKA_OPENCV_DATA, DUBRAVKA_DLIB_MODEL).
std::filesystem::path opencv_cascade_dir();   // .../haarcascades
std::filesystem::path default_landmark_model();

// A cascade classifier from opencv-data (haarcascades/ or lbpcascades/); throws std::runtime_error when
// the file cannot be loaded.
std::unique_ptr<FaceDetector> make_cascade_detector(const std::filesystem::path& cascade_file, double scale_factor = 1.1,
                                                    int min_neighbors = 4);
// dlib's HOG face detector (frontal and rotated-to-the-side filters). `upsample` doubles the image
// that many times first (its smallest face is 80 px, 40 px with one upsample).
// `threshold` is added to dlib's decision threshold (below 0: more faces, more false ones).
inline constexpr double kDlibThreshold = 0.0;
std::unique_ptr<FaceDetector> make_dlib_detector(int upsample = 0, double threshold = kDlibThreshold);
// "cascade" (haar frontalface_alt2), "haar-default", "lbp", "dlib", "dlib-up" (upsampled once),
// "profile" (haar profileface, both sides), "dlib-up+cascade", "dlib-up+profile", or a path to a cascade
// file; "NAME@T" moves a dlib detector's threshold by T (the kiosk's default: "dlib-up@-0.6").
std::unique_ptr<FaceDetector> make_detector(const std::string& name);

using Landmarks = std::array<cv::Point2f, 68>;

// dlib's 68-point shape predictor. Loading the model takes about a second; one instance can be shared
// by every thread (fitting is const).
class LandmarkModel {
 public:
  explicit LandmarkModel(const std::filesystem::path& model = default_landmark_model());
  ~LandmarkModel();
  LandmarkModel(const LandmarkModel&) = delete;
  LandmarkModel& operator=(const LandmarkModel&) = delete;

  // The landmarks of the face in `box` (a box in dlib's detector convention).
  Landmarks fit(const cv::Mat& grey, const cv::Rect& box) const;
  // Landmarks from a box of another detector (e.g. a cascade's, which frames the face differently):
  // the box is first mapped to dlib's convention, then refined from the landmarks once more.
  Landmarks fit_from(const cv::Mat& grey, const cv::Rect& box, const std::string& detector) const;

  // The box in dlib's convention that goes with a set of landmarks (used when tracking).
  static cv::Rect box_of(const Landmarks& points);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::perception
