// Face detectors (OpenCV cascades, dlib HOG) and dlib's 68-point landmarks. dlib is used in this file
// only: its headers are heavy.
#include "dubravka/perception/face_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv/cv_image.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace dubravka::perception {
namespace {

std::filesystem::path env_or(const char* name, const std::filesystem::path& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::filesystem::path(v) : fallback;
}

class CascadeDetector final : public FaceDetector {
 public:
  CascadeDetector(const std::filesystem::path& file, double scale_factor, int min_neighbors)
      : name_(file.stem().string()), scale_factor_(scale_factor), min_neighbors_(min_neighbors) {
    if (!std::filesystem::exists(file)) throw std::runtime_error("no cascade file " + file.string() + " (package opencv-data)");
    if (!cascade_.load(file.string()) || cascade_.empty()) throw std::runtime_error("cannot load the cascade " + file.string());
  }
  std::vector<FaceBox> detect(const cv::Mat& grey, int min_size, int max_size) override {
    std::vector<cv::Rect> boxes;
    std::vector<int> neighbours;
    cv::Mat eq;
    cv::equalizeHist(grey, eq);
    cascade_.detectMultiScale(eq, boxes, neighbours, scale_factor_, min_neighbors_, 0, cv::Size(min_size, min_size),
                              max_size > 0 ? cv::Size(max_size, max_size) : cv::Size());
    std::vector<FaceBox> out;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const double n = i < neighbours.size() ? neighbours[i] : min_neighbors_;
      out.push_back({boxes[i], 1.0 - std::exp(-n / 8.0), "cascade"});
    }
    return out;
  }
  std::string name() const override { return name_; }
  int window() const override { return std::max(cascade_.getOriginalWindowSize().width, 20); }

 private:
  std::string name_;
  cv::CascadeClassifier cascade_;
  double scale_factor_;
  int min_neighbors_;
};

class DlibDetector final : public FaceDetector {
 public:
  DlibDetector(int upsample, double threshold)
      : detector_(dlib::get_frontal_face_detector()), upsample_(upsample), threshold_(threshold) {}
  std::vector<FaceBox> detect(const cv::Mat& grey, int min_size, int max_size) override {
    // dlib's smallest face is 80 px; shrink the image as far as min_size allows (faster).
    double scale = 1.0;
    const int smallest = 80 >> upsample_;
    if (min_size > smallest) scale = static_cast<double>(smallest) / min_size;
    cv::Mat img;
    if (scale < 0.99) cv::resize(grey, img, cv::Size(), scale, scale, cv::INTER_AREA);
    else img = grey;
    if (!img.isContinuous()) img = img.clone();
    dlib::cv_image<unsigned char> view(img);
    std::vector<dlib::rect_detection> dets;
    if (upsample_ > 0) {
      dlib::array2d<unsigned char> up;
      dlib::assign_image(up, view);
      for (int i = 0; i < upsample_; ++i) dlib::pyramid_up(up);
      detector_(up, dets, threshold_);
      const double f = std::pow(2.0, upsample_);
      for (auto& d : dets)
        d.rect = dlib::rectangle(static_cast<long>(d.rect.left() / f), static_cast<long>(d.rect.top() / f),
                                 static_cast<long>(d.rect.right() / f), static_cast<long>(d.rect.bottom() / f));
    } else {
      detector_(view, dets, threshold_);
    }
    std::vector<FaceBox> out;
    for (const auto& d : dets) {
      cv::Rect r(static_cast<int>(std::lround(d.rect.left() / scale)), static_cast<int>(std::lround(d.rect.top() / scale)),
                 static_cast<int>(std::lround(d.rect.width() / scale)), static_cast<int>(std::lround(d.rect.height() / scale)));
      if (r.width < min_size || (max_size > 0 && r.width > max_size)) continue;
      out.push_back({r, 1.0 / (1.0 + std::exp(-3.0 * d.detection_confidence)), "dlib"});
    }
    return out;
  }
  std::string name() const override { return "dlib-hog"; }
  int window() const override { return 0; }

 private:
  dlib::frontal_face_detector detector_;
  int upsample_;
  double threshold_;  // added to dlib's decision threshold: below 0 finds more (turned, tipped) faces
};

