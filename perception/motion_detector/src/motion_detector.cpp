#include "dubravka/perception/motion_detector.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace dubravka::perception {
namespace {

// Median of a/b over a grid of pixels where `mask` is zero (or everywhere when it is empty).
double median_ratio(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  std::vector<float> r;
  r.reserve(static_cast<std::size_t>(a.total() / 4 + 1));
  for (int y = 0; y < a.rows; y += 2) {
    const float* pa = a.ptr<float>(y);
    const float* pb = b.ptr<float>(y);
    const std::uint8_t* pm = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < a.cols; x += 2) {
      if (pm && pm[x]) continue;
      r.push_back((pa[x] + 4.f) / (pb[x] + 4.f));
    }
  }
  if (r.size() < 16) return 1.0;
  auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return *mid;
}

double median_abs(const cv::Mat& diff) {
  std::vector<float> v;
  v.reserve(diff.total() / 4 + 1);
  for (int y = 0; y < diff.rows; y += 2) {
    const float* p = diff.ptr<float>(y);
    for (int x = 0; x < diff.cols; x += 2) v.push_back(p[x]);
  }
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// How wide the figure standing in an area looks, which says how near it stands (a visitor at the kiosk,
// or someone watching from farther back): the width of the area's largest blob, as a share of the
// frame's width, when it is an upright figure (0 for a squat or wide blob: close up, or no person).
// `cut`: the blob runs off the picture's side (walking in), and the width is that of what is in view.
struct Figure {
  double extent = 0;
  bool cut = false;
};
Figure measure_figure(const cv::Mat& fg, const cv::Rect& rect) {
  const cv::Mat mask = fg(rect);
  if (cv::countNonZero(mask) == 0) return {};
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  if (best == 0) return {};
  const int x = rect.x + stats.at<int>(best, cv::CC_STAT_LEFT), w = stats.at<int>(best, cv::CC_STAT_WIDTH);
  const int h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
  Figure f;
  f.cut = x <= 0 || x + w >= fg.cols;
  if (f.cut || h >= 3 * w / 2) f.extent = static_cast<double>(w) / fg.cols;
  return f;
}

}  // namespace

MotionDetector::MotionDetector(std::string camera, std::vector<UserArea> areas, MotionConfig config)
    : camera_(std::move(camera)), areas_(std::move(areas)), config_(config), state_(areas_.size()) {}

void MotionDetector::relearn() {
  background_.release();
  reference_.release();
  fg_age_.release();
  previous_.release();
}

void MotionDetector::keep_alive(const std::string& area, TimePoint time) {
  for (std::size_t i = 0; i < areas_.size(); ++i) {
    if (areas_[i].name != area) continue;
    state_[i].life_last = time;
    state_[i].life_valid = true;
  }
}

std::vector<MotionArea> MotionDetector::to_messages(const std::vector<AreaMotion>& results) const {
  std::vector<MotionArea> out;
  out.reserve(results.size());
  for (const auto& r : results) out.push_back(MotionArea{camera_, r.area, r.present, r.event, r.activity, r.extent, r.cut});
  return out;
}

