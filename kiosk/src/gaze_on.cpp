#include "gaze_on.hpp"

#include <cmath>

namespace dubravka::kiosk {
namespace {
// The realizer's standard user points (realizer/motion/engine.cpp): 0.9 m to either side, 1.6 m ahead,
// eye height. Within this many degrees of a user's direction the gaze counts as on that user.
constexpr double kUserX = 0.9, kUserZ = 1.6;
constexpr double kYawTolerance = 15.0, kPitchTolerance = 25.0;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::optional<GazeSample> gaze_of(const CharacterPose& pose) {
  std::optional<double> yaw, pitch;
  for (const ChannelWeight& c : pose.channels) {
    if (c.channel == "gaze.yaw_deg") yaw = c.weight;
    if (c.channel == "gaze.pitch_deg") pitch = c.weight;
  }
  if (!yaw) return std::nullopt;
  return GazeSample{*yaw, pitch.value_or(0.0)};
}

std::string gaze_user(const GazeSample& gaze, const Vec3& root) {
  if (std::abs(gaze.pitch_deg) > kPitchTolerance) return "";
  // Each user's direction from where she stands now (she may have walked toward one).
  auto yaw_to = [&](double x) { return std::atan2(x - root.x, kUserZ - root.z) * 180.0 / kPi; };
  const double left = yaw_to(kUserX), right = yaw_to(-kUserX);
  const double dl = std::abs(gaze.yaw_deg - left), dr = std::abs(gaze.yaw_deg - right);
  if (dl <= kYawTolerance && dl <= dr) return "left";
  if (dr <= kYawTolerance) return "right";
  return "";
}

}  // namespace dubravka::kiosk
