#include "dubravka/perception/face_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include <opencv2/imgproc.hpp>

namespace dubravka::perception {
namespace {

using steady = ThreadCpuClock;

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

cv::Point2d centre(const cv::Rect& r) { return {r.x + r.width / 2.0, r.y + r.height / 2.0}; }

// A new track needs a dlib face that passes dlib's own threshold (confidence 0.5); a tracked face
// only the configured one, lowered to keep turned and tipped heads. The lowered threshold alone finds
// faces in textures (27 on opencv-doc's photos against 1): this hysteresis keeps them off the bus.
constexpr double kNewDlibTrackConfidence = 0.5;
bool may_start_track(const FaceBox& f) { return f.detector != "dlib" || f.confidence >= kNewDlibTrackConfidence; }

bool same_face(const cv::Rect& a, const cv::Rect& b) {
  if (iou(a, b) > 0.3) return true;
  const cv::Point2d d = centre(a) - centre(b);
  const double size = std::max(a.width, b.width);
  return std::hypot(d.x, d.y) < 0.6 * size && std::min(a.width, b.width) > 0.5 * size;
}

}  // namespace

ThreadCpuClock::time_point ThreadCpuClock::now() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return time_point(duration(static_cast<rep>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec));
}

std::string classify_attention(double yaw, double pitch, int other_side, const FaceConfig& c,
                               const std::string& previous) {
  const bool turned_to_other = other_side != 0 && std::abs(pitch) <= 30;
  if (turned_to_other && previous == "other" && yaw * other_side >= c.other_keep_yaw) return "other";
  if (std::abs(yaw) <= c.agent_yaw && std::abs(pitch) <= c.agent_pitch) return "agent";
  if (turned_to_other && yaw * other_side >= c.other_yaw) return "other";
  return "away";
}

FaceAnalyzer::FaceAnalyzer(FaceConfig config, std::shared_ptr<const LandmarkModel> landmarks)
    : config_(std::move(config)), detector_(make_detector(config_.detector)), landmarks_(std::move(landmarks)) {}

std::vector<FaceBox> FaceAnalyzer::detect(const cv::Mat& grey, const cv::Rect& region, StageTimes* times, int near_size) {
  const auto t0 = steady::now();
  const cv::Rect roi = region.empty() ? cv::Rect(0, 0, grey.cols, grey.rows) : (region & cv::Rect(0, 0, grey.cols, grey.rows));
  if (roi.width < 20 || roi.height < 20) return {};
  double scale = grey.cols > config_.detect_width ? static_cast<double>(config_.detect_width) / grey.cols : 1.0;
  // Never shrink a wanted face below the detector's window (dlib rescales by itself: window 0).
  const int smallest = near_size > 0 ? static_cast<int>(near_size * 0.6) : config_.min_face;
  const int window = detector_->window();
  scale = window > 0 ? std::max(scale, std::min(1.0, 1.2 * window / std::max(1, smallest))) : 1.0;
  cv::Mat img;
  if (scale < 1.0) cv::resize(grey(roi), img, cv::Size(), scale, scale, cv::INTER_AREA);
  else img = grey(roi);
  const int min_size = std::max(window > 0 ? window : 20, static_cast<int>(std::lround(smallest * scale)));
  const int max_size = near_size > 0 ? static_cast<int>(std::lround(near_size * 2.2 * scale)) : 0;
  std::vector<FaceBox> found = detector_->detect(img, min_size, max_size);
  for (auto& f : found) {
    f.box = cv::Rect(static_cast<int>(std::lround(f.box.x / scale)) + roi.x, static_cast<int>(std::lround(f.box.y / scale)) + roi.y,
                     static_cast<int>(std::lround(f.box.width / scale)), static_cast<int>(std::lround(f.box.height / scale)));
  }
  // Overlapping boxes of one face: keep the most confident.
  std::sort(found.begin(), found.end(), [](const FaceBox& a, const FaceBox& b) { return a.confidence > b.confidence; });
  std::vector<FaceBox> out;
  for (const auto& f : found)
    if (std::none_of(out.begin(), out.end(), [&](const FaceBox& o) { return iou(o.box, f.box) > 0.3; })) out.push_back(f);
  if (times) {
    times->detect += steady::now() - t0;
    ++times->detections;
  }
  return out;
}

FaceAnalysis FaceAnalyzer::fit(const cv::Mat& grey, const FaceBox& box, const CameraModel& camera, const HeadPose* previous,
                               StageTimes* times) const {
  const auto t0 = steady::now();
  FaceAnalysis a;
  a.detection = box;
  a.landmarks = landmarks_->fit_from(grey, box.box, box.detector);
  const auto t1 = steady::now();
  a.pose = estimate_head_pose(a.landmarks, camera, config_.agent_position, previous);
  const cv::Rect b = LandmarkModel::box_of(a.landmarks);
  if (a.pose.valid && b.width > 0 && a.pose.reprojection_error / b.width > config_.max_reprojection) a.pose.valid = false;
  if (times) {
    times->landmarks += t1 - t0;
    times->pose += steady::now() - t1;
    ++times->fits;
  }
  return a;
}

