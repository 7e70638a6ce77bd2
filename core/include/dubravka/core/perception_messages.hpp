#pragma once
// What perception says about the people in front of the kiosk (issue 7), as plain values so that the
// dialogue reads them without depending on the perception modules.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace dubravka {

// input.motion.area: motion within one user area of one camera, once per processed frame.
struct MotionArea {
  static constexpr std::string_view kType = "input.motion.area";
  std::string camera;
  std::string area;        // "left" or "right"
  bool present = false;    // after hysteresis: someone is in the area
  std::string event;       // "arrival", "departure" or "" (no change on this frame)
  double activity = 0.0;   // share of the area's pixels that moved on this frame, 0..1
  double extent = 0.0;     // width of an upright figure in the area, share of the frame's width (how near
                           // it stands); 0 for nothing or a squat or wide blob (close up, or no person)
  bool cut = false;        // what is there runs off the picture's side (walking in): extent is what is in view
};
void to_json(nlohmann::json& j, const MotionArea& m);
void from_json(const nlohmann::json& j, MotionArea& m);

// input.face.orientation: one tracked face on one frame.
struct FaceOrientation {
  static constexpr std::string_view kType = "input.face.orientation";
  std::string camera;
  int track = 0;             // identity kept while the face is tracked
  std::string area;          // user area the face is in ("left", "right", or "" outside both)
  int x = 0, y = 0, width = 0, height = 0;  // face box in pixels
  double yaw = 0.0;          // degrees, positive: the visitor turns to their left (image right)
  double pitch = 0.0;        // degrees, positive: looking up
  double roll = 0.0;         // degrees
  bool frontal = false;      // facing the kiosk (bearing-corrected yaw and pitch within limits)
  std::string attention;     // "agent", "other" (the other visitor) or "away"
  double confidence = 0.0;   // detector confidence, 0..1
};
void to_json(nlohmann::json& j, const FaceOrientation& f);
void from_json(const nlohmann::json& j, FaceOrientation& f);

// input.users: the fused picture, published whenever it changes (and may be repeated periodically).
struct UserState {
  std::string area;          // "left" or "right"
  bool present = false;
  std::string attention;     // "agent", "other", "away", or "" when unknown (present, no face seen)
  int track = -1;            // face track, -1 when no face is tracked
  bool observer = false;     // not present, but someone stands watching there from farther back
};
struct Users {
  static constexpr std::string_view kType = "input.users";
  int count = 0;                 // visitors present in the user areas
  std::vector<UserState> users;  // one entry per user area, left first
  std::string event;             // what changed: "arrival", "departure", "attention", "observer", or ""
  std::string area;              // the area the event concerns
};
void to_json(nlohmann::json& j, const UserState& u);
void from_json(const nlohmann::json& j, UserState& u);
void to_json(nlohmann::json& j, const Users& u);
void from_json(const nlohmann::json& j, Users& u);

}  // namespace dubravka
