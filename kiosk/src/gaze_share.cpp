#include "dubravka/kiosk/gaze_share.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "dubravka/core/behaviour_messages.hpp"

namespace dubravka::kiosk {
namespace {

constexpr double kPi = 3.14159265358979323846;
double degrees(double radians) { return radians * 180.0 / kPi; }

// Angle in degrees between the direction (yaw, pitch) and the one from `eye` to `at`.
double off_by(double yaw_deg, double pitch_deg, const Vec3& eye, const Vec3& at) {
  const double dx = at.x - eye.x, dy = at.y - eye.y, dz = at.z - eye.z;
  const double yaw = degrees(std::atan2(dx, dz)), pitch = degrees(std::atan2(dy, std::hypot(dx, dz)));
  double dyaw = std::fmod(std::abs(yaw_deg - yaw), 360.0);
  if (dyaw > 180.0) dyaw = 360.0 - dyaw;
  return std::hypot(dyaw, pitch_deg - pitch);
}

struct Span {
  TimePoint from, to;
  std::string user;
};

// The poses as spans of time with the user looked at.
std::vector<Span> gaze_spans(const std::vector<Message>& messages, const UserPlaces& places) {
  std::vector<Span> spans;
  for (const Message& m : messages) {
    const auto* pose = m.get<CharacterPose>();
    if (!pose) continue;
    if (!spans.empty()) spans.back().to = std::max(spans.back().from, m.origin);
    spans.push_back({m.origin, m.origin, gazed_user(*pose, places)});
  }
  return spans;
}

double overlap(const std::vector<Span>& spans, TimePoint from, TimePoint to, const std::string& user, double* covered) {
  double on = 0;
  for (const Span& s : spans) {
    const TimePoint a = std::max(s.from, from), b = std::min(s.to, to);
    if (b <= a) continue;
    const double d = to_seconds(b - a);
    if (covered) *covered += d;
    if (s.user == user) on += d;
  }
  return on;
}

}  // namespace

std::string gazed_user(double yaw_deg, double pitch_deg, const Vec3& eye, const UserPlaces& places) {
  const double left = off_by(yaw_deg, pitch_deg, eye, places.left), right = off_by(yaw_deg, pitch_deg, eye, places.right);
  if (std::min(left, right) > places.tolerance_deg) return "";
  return left <= right ? "left" : "right";
}

std::string gazed_user(const CharacterPose& pose, const UserPlaces& places) {
  std::optional<double> yaw, pitch;
  for (const ChannelWeight& c : pose.channels) {
    if (c.channel == "gaze.yaw_deg") yaw = c.weight;
    if (c.channel == "gaze.pitch_deg") pitch = c.weight;
  }
  if (!yaw || !pitch) return "";
  const Vec3 eye{pose.root_position.x, pose.root_position.y + places.eye_height, pose.root_position.z};
  return gazed_user(*yaw, *pitch, eye, places);
}

double gaze_share(const std::vector<Message>& messages, TimePoint from, TimePoint to, const std::string& user,
                  const UserPlaces& places) {
  if (to <= from) return 0.0;
  const double on = overlap(gaze_spans(messages, places), from, to, user, nullptr);
  return on / to_seconds(to - from);
}

SpeakingGaze speaking_gaze(const std::vector<Message>& messages, const UserPlaces& places) {
  // Speech ends by block; a block's end stands in when its speech's end was not reported.
  std::map<std::string, TimePoint> speech_end, block_end;
  for (const Message& m : messages) {
    const auto* f = m.get<RealizerFeedback>();
    if (!f) continue;
    if (f->kind == "syncPointProgress" && f->id == f->block + ":speech1:end") speech_end.emplace(f->block, m.origin);
    if (f->kind == "blockProgress" && f->id == f->block + ":end") block_end.emplace(f->block, m.origin);
  }
  const std::vector<Span> spans = gaze_spans(messages, places);
  SpeakingGaze out;
  for (const Message& m : messages) {
    const auto* u = m.get<Utterance>();
    if (!u || (u->addressee != "left" && u->addressee != "right")) continue;
    std::optional<TimePoint> end;
    if (auto it = speech_end.find(u->bml_id); it != speech_end.end()) end = it->second;
    else if (auto b = block_end.find(u->bml_id); b != block_end.end()) end = b->second;
    if (!end || *end <= m.origin) continue;  // still speaking at the session's end
    double covered = 0;
    const double on = overlap(spans, m.origin, *end, u->addressee, &covered);
    if (covered <= 0) continue;
    ++out.utterances;
    out.speaking_s += covered;
    out.on_addressee_s += on;
  }
  return out;
}

}  // namespace dubravka::kiosk