std::vector<FaceAnalysis> FaceAnalyzer::analyze(const cv::Mat& bgr) {
  cv::Mat grey;
  if (bgr.channels() == 3) cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  else grey = bgr;
  const CameraModel camera = CameraModel::from_fov(grey.size(), config_.horizontal_fov);
  std::vector<FaceAnalysis> out;
  for (const auto& box : detect(grey, cv::Rect())) out.push_back(fit(grey, box, camera));
  std::sort(out.begin(), out.end(),
            [](const FaceAnalysis& a, const FaceAnalysis& b) { return a.detection.box.area() > b.detection.box.area(); });
  return out;
}

FaceTracker::FaceTracker(std::string camera, std::vector<UserArea> areas, FaceConfig config,
                         std::shared_ptr<const LandmarkModel> landmarks)
    : camera_(std::move(camera)), areas_(std::move(areas)), analyzer_(std::move(config), std::move(landmarks)) {
  for (const auto& a : areas_) {
    const cv::Rect r(a.rect.x, a.rect.y, a.rect.width, a.rect.height);
    region_ = region_.empty() ? r : (region_ | r);
  }
}

std::vector<cv::Rect> FaceTracker::search_regions(bool everywhere) const {
  if (everywhere || tracks_.empty()) return {region_};
  // One visitor per user area: an area whose face is tracked needs no search for a new one (the
  // full search now and then still finds a second face there).
  std::vector<cv::Rect> out;
  const int pad = analyzer_.config().min_face;  // a face on the border between two areas
  for (const auto& a : areas_) {
    if (std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.area == a.name && t.confirmations >= 2; }))
      continue;
    out.emplace_back(a.rect.x - pad, a.rect.y - pad, a.rect.width + 2 * pad, a.rect.height + 2 * pad);
  }
  if (out.size() == areas_.size()) return {region_};
  return out;
}

std::string FaceTracker::area_of(const cv::Rect& box) const {
  const cv::Point2d c = centre(box);
  for (const auto& a : areas_)
    if (c.x >= a.rect.x && c.x < a.rect.x + a.rect.width && c.y >= a.rect.y && c.y < a.rect.y + a.rect.height) return a.name;
  return "";
}

void FaceTracker::update_attention(Track& t, const std::vector<std::string>& occupied) const {
  // Where the other visitor is: another face in another area, else another area with motion in it.
  int side = 0;
  const double x = centre(t.box).x;
  for (const auto& o : tracks_) {
    if (o.id == t.id || o.confirmations < 2 || o.area == t.area) continue;
    side = centre(o.box).x > x ? 1 : -1;
    break;
  }
  if (side == 0) {
    for (const auto& a : areas_) {
      if (a.name == t.area || std::find(occupied.begin(), occupied.end(), a.name) == occupied.end()) continue;
      side = a.rect.x + a.rect.width / 2.0 > x ? 1 : -1;
      break;
    }
  }
  const FaceConfig& c = analyzer_.config();
  t.attention = classify_attention(t.yaw, t.pitch, side, c, t.attention);
  t.frontal = std::abs(t.yaw) <= c.agent_yaw && std::abs(t.pitch) <= c.agent_pitch;
}

