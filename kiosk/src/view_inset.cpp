#include "view_inset.hpp"

#include <opencv2/imgproc.hpp>

#include "dubravka/core/media.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::kiosk {
namespace {

const cv::Scalar kGrey(150, 150, 150), kPresent(90, 200, 90), kSpeaking(40, 40, 230), kAway(60, 60, 220),
    kOther(40, 200, 230), kAgent(90, 220, 90), kWhite(255, 255, 255);

cv::Scalar attention_colour(const std::string& attention) {
  if (attention == "agent") return kAgent;
  if (attention == "other") return kOther;
  if (attention == "away") return kAway;
  return kGrey;
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  cv::putText(img, text, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.33, colour, 1, cv::LINE_AA);
}

}  // namespace

InsetState::InsetState(Bus& bus, std::vector<CameraSpec> cameras, int thumb_width) : thumb_width_(std::max(16, thumb_width)) {
  if (!cameras.empty()) {
    camera_ = cameras.front().id;
    areas_ = cameras.front().areas;
  }
  SubscribeOptions inline_options;
  inline_options.name = "view inset";
  inline_options.delivery = Delivery::Inline;
  subscriptions_.push_back(bus.subscribe(
      std::string(types::kCameraFrame),
      [this](const Message& m) {
        const auto* f = m.get<VideoFrame>();
        if (!f || f->image.empty()) return;
        std::lock_guard lock(mutex_);
        if (camera_.empty()) camera_ = f->camera;
        if (f->camera != camera_) return;
        Shot shot;
        shot.origin = m.origin;
        shot.scale = double(thumb_width_) / f->image.cols;
        cv::resize(f->image, shot.image, cv::Size(thumb_width_, std::max(1, int(f->image.rows * shot.scale + 0.5))), 0, 0,
                   cv::INTER_AREA);
        shots_.push_back(std::move(shot));
      },
      inline_options));
  subscriptions_.push_back(bus.subscribe(
      std::string(types::kFaceOrientation),
      [this](const Message& m) {
        const auto* f = m.get<FaceOrientation>();
        std::lock_guard lock(mutex_);
        if (!f || f->camera != camera_) return;
        // A face belongs to the frame it was seen on (the same origin), normally the newest.
        for (auto it = shots_.rbegin(); it != shots_.rend(); ++it)
          if (it->origin == m.origin) {
            it->faces.push_back(*f);
            return;
          }
      },
      inline_options));
  subscriptions_.push_back(bus.subscribe(
      std::string(types::kUsers),
      [this](const Message& m) {
        if (const auto* u = m.get<Users>()) {
          std::lock_guard lock(mutex_);
          users_.push_back({m.origin, *u});
        }
      },
      inline_options));
  subscriptions_.push_back(bus.subscribe(
      std::string(types::kSpeechActivity),
      [this](const Message& m) {
        if (const auto* s = m.get<SpeechActivity>()) {
          std::lock_guard lock(mutex_);
          speech_.push_back({m.origin, {s->area, s->speaking}});
        }
      },
      inline_options));
}

InsetState::~InsetState() {
  for (auto& s : subscriptions_) s.unsubscribe();
}

void InsetState::draw(cv::Mat& frame, TimePoint t) {
  std::lock_guard lock(mutex_);
  // The newest of each kind at or before t; older ones are no longer needed (t only grows).
  while (shots_.size() > 1 && shots_[1].origin <= t) shots_.pop_front();
  while (users_.size() > 1 && users_[1].origin <= t) users_.pop_front();
  while (!speech_.empty() && speech_.front().origin <= t) {
    speaking_[speech_.front().value.first] = speech_.front().value.second;
    speech_.pop_front();
  }
  const int margin = 6;
  const int w = thumb_width_;
  const int h = !shots_.empty() ? shots_.front().image.rows : w * 3 / 4;
  if (w + 2 * margin > frame.cols || h + 2 * margin > frame.rows) return;
  cv::Mat roi = frame(cv::Rect(frame.cols - w - margin, margin, w, h));
  const bool have_shot = !shots_.empty() && shots_.front().origin <= t;
  const double scale = have_shot ? shots_.front().scale : double(w) / 640.0;
  if (have_shot) shots_.front().image.copyTo(roi);
  else roi.setTo(cv::Scalar(40, 40, 40));
  const Users* users = !users_.empty() && users_.front().origin <= t ? &users_.front().value : nullptr;
  for (const UserArea& area : areas_) {
    bool present = false;
    if (users)
      for (const UserState& u : users->users)
        if (u.area == area.name) present = u.present;
    const bool speaking = speaking_[area.name];
    const cv::Rect r(int(area.rect.x * scale), int(area.rect.y * scale), int(area.rect.width * scale), int(area.rect.height * scale));
    cv::rectangle(roi, r, speaking ? kSpeaking : present ? kPresent : kGrey, speaking ? 2 : 1);
    label(roi, area.name + (speaking ? " speaking" : present ? " here" : ""), r.tl() + cv::Point(3, 10),
          speaking ? kSpeaking : kWhite);
  }
  if (have_shot)
    for (const FaceOrientation& f : shots_.front().faces) {
      const cv::Rect r(int(f.x * scale), int(f.y * scale), std::max(2, int(f.width * scale)), std::max(2, int(f.height * scale)));
      cv::rectangle(roi, r, attention_colour(f.attention), 1);
      label(roi, std::to_string(f.track), r.tl() + cv::Point(0, -2), attention_colour(f.attention));
    }
  cv::rectangle(frame, cv::Rect(frame.cols - w - margin - 1, margin - 1, w + 2, h + 2), kWhite, 1);
}

}  // namespace dubravka::kiosk