// OpenCV's profile cascade (faces turned 40-90 degrees) on the image and on its mirror image, for
// the faces turned the other way.
class ProfileDetector final : public FaceDetector {
 public:
  explicit ProfileDetector(const std::filesystem::path& file) : cascade_(file, 1.1, 4) {}
  std::vector<FaceBox> detect(const cv::Mat& grey, int min_size, int max_size) override {
    std::vector<FaceBox> out = cascade_.detect(grey, min_size, max_size);
    cv::Mat mirrored;
    cv::flip(grey, mirrored, 1);
    for (auto b : cascade_.detect(mirrored, min_size, max_size)) {
      b.box.x = grey.cols - b.box.x - b.box.width;
      out.push_back(b);
    }
    for (auto& b : out) b.detector = "profile";
    return out;
  }
  std::string name() const override { return "profile"; }
  int window() const override { return cascade_.window(); }

 private:
  CascadeDetector cascade_;
};

// dlib's HOG (precise, faces from 40 px when upsampled, turned faces too) and the cascade (small
// faces) together: the cascade's boxes only where dlib found nothing.
class UnionDetector final : public FaceDetector {
 public:
  UnionDetector(std::unique_ptr<FaceDetector> first, std::unique_ptr<FaceDetector> second)
      : first_(std::move(first)), second_(std::move(second)) {}
  std::vector<FaceBox> detect(const cv::Mat& grey, int min_size, int max_size) override {
    std::vector<FaceBox> out = first_->detect(grey, min_size, max_size);
    for (const auto& b : second_->detect(grey, min_size, max_size)) {
      const cv::Point c(b.box.x + b.box.width / 2, b.box.y + b.box.height / 2);
      if (std::none_of(out.begin(), out.end(), [&](const FaceBox& o) { return o.box.contains(c); })) out.push_back(b);
    }
    return out;
  }
  std::string name() const override { return first_->name() + "+" + second_->name(); }
  int window() const override { return second_->window(); }

 private:
  std::unique_ptr<FaceDetector> first_, second_;
};

dlib::rectangle to_dlib(const cv::Rect& r) { return dlib::rectangle(r.x, r.y, r.x + r.width - 1, r.y + r.height - 1); }

// How a cascade frames a face compared with dlib: dlib's box = cascade box scaled by `scale` about its
// centre, moved by (dx, dy) box widths. Measured on photos (see perception/README.md).
struct BoxMap {
  double scale, dx, dy;
};
BoxMap cascade_to_dlib() { return {0.83, 0.0, 0.05}; }

}  // namespace

std::filesystem::path opencv_cascade_dir() { return env_or("DUBRAVKA_OPENCV_DATA", "/usr/share/opencv4") / "haarcascades"; }

std::filesystem::path default_landmark_model() {
  return env_or("DUBRAVKA_DLIB_MODEL", "/usr/share/dlib/shape_predictor_68_face_landmarks.dat");
}

std::unique_ptr<FaceDetector> make_cascade_detector(const std::filesystem::path& cascade_file, double scale_factor,
                                                    int min_neighbors) {
  return std::make_unique<CascadeDetector>(cascade_file, scale_factor, min_neighbors);
}

std::unique_ptr<FaceDetector> make_dlib_detector(int upsample, double threshold) {
  return std::make_unique<DlibDetector>(upsample, threshold);
}

