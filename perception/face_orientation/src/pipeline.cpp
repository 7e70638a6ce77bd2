#include "dubravka/perception/pipeline.hpp"

#include <chrono>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"

namespace dubravka::perception {
namespace {

using steady = ThreadCpuClock;

std::vector<std::string> names(const std::vector<UserArea>& areas) {
  std::vector<std::string> out;
  for (const auto& a : areas) out.push_back(a.name);
  return out;
}

}  // namespace

PerceptionPipeline::PerceptionPipeline(std::string camera, std::vector<UserArea> areas, PipelineConfig config,
                                       std::shared_ptr<const LandmarkModel> landmarks)
    : camera_(std::move(camera)),
      areas_(std::move(areas)),
      config_(std::move(config)),
      motion_(camera_, areas_, config_.motion),
      fusion_(names(areas_), config_.fusion) {
  if (config_.faces) {
    if (!landmarks) landmarks = std::make_shared<const LandmarkModel>();
    faces_ = std::make_unique<FaceTracker>(camera_, areas_, config_.face, std::move(landmarks));
  }
}

PipelineOutput PerceptionPipeline::process(const cv::Mat& bgr, TimePoint time) {
  PipelineOutput out;
  const auto t0 = steady::now();
  last_motion_ = motion_.process(bgr, time);
  out.motion = motion_.to_messages(last_motion_);
  const auto t1 = steady::now();
  StageTimes before;
  if (faces_ && !bgr.empty() && !motion_.dark()) {
    before = faces_->times();
    std::vector<std::string> occupied;
    for (const auto& m : last_motion_)
      if (m.present) occupied.push_back(m.area);
    out.faces = faces_->process(bgr, time, occupied);
    // A tracked face is somebody alive: the motion detector never takes her into its background.
    for (const auto& f : out.faces) motion_.keep_alive(f.area, time);
  }
  const auto t2 = steady::now();
  // While the picture is black the faces are unknown, not gone: fusion holds what it had.
  fusion_.set_frame_width(bgr.cols);
  if (!motion_.dark()) out.users = fusion_.update(time, out.motion, out.faces);
  const auto t3 = steady::now();
  std::lock_guard lock(times_mutex_);
  ++times_.frames;
  times_.motion += t1 - t0;
  times_.fusion += t3 - t2;
  if (faces_) {
    const StageTimes& now = faces_->times();
    times_.detect += now.detect - before.detect;
    times_.landmarks += now.landmarks - before.landmarks;
    times_.pose += now.pose - before.pose;
    times_.detections += now.detections - before.detections;
    times_.fits += now.fits - before.fits;
  }
  return out;
}

PipelineTimes PerceptionPipeline::times() const {
  std::lock_guard lock(times_mutex_);
  return times_;
}

void PerceptionPipeline::publish(const PipelineOutput& output, TimePoint origin, Bus& bus, const Clock& clock) const {
  for (const auto& m : output.motion) bus.publish(make_message(m, "motion." + camera_, origin, clock));
  for (const auto& f : output.faces) bus.publish(make_message(f, "faces." + camera_, origin, clock));
  for (const auto& u : output.users) bus.publish(make_message(u, "users." + camera_, origin, clock));
}

Subscription PerceptionPipeline::attach(Bus& bus, const Clock& clock, Delivery delivery) {
  SubscribeOptions options;
  options.name = "perception." + camera_;
  options.delivery = delivery;
  options.capacity = 2;
  options.overflow = Overflow::DropOldest;
  return bus.subscribe(
      std::string(VideoFrame::kType),
      [this, &bus, &clock](const Message& m) {
        const VideoFrame* frame = m.get<VideoFrame>();
        if (!frame || frame->camera != camera_) return;
        publish(process(frame->image, m.origin), m.origin, bus, clock);
      },
      options);
}

void PerceptionPipeline::annotate(cv::Mat& img) const {
  if (img.empty()) return;
  const cv::Mat& fg = motion_.foreground();
  if (!fg.empty()) {
    cv::Mat big;
    cv::resize(fg, big, img.size(), 0, 0, cv::INTER_NEAREST);
    cv::Mat tint(img.size(), img.type(), cv::Scalar(0, 0, 160));
    cv::Mat blended;
    cv::addWeighted(img, 0.7, tint, 0.3, 0, blended);
    blended.copyTo(img, big);
  }
  const Users u = fusion_.state();
  for (std::size_t i = 0; i < areas_.size(); ++i) {
    const Rect& r = areas_[i].rect;
    const bool present = i < u.users.size() && u.users[i].present;
    const cv::Scalar colour = present ? cv::Scalar(0, 220, 0) : cv::Scalar(160, 160, 160);
    cv::rectangle(img, cv::Rect(r.x, r.y, r.width, r.height), colour, 2);
    std::string label = areas_[i].name;
    if (present) label += ": " + (u.users[i].attention.empty() ? std::string("?") : u.users[i].attention);
    cv::putText(img, label, cv::Point(r.x + 4, r.y + r.height - 8), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
  }
  if (faces_) {
    for (const auto& t : faces_->tracks()) {
      const cv::Scalar colour = t.attention == "agent" ? cv::Scalar(0, 255, 255)
                                : t.attention == "other" ? cv::Scalar(255, 160, 0)
                                                         : cv::Scalar(0, 0, 255);
      cv::rectangle(img, t.box, colour, 1);
      for (const auto& p : t.landmarks) cv::circle(img, p, 1, cv::Scalar(255, 255, 255), cv::FILLED);
      // The head's direction as a line from the nose tip.
      const cv::Point2f nose = t.landmarks[30];
      const double len = t.box.width * 0.8;
      const cv::Point2f tip(static_cast<float>(nose.x + len * t.pose.forward[0]), static_cast<float>(nose.y + len * t.pose.forward[1]));
      cv::line(img, nose, tip, colour, 2, cv::LINE_AA);
      char text[96];
      std::snprintf(text, sizeof text, "#%d yaw %+.0f pitch %+.0f %s", t.id, t.yaw, t.pitch, t.attention.c_str());
      cv::putText(img, text, cv::Point(t.box.x, std::max(12, t.box.y - 4)), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
    }
  }
  char text[64];
  std::snprintf(text, sizeof text, "users: %d%s", u.count, motion_.dark() ? "  (no picture)" : "");
  cv::putText(img, text, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace dubravka::perception
