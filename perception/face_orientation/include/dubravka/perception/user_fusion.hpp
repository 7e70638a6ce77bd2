#pragma once
// Who is in front of the kiosk: the number of users and each user's state, from motion and faces
// together (thesis ch. 5). Motion says somebody is in an area even when they turn away and the face
// detector loses them; a face says somebody is there even when they stand so still that motion fades.
// A user's attention comes from their face; a user whose face was seen and then lost is "away" (or
// still "other" when they were last turning towards the other visitor).
#include <string>
#include <vector>

#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/time.hpp"

namespace dubravka::perception {

struct FusionConfig {
  Duration face_hold = std::chrono::milliseconds(200);       // a face keeps its area occupied this long after it is lost
  Duration face_arrival = std::chrono::milliseconds(200);    // a face seen this long makes an arrival without motion
  Duration attention_hold = std::chrono::milliseconds(300);  // a new attention must last this long to count
  Duration lost_face_grace = std::chrono::milliseconds(200); // after losing the face this long: "away"
};

class UserFusion {
 public:
  explicit UserFusion(std::vector<std::string> areas, FusionConfig config = {});

  // Feed one frame's motion (one entry per area) and faces; returns the Users messages to publish,
  // one per change (arrival, departure, attention), each with the full state; usually none.
  std::vector<Users> update(TimePoint time, const std::vector<MotionArea>& motion, const std::vector<FaceOrientation>& faces);
  Users state() const;  // the current picture (event "")

 private:
  struct Area {
    std::string name;
    bool motion = false;
    bool present = false;
    bool face_seen_since_arrival = false;
    bool face_now = false;
    TimePoint face_first{}, face_last{};
    bool face_streak = false;
    int track = -1;
    std::string attention;           // published
    std::string candidate;           // waiting for attention_hold
    TimePoint candidate_since{};
    std::string last_face_attention;
  };
  Users snapshot(const std::string& event, const std::string& area) const;

  std::vector<Area> areas_;
  FusionConfig config_;
};

}  // namespace dubravka::perception