std::unique_ptr<FaceDetector> make_detector(const std::string& spec) {
  // "NAME@T": a dlib detector with its threshold moved by T (e.g. dlib-up@-0.4).
  const auto at = std::filesystem::exists(spec) ? std::string::npos : spec.rfind('@');
  const std::string name = spec.substr(0, at);
  double threshold = kDlibThreshold;
  if (at != std::string::npos) {
    const std::string t = spec.substr(at + 1);
    std::size_t used = 0;
    try {
      threshold = std::stod(t, &used);
    } catch (const std::exception&) {
    }
    if (used == 0 || used != t.size())
      throw std::invalid_argument("face detector '" + spec + "': the threshold after @ must be a number");
  }
  if (name == "cascade" || name == "haar") return make_cascade_detector(opencv_cascade_dir() / "haarcascade_frontalface_alt2.xml");
  if (name == "haar-default") return make_cascade_detector(opencv_cascade_dir() / "haarcascade_frontalface_default.xml", 1.1, 5);
  if (name == "lbp")
    return make_cascade_detector(opencv_cascade_dir().parent_path() / "lbpcascades" / "lbpcascade_frontalface_improved.xml");
  if (name == "dlib") return make_dlib_detector(0, threshold);
  if (name == "dlib-up") return make_dlib_detector(1, threshold);
  if (name == "dlib-up+cascade")
    return std::make_unique<UnionDetector>(make_dlib_detector(1, threshold),
                                           make_cascade_detector(opencv_cascade_dir() / "haarcascade_frontalface_alt2.xml"));
  if (name == "profile") return std::make_unique<ProfileDetector>(opencv_cascade_dir() / "haarcascade_profileface.xml");
  if (name == "dlib-up+profile")
    return std::make_unique<UnionDetector>(make_dlib_detector(1, threshold),
                                           std::make_unique<ProfileDetector>(opencv_cascade_dir() / "haarcascade_profileface.xml"));
  if (std::filesystem::exists(name)) return make_cascade_detector(name);
  throw std::invalid_argument("unknown face detector '" + name + "' (cascade, haar-default, lbp, dlib, dlib-up, dlib-up+cascade, profile, dlib-up+profile, a dlib one with @THRESHOLD, or a cascade file)");
}

struct LandmarkModel::Impl {
  dlib::shape_predictor predictor;
};

LandmarkModel::LandmarkModel(const std::filesystem::path& model) : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(model))
    throw std::runtime_error("no landmark model " + model.string() + " (package libdlib-data)");
  try {
    dlib::deserialize(model.string()) >> impl_->predictor;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot load the landmark model " + model.string() + ": " + e.what());
  }
  if (impl_->predictor.num_parts() != 68)
    throw std::runtime_error(model.string() + " is not a 68-point model (" + std::to_string(impl_->predictor.num_parts()) + " points)");
}

LandmarkModel::~LandmarkModel() = default;

Landmarks LandmarkModel::fit(const cv::Mat& grey, const cv::Rect& box) const {
  dlib::cv_image<unsigned char> view(grey);
  const dlib::full_object_detection shape = impl_->predictor(view, to_dlib(box));
  Landmarks out;
  for (unsigned i = 0; i < 68; ++i) out[i] = cv::Point2f(static_cast<float>(shape.part(i).x()), static_cast<float>(shape.part(i).y()));
  return out;
}

Landmarks LandmarkModel::fit_from(const cv::Mat& grey, const cv::Rect& box, const std::string& detector) const {
  if (detector == "dlib") return fit(grey, box);
  const BoxMap m = cascade_to_dlib();
  const double cx = box.x + box.width / 2.0 + m.dx * box.width;
  const double cy = box.y + box.height / 2.0 + m.dy * box.height;
  const double w = box.width * m.scale;
  const cv::Rect mapped(static_cast<int>(std::lround(cx - w / 2)), static_cast<int>(std::lround(cy - w / 2)),
                        static_cast<int>(std::lround(w)), static_cast<int>(std::lround(w)));
  const Landmarks first = fit(grey, mapped);
  return fit(grey, box_of(first));
}

cv::Rect LandmarkModel::box_of(const Landmarks& p) {
  // dlib's detector box relative to the landmarks' extent, measured on photos (perception/README.md).
  float x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (const auto& q : p) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  // dlib's square box is about 1.07 times the landmarks' extent, its centre 0.12 box sizes higher.
  const double side = 1.07 * std::max(x1 - x0, y1 - y0);
  const double cx = (x0 + x1) / 2.0;
  const double cy = (y0 + y1) / 2.0 - 0.12 * side;
  return cv::Rect(static_cast<int>(std::lround(cx - side / 2)), static_cast<int>(std::lround(cy - side / 2)),
                  static_cast<int>(std::lround(side)), static_cast<int>(std::lround(side)));
}

}  // namespace dubravka::perception
