#pragma once
// Which user the agent's gaze is on, from the pose stream's "gaze.yaw_deg" / "gaze.pitch_deg" channels
// (world directions; yaw 0 = her rest forward, +z; positive toward +x, her left), by the rule of
// dubravka/kiosk/gaze_share.hpp. The session check and the timeline call only these.
#include <optional>
#include <string>

#include "dubravka/core/pose.hpp"

namespace dubravka::kiosk {

struct GazeSample {
  double yaw_deg = 0, pitch_deg = 0;
};

// The pose's gaze direction; nullopt when the pose carries no gaze channels.
std::optional<GazeSample> gaze_of(const CharacterPose& pose);

// "left", "right" or "" (on neither user).
std::string gaze_user(const GazeSample& gaze, const Vec3& root_position);

}  // namespace dubravka::kiosk
