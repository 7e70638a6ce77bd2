#include "gaze_on.hpp"

#include "dubravka/kiosk/gaze_share.hpp"

namespace dubravka::kiosk {

std::optional<GazeSample> gaze_of(const CharacterPose& pose) {
  std::optional<double> yaw, pitch;
  for (const ChannelWeight& c : pose.channels) {
    if (c.channel == "gaze.yaw_deg") yaw = c.weight;
    if (c.channel == "gaze.pitch_deg") pitch = c.weight;
  }
  if (!yaw) return std::nullopt;
  return GazeSample{*yaw, pitch.value_or(0.0)};
}

// The one rule for "on a user" is gaze_share's (the kiosk's user places, seen from her eyes).
std::string gaze_user(const GazeSample& gaze, const Vec3& root) {
  const UserPlaces places;
  const Vec3 eye{root.x, root.y + places.eye_height, root.z};
  return gazed_user(gaze.yaw_deg, gaze.pitch_deg, eye, places);
}

}  // namespace dubravka::kiosk
