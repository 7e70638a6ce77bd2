#pragma once
// Where Dubravka looks, measured from the pose stream: every realizer.pose carries the channels
// "gaze.yaw_deg" and "gaze.pitch_deg" (world direction of her eyes: yaw 0 = +z toward the visitors,
// positive toward +x, the visitor on her left; pitch positive up). A direction is "on" a user when it
// points at that user's head, seen from her eyes, within a tolerance.
#include <string>
#include <vector>

#include "dubravka/core/message.hpp"
#include "dubravka/core/pose.hpp"

namespace dubravka::kiosk {

// The visitors' heads in world coordinates (metres; the kiosk's gaze targets user.left and user.right).
struct UserPlaces {
  Vec3 left{0.9f, 1.65f, 1.6f};
  Vec3 right{-0.9f, 1.65f, 1.6f};
  float eye_height = 1.6f;      // above her root position
  float tolerance_deg = 12.0f;  // the users are about 58 degrees apart from her place
};

// "left", "right" or "" (neither): the user a gaze direction from `eye` is on.
std::string gazed_user(double yaw_deg, double pitch_deg, const Vec3& eye, const UserPlaces& places = {});
// The same for one pose (its gaze channels, from its root position); "" when it has no gaze channels.
std::string gazed_user(const CharacterPose& pose, const UserPlaces& places = {});

// Share of [from, to) that her gaze is on `user` ("left" or "right"), over the realizer.pose messages
// among `messages` (each pose holds from its origin to the next one's). 0 when no pose covers the window.
double gaze_share(const std::vector<Message>& messages, TimePoint from, TimePoint to, const std::string& user,
                  const UserPlaces& places = {});

// Over a session: the time she speaks to one visitor (from each dialogue.utterance's origin, its first
// sample, to its speech's end in realizer.feedback) and how much of it her gaze is on that visitor.
struct SpeakingGaze {
  int utterances = 0;          // utterances to "left" or "right" that were measured
  double speaking_s = 0;
  double on_addressee_s = 0;
  double share() const { return speaking_s > 0 ? on_addressee_s / speaking_s : 0.0; }
};
SpeakingGaze speaking_gaze(const std::vector<Message>& messages, const UserPlaces& places = {});

}  // namespace dubravka::kiosk