std::vector<FaceOrientation> FaceTracker::process(const cv::Mat& bgr, TimePoint time, const std::vector<std::string>& occupied) {
  cv::Mat grey;
  if (bgr.channels() == 3) cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  else grey = bgr;
  const CameraModel camera = CameraModel::from_fov(grey.size(), analyzer_.config().horizontal_fov);
  const FaceConfig& c = analyzer_.config();
  const double a = c.smoothing;

  auto refresh = [&](Track& t, const FaceAnalysis& f, bool reset) {
    t.landmarks = f.landmarks;
    const cv::Rect b = LandmarkModel::box_of(f.landmarks);
    // Between detections the box follows the landmarks but keeps the detected size: a fit that
    // shrinks or grows the box a little each frame would otherwise run away.
    if (reset || t.size <= 0) t.size = b.width;
    else t.size = 0.9 * t.size + 0.1 * b.width;
    const cv::Point2d c = centre(b);
    const int side = static_cast<int>(std::lround(t.size));
    t.box = cv::Rect(static_cast<int>(std::lround(c.x - side / 2.0)), static_cast<int>(std::lround(c.y - side / 2.0)), side, side);
    if (!f.pose.valid) return false;
    t.pose = f.pose;
    if (reset) {
      t.yaw = f.pose.yaw;
      t.pitch = f.pose.pitch;
      t.roll = f.pose.roll;
    } else {
      t.yaw = a * f.pose.yaw + (1 - a) * t.yaw;
      t.pitch = a * f.pose.pitch + (1 - a) * t.pitch;
      t.roll = a * f.pose.roll + (1 - a) * t.roll;
    }
    return true;
  };

  // Follow every track: look for its face again near where it was (a small region, cheap), and
  // fit the landmarks there; when the detector misses it, the landmarks alone carry it for a while.
  std::vector<bool> keep(tracks_.size(), true);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const cv::Point2d before = centre(t.box);
    const cv::Point shift(static_cast<int>(std::lround(t.velocity.x)), static_cast<int>(std::lround(t.velocity.y)));
    const cv::Rect predicted = t.box + shift;
    const int margin = std::max(8, predicted.width);
    const cv::Rect roi(predicted.x - margin, predicted.y - margin, predicted.width + 2 * margin, predicted.height + 2 * margin);
    std::vector<FaceBox> near = analyzer_.detect(grey, roi, &times_, predicted.width);
    const FaceBox* best = nullptr;
    double best_d = 1e9;
    for (const auto& f : near) {
      const cv::Point2d d = centre(f.box) - centre(predicted);
      const double dist = std::hypot(d.x, d.y);
      if (dist < best_d && f.box.width > 0.5 * predicted.width && f.box.width < 2.0 * predicted.width) {
        best = &f;
        best_d = dist;
      }
    }
    const Track saved = t;
    bool ok = false;
    if (best) {
      const FaceAnalysis f = analyzer_.fit(grey, *best, camera, &t.pose, &times_);
      t.size = 0;
      ok = refresh(t, f, false);
      if (ok) {
        t.last_confirmed = time;
        ++t.confirmations;
        t.confidence = best->confidence;
      }
    } else {
      const FaceAnalysis f = analyzer_.fit(grey, FaceBox{predicted, t.confidence, "dlib"}, camera, &t.pose, &times_);
      ok = refresh(t, f, false);
    }
    if (!ok) {
      // No believable pose here: hold the track where it was until a detection says more.
      t = saved;
      t.velocity = cv::Point2d();
      continue;
    }
    t.velocity = 0.5 * t.velocity + 0.5 * (centre(t.box) - before);
  }
  const bool detect_now = tracks_.empty() ? frame_ % 2 == 0 : frame_ % std::max(1, c.detect_every) == 0;
  ++frame_;
  if (detect_now) {
    std::vector<FaceBox> found;
    const bool everywhere = searches_++ % std::max(1, c.search_tracked_every) == 0;
    for (const cv::Rect& r : search_regions(everywhere)) {
      auto more = analyzer_.detect(grey, r, &times_);
      found.insert(found.end(), more.begin(), more.end());
    }
    std::vector<bool> used(found.size(), false);
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      for (std::size_t j = 0; j < found.size(); ++j) {
        if (used[j]) continue;
        if (!same_face(tracks_[i].box, found[j].box)) continue;
        used[j] = true;
        break;
      }
    }
    for (std::size_t j = 0; j < found.size(); ++j) {
      if (used[j] || !may_start_track(found[j])) continue;
      Track t;
      const FaceAnalysis f = analyzer_.fit(grey, found[j], camera, nullptr, &times_);
      if (!refresh(t, f, true)) continue;
      t.id = next_id_++;
      t.confidence = found[j].confidence;
      t.first_seen = t.last_confirmed = time;
      t.confirmations = 1;
      tracks_.push_back(t);
      keep.push_back(true);
    }
  }
  std::vector<Track> alive;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (!keep[i] || time - t.last_confirmed > c.lose_after) continue;
    if (t.box.width < 8 || (t.box & cv::Rect(0, 0, grey.cols, grey.rows)).area() < t.box.area() / 2) continue;
    // Two tracks on one face: the older stays.
    if (std::any_of(alive.begin(), alive.end(), [&](const Track& o) { return iou(o.box, t.box) > 0.4; })) continue;
    alive.push_back(t);
  }
  tracks_ = std::move(alive);

  std::vector<FaceOrientation> out;
  for (auto& t : tracks_) {
    t.area = area_of(t.box);
    update_attention(t, occupied);
    if (t.confirmations < 2) continue;  // a single detection may be a false one: wait for the next
    FaceOrientation m;
    m.camera = camera_;
    m.track = t.id;
    m.area = t.area;
    m.x = t.box.x;
    m.y = t.box.y;
    m.width = t.box.width;
    m.height = t.box.height;
    m.yaw = t.yaw;
    m.pitch = t.pitch;
    m.roll = t.roll;
    m.frontal = t.frontal;
    m.attention = t.attention;
    m.confidence = t.confidence;
    out.push_back(m);
  }
  return out;
}

}  // namespace dubravka::perception
