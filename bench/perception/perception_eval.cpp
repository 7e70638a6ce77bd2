// The measurements reported in perception/README.md.
//   perception_eval photos [IMAGE...]     detectors on real photos (default: opencv-doc's and skimage's)
//   perception_eval rotate [IMAGE...]     bearing correction on photos turned by a camera rotation
//   perception_eval motion [VIDEO]        motion presence on vtest.avi against OpenCV's HOG people detector
//   perception_eval labelled DIR          detection and pose against labels.csv (rendered ground truth)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <algorithm>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/perception/camera.hpp"
#include "dubravka/perception/face_tracker.hpp"
#include "dubravka/perception/ground_truth.hpp"
#include "dubravka/perception/motion_detector.hpp"
#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;
namespace fs = std::filesystem;
using steady = std::chrono::steady_clock;

namespace {

const fs::path kDocData = "/usr/share/doc/opencv-doc/examples/data";
const fs::path kAstronaut = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png";

std::vector<fs::path> default_photos() {
  std::vector<fs::path> out;
  if (fs::exists(kDocData))
    for (const auto& e : fs::directory_iterator(kDocData)) {
      const auto ext = e.path().extension().string();
      if (ext == ".jpg" || ext == ".png") out.push_back(e.path());
    }
  std::sort(out.begin(), out.end());
  if (fs::exists(kAstronaut)) out.push_back(kAstronaut);
  return out;
}

std::shared_ptr<const LandmarkModel> model() {
  static auto m = std::make_shared<const LandmarkModel>();
  return m;
}

double ms(steady::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

int photos(std::vector<fs::path> files) {
  if (files.empty()) files = default_photos();
  std::vector<std::string> detectors = {"cascade", "haar-default", "lbp", "dlib", "dlib-up", "dlib-up@-0.6", "profile"};
  if (const char* only = std::getenv("DUBRAVKA_EVAL_DETECTORS")) {  // e.g. "dlib-up,dlib-up@-0.6"
    detectors.clear();
    std::stringstream ss(only);
    for (std::string d; std::getline(ss, d, ',');)
      if (!d.empty()) detectors.push_back(d);
    if (std::find(detectors.begin(), detectors.end(), "dlib-up") == detectors.end()) detectors.push_back("dlib-up");
  }
  std::map<std::string, std::unique_ptr<FaceDetector>> made;
  for (const auto& d : detectors) made[d] = make_detector(d);
  std::map<std::string, double> time;
  std::map<std::string, int> total;
  // Calibration: dlib's box against the landmarks' extent, and a cascade's box against dlib's.
  double lm_w = 0, lm_dx = 0, lm_dy = 0, cas_s = 0, cas_dx = 0, cas_dy = 0;
  int lm_n = 0, cas_n = 0;
  std::printf("%-22s %5s", "image", "size");
  for (const auto& d : detectors) std::printf(" %12s", d.c_str());
  std::printf("   pose (dlib landmarks on the dlib box: yaw pitch roll)\n");
  for (const auto& f : files) {
    cv::Mat img = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (img.empty()) continue;
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    std::map<std::string, std::vector<FaceBox>> found;
    for (const auto& d : detectors) {
      const auto t0 = steady::now();
      found[d] = made[d]->detect(grey, 24);
      time[d] += ms(steady::now() - t0);
      total[d] += static_cast<int>(found[d].size());
    }
    bool any = false;
    for (const auto& d : detectors) any |= !found[d].empty();
    if (!any) continue;
    std::printf("%-22s %dx%d", f.filename().string().c_str(), img.cols, img.rows);
    for (const auto& d : detectors) {
      std::string s;
      for (const auto& b : found[d]) s += (s.empty() ? "" : ",") + std::to_string(b.box.width);
      std::printf(" %12s", s.empty() ? "-" : s.c_str());
    }
    const CameraModel cam = CameraModel::from_fov(img.size(), 60);
    std::string poses;
    for (const auto& b : found["dlib-up"]) {
      const Landmarks lm = model()->fit(grey, b.box);
      float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
      for (const auto& p : lm) {
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      }
      lm_w += b.box.width / std::max(1.f, x1 - x0);
      lm_dx += (b.box.x + b.box.width / 2.0 - (x0 + x1) / 2) / b.box.width;
      lm_dy += (b.box.y + b.box.height / 2.0 - (y0 + y1) / 2) / b.box.height;
      ++lm_n;
      for (const auto& c : found["cascade"]) {
        const cv::Rect inter = c.box & b.box;
        if (inter.area() < 0.3 * b.box.area()) continue;
        cas_s += static_cast<double>(b.box.width) / c.box.width;
        cas_dx += (b.box.x + b.box.width / 2.0 - (c.box.x + c.box.width / 2.0)) / c.box.width;
        cas_dy += (b.box.y + b.box.height / 2.0 - (c.box.y + c.box.height / 2.0)) / c.box.height;
        ++cas_n;
      }
      const HeadPose p = estimate_head_pose(lm, cam);
      char t[80];
      std::snprintf(t, sizeof t, " [%+.0f %+.0f %+.0f]", p.yaw, p.pitch, p.roll);
      poses += t;
    }
    std::printf("  %s\n", poses.c_str());
  }
  std::printf("\nfaces found in %zu images / total detector time:\n", files.size());
  for (const auto& d : detectors) std::printf("  %-12s %3d faces, %8.1f ms\n", d.c_str(), total[d], time[d]);
  if (lm_n)
    std::printf("dlib box vs landmark extent (%d faces): width x%.3f, centre offset (%.3f, %.3f) box sizes\n", lm_n,
                lm_w / lm_n, lm_dx / lm_n, lm_dy / lm_n);
  if (cas_n)
    std::printf("dlib box vs haar alt2 box (%d faces): scale %.3f, centre offset (%.3f, %.3f) box sizes\n", cas_n, cas_s / cas_n,
                cas_dx / cas_n, cas_dy / cas_n);
  return 0;
}

// A camera turned by `yaw` degrees about its centre sees the same scene through the homography
// K R K^-1; a face that looked at the camera still does, but now sits off the axis.
cv::Mat rotate_camera(const cv::Mat& img, double yaw_deg, double pitch_deg, double fov) {
  const CameraModel c = CameraModel::from_fov(img.size(), fov);
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const double a = yaw_deg * std::numbers::pi / 180, b = pitch_deg * std::numbers::pi / 180;
  const cv::Matx33d ry(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b));
  const cv::Matx33d h = k * (rx * ry) * k.inv();
  cv::Mat out;
  cv::warpPerspective(img, out, cv::Mat(h), img.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

int rotate(std::vector<fs::path> files) {
  if (files.empty()) files = {kAstronaut};
  FaceConfig config;
  config.detector = "dlib-up";
  FaceAnalyzer analyzer(config, model());
  std::printf("camera turned  face bearing  camera-frame yaw  corrected yaw   (pitch: camera, corrected)\n");
  for (const auto& f : files) {
    cv::Mat img = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (img.empty()) continue;
    std::printf("%s\n", f.filename().string().c_str());
    for (double turn : {-25.0, -15.0, -5.0, 0.0, 5.0, 15.0, 25.0}) {
      const cv::Mat r = rotate_camera(img, turn, 0, 60);
      const auto faces = analyzer.analyze(r);
      if (faces.empty() || !faces.front().pose.valid) {
        std::printf("  %+5.0f        (no face)\n", turn);
        continue;
      }
      const HeadPose& p = faces.front().pose;
      std::printf("  %+5.0f        %+6.1f        %+6.1f           %+6.1f        (%+.1f, %+.1f)\n", turn, p.bearing_yaw,
                  p.camera_yaw, p.yaw, p.camera_pitch, p.pitch);
    }
  }
  return 0;
}

int motion(fs::path video) {
  if (video.empty()) video = kDocData / "vtest.avi";
  cv::VideoCapture cap(video.string());
  if (!cap.isOpened()) {
    std::cerr << "cannot open " << video << "\n";
    return 2;
  }
  const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  const double fps = cap.get(cv::CAP_PROP_FPS) > 0 ? cap.get(cv::CAP_PROP_FPS) : 10;
  // vtest.avi: pedestrians cross a hall; the left and right thirds of the floor are the "areas".
  std::vector<UserArea> areas = {{"left", Rect{0, h / 4, w / 3, h * 3 / 4}}, {"right", Rect{w * 2 / 3, h / 4, w - w * 2 / 3, h * 3 / 4}}};
  MotionDetector det("vtest", areas);
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  cv::Mat frame;
  std::int64_t i = 0;
  int agree = 0, judged = 0, events = 0, hog_frames = 0;
  std::map<std::string, int> present_frames, hog_present;
  double motion_ms = 0;
  while (cap.read(frame)) {
    const TimePoint t = from_ns(static_cast<std::int64_t>(i * 1e9 / fps));
    const auto t0 = steady::now();
    auto res = det.process(frame, t);
    motion_ms += ms(steady::now() - t0);
    for (const auto& r : res) {
      if (!r.event.empty()) {
        ++events;
        std::printf("  %6.1f s  %-5s %s\n", to_seconds(t.time_since_epoch()), r.area.c_str(), r.event.c_str());
      }
      present_frames[r.area] += r.present;
    }
    if (i % 5 == 0 && i > 10) {  // the reference, on every 5th frame
      std::vector<cv::Rect> people;
      hog.detectMultiScale(frame, people, 0, cv::Size(8, 8), cv::Size(), 1.05, 2);
      ++hog_frames;
      for (std::size_t k = 0; k < areas.size(); ++k) {
        const cv::Rect ar(areas[k].rect.x, areas[k].rect.y, areas[k].rect.width, areas[k].rect.height);
        bool someone = false;
        for (const auto& p : people) {
          const cv::Point feet(p.x + p.width / 2, p.y + p.height * 9 / 10);
          someone |= ar.contains(feet);
        }
        hog_present[areas[k].name] += someone;
        ++judged;
        agree += someone == res[k].present;
      }
    }
    ++i;
  }
  std::printf("%s: %lld frames %dx%d at %.0f fps; %d arrival/departure events\n", video.filename().string().c_str(),
              static_cast<long long>(i), w, h, fps, events);
  for (const auto& a : areas)
    std::printf("  %-5s present %.1f%% of frames (HOG people detector: someone in %.1f%% of checked frames)\n", a.name.c_str(),
                100.0 * present_frames[a.name] / std::max<std::int64_t>(1, i), 100.0 * hog_present[a.name] / std::max(1, hog_frames));
  std::printf("  agreement with the HOG people detector: %.1f%% of %d area checks\n", 100.0 * agree / std::max(1, judged), judged);
  std::printf("  motion detector: %.2f ms per frame\n", motion_ms / std::max<std::int64_t>(1, i));
  return 0;
}

int labelled(const fs::path& dir, const std::string& detector) {
  FaceConfig config;
  config.detector = detector;
  FaceAnalyzer analyzer(config, model());
  const auto images = load_labelled_folder(dir);
  std::cout << evaluate_pose(analyzer, images).table();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: perception_eval photos|rotate|motion|labelled ...\n";
    return 2;
  }
  const std::string what = argv[1];
  std::vector<fs::path> rest;
  for (int i = 2; i < argc; ++i) rest.emplace_back(argv[i]);
  try {
    if (what == "photos") return photos(rest);
    if (what == "rotate") return rotate(rest);
    if (what == "motion") return motion(rest.empty() ? fs::path() : rest[0]);
    if (what == "labelled" && !rest.empty()) return labelled(rest[0], argc > 3 ? argv[3] : FaceConfig{}.detector);
  } catch (const std::exception& e) {
    std::cerr << "perception_eval: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: perception_eval photos|rotate|motion|labelled DIR [DETECTOR]\n";
  return 2;
}