std::vector<AreaMotion> MotionDetector::process(const cv::Mat& bgr, TimePoint time) {
  std::vector<AreaMotion> out(areas_.size());
  for (std::size_t i = 0; i < areas_.size(); ++i) {
    out[i].area = areas_[i].name;
    out[i].present = state_[i].present;
  }
  if (bgr.empty()) return out;

  if (bgr.size() != frame_size_) {
    frame_size_ = bgr.size();
    scale_ = bgr.cols > config_.process_width ? static_cast<double>(config_.process_width) / bgr.cols : 1.0;
    const cv::Size small(std::max(1, static_cast<int>(std::lround(bgr.cols * scale_))),
                         std::max(1, static_cast<int>(std::lround(bgr.rows * scale_))));
    for (std::size_t i = 0; i < areas_.size(); ++i) {
      const Rect& r = areas_[i].rect;
      cv::Rect s(static_cast<int>(std::floor(r.x * scale_)), static_cast<int>(std::floor(r.y * scale_)),
                 static_cast<int>(std::ceil(r.width * scale_)), static_cast<int>(std::ceil(r.height * scale_)));
      s &= cv::Rect(0, 0, small.width, small.height);
      if (s.empty()) s = cv::Rect(0, 0, 1, 1);
      state_[i].rect = s;
    }
    relearn();
  }

  cv::Mat grey, small, f;
  if (bgr.channels() == 3) cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  else grey = bgr;
  if (scale_ < 1.0) cv::resize(grey, small, cv::Size(), scale_, scale_, cv::INTER_AREA);
  else small = grey;
  small.convertTo(f, CV_32F);
  if (config_.blur_sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), config_.blur_sigma);

  // No picture: hold every state as it is, and let no time count towards an arrival or departure.
  if (cv::mean(f)[0] < config_.black_level) {
    dark_ = true;
    for (auto& s : state_) s.evidence_since_valid = s.quiet_since_valid = false;
    return out;
  }
  const bool back_from_dark = dark_;
  dark_ = false;

  if (last_time_ != TimePoint{} && time > last_time_) {
    const double dt = to_seconds(time - last_time_);
    if (dt > 0 && dt < 2) fps_estimate_ = 0.9 * fps_estimate_ + 0.1 * (1.0 / dt);
  }
  last_time_ = time;

  if (background_.empty()) {
    background_ = f.clone();
    reference_ = f.clone();
    previous_ = f.clone();
    foreground_ = cv::Mat::zeros(f.size(), CV_8U);
    if (!started_valid_) {
      started_ = time;
      started_valid_ = true;
    }
    return out;
  }

  // Lighting: a global gain between this frame and the background (and the previous frame), measured
  // where nothing was in the foreground, is taken out before comparing.
  const double gain_bg = median_ratio(f, background_, foreground_);
  const double gain_prev = median_ratio(f, previous_, foreground_);
  background_ *= gain_bg;
  reference_ *= gain_bg;
  const bool light_jump = std::abs(gain_prev - 1.0) > config_.light_jump || back_from_dark;

  cv::Mat diff;
  cv::absdiff(f, previous_ * gain_prev, diff);
  const double sigma = median_abs(diff) / 0.6745;
  if (!light_jump) noise_sigma_ = 0.9 * noise_sigma_ + 0.1 * std::max(0.5, sigma);
  const double threshold = std::max(config_.min_threshold, config_.noise_k * noise_sigma_);

  cv::Mat moving;
  if (light_jump) moving = cv::Mat::zeros(f.size(), CV_8U);
  else cv::compare(diff, threshold, moving, cv::CMP_GT);

  cv::Mat bgdiff, fg;
  cv::absdiff(f, background_, bgdiff);
  // Where something still was taken into the background and has gone again (the bag picked up), the
  // picture looks like the empty reference once more: that is the background again, not an arrival.
  cv::Mat refdiff, apart, back;
  cv::absdiff(background_, reference_, refdiff);
  cv::compare(refdiff, threshold, apart, cv::CMP_GT);
  if (cv::countNonZero(apart) > 0) {
    cv::absdiff(f, reference_, refdiff);
    cv::compare(refdiff, threshold, back, cv::CMP_LE);
    cv::bitwise_and(back, apart, back);
    reference_.copyTo(background_, back);
    bgdiff.setTo(0, back);
  }
  cv::compare(bgdiff, threshold, fg, cv::CMP_GT);
  // Signs of life before the opening takes out thin lines: a visitor standing for minutes still sways
  // and turns her head by a pixel or two; a bag put down does not.
  for (auto& s : state_) {
    if (cv::countNonZero(moving(s.rect)) >= config_.life_pixels) {
      s.life_last = time;
      s.life_valid = true;
    }
  }
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::morphologyEx(fg, fg, cv::MORPH_OPEN, kernel);
  cv::morphologyEx(moving, moving, cv::MORPH_OPEN, kernel);

  // Minimum blob size: a share of the smallest area.
  int smallest = f.rows * f.cols;
  for (const auto& s : state_) smallest = std::min(smallest, s.rect.area());
  const int min_blob = std::max(2, static_cast<int>(config_.min_blob * smallest));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) keep[static_cast<std::size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_blob;
  for (int y = 0; y < fg.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* p = fg.ptr<std::uint8_t>(y);
    for (int x = 0; x < fg.cols; ++x) p[x] = keep[static_cast<std::size_t>(l[x])] ? 255 : 0;
  }
  foreground_ = fg;

  const bool warm = time - started_ >= config_.warmup;
  for (std::size_t i = 0; i < areas_.size(); ++i) {
    AreaState& s = state_[i];
    const double pixels = std::max(1, s.rect.area());
    out[i].occupied = cv::countNonZero(fg(s.rect)) / pixels;
    out[i].activity = cv::countNonZero(moving(s.rect)) / pixels;
    const Figure figure = measure_figure(fg, s.rect);
    out[i].extent = figure.extent;
    out[i].cut = figure.cut;
    if (!s.present) {
      const bool evidence = out[i].occupied >= config_.enter_share || out[i].activity >= config_.enter_activity;
      if (evidence) {
        if (!s.evidence_since_valid) {
          s.evidence_since = time;
          s.evidence_since_valid = true;
        }
        if (warm && time - s.evidence_since >= config_.arrive_after) {
          s.present = true;
          s.level = out[i].occupied;
          s.quiet_since_valid = false;
          out[i].event = "arrival";
        }
      } else {
        s.evidence_since_valid = false;
      }
    } else {
      // Somebody stays while they cover a fair part of what they covered while there: walking out,
      // the share falls and the departure comes while the last of them crosses the area's edge.
      const bool keep_present = out[i].occupied > std::max(config_.exit_share, config_.exit_relative * s.level);
      if (keep_present) {
        const double alpha = 1.0 / (2.0 * std::max(1.0, fps_estimate_));  // about two seconds' memory
        s.level = (1 - alpha) * s.level + alpha * out[i].occupied;
      }
      if (!keep_present) {
        if (!s.quiet_since_valid) {
          s.quiet_since = time;
          s.quiet_since_valid = true;
        }
        if (time - s.quiet_since >= config_.depart_after) {
          s.present = false;
          s.evidence_since_valid = false;
          out[i].event = "departure";
        }
      } else {
        s.quiet_since_valid = false;
      }
    }
    out[i].present = s.present;
  }

  // Learn the background quickly where nothing is, and not at all under what is there nor anywhere in
  // an occupied area: a visitor standing still for minutes would otherwise seep into the background
  // (pixels that come within the threshold are learnt, and then all of her) and leave a ghost when she
  // goes. An occupied area keeps the background it had while empty, up to the global gain.
  cv::Mat grown;
  cv::dilate(fg, grown, kernel, cv::Point(-1, -1), 2);
  cv::Mat free_mask;
  cv::bitwise_not(grown, free_mask);
  cv::Mat learn = free_mask.clone();
  for (const auto& s : state_)
    if (s.present) learn(s.rect).setTo(0);
  cv::accumulateWeighted(f, background_, config_.background_rate, learn);
  // The empty reference follows the background where the two agree (slow changes of the scene), not
  // where a still object was absorbed.
  cv::Mat agree;
  cv::absdiff(background_, reference_, refdiff);
  cv::compare(refdiff, threshold, agree, cv::CMP_LE);
  cv::bitwise_and(agree, learn, agree);
  cv::accumulateWeighted(f, reference_, config_.background_rate, agree);
  // What stays in the foreground longer than absorb_time becomes background at once (a bag put down, a
  // moved chair), but only where no area it lies in showed a sign of life meanwhile: a visitor is never
  // absorbed, however long she stands.
  const double dt = 1.0 / std::max(1.0, fps_estimate_);
  if (fg_age_.size() != f.size()) fg_age_ = cv::Mat::zeros(f.size(), CV_32F);
  cv::add(fg_age_, cv::Scalar(dt), fg_age_, grown);
  fg_age_.setTo(0, free_mask);
  cv::Mat settled;
  cv::compare(fg_age_, to_seconds(config_.absorb_time), settled, cv::CMP_GT);
  for (const auto& s : state_)
    if (s.life_valid && time - s.life_last < config_.absorb_time) settled(s.rect).setTo(0);
  if (cv::countNonZero(settled) > 0) {
    f.copyTo(background_, settled);
    fg_age_.setTo(0, settled);
  }
  previous_ = f;
  return out;
}

}  // namespace dubravka::perception
