#pragma once
// Who is in front of the kiosk: the number of users and each user's state, from motion and faces
// together (thesis ch. 5). Motion says somebody is in an area even when they turn away and the face
// detector loses them; a face says somebody is there even when they stand so still that motion fades.
// A user's attention comes from their face; a user whose face was seen and then lost is "away" (or
// still "other" when they were last turning towards the other visitor). Somebody who stands too far
// back to be at the kiosk is no user but an observer, whom the agent may invite to a free place.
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
  // Near enough to be a user (thesis 5.6: someone watching from the background is an observer, to be
  // invited). With the 60-degree camera: a whole upright figure about 0.7 m across (arms at the sides)
  // some 3.2 m away, or a face box about 0.18 m wide 2.5 m away. Visitors at the kiosk stand about 1.6 m
  // from it (figure 0.40 of the frame's width standing, 0.2 in mid-stride walking in; face 0.10); an
  // observer 3.6 m back: 0.16.
  double near_extent = 0.19;   // the figure's width, share of the frame's width
  double near_face = 0.06;     // a face's width, share of the frame's width
  Duration cut_wait = std::chrono::seconds(1);              // somebody at the picture's side this long is a user
  Duration observer_after = std::chrono::seconds(3);        // far back this long: an observer (a passer crosses sooner)
};

class UserFusion {
 public:
  explicit UserFusion(std::vector<std::string> areas, FusionConfig config = {});

  // The frame's width in pixels, to judge how near a face is (0: every face is near).
  void set_frame_width(int pixels) { frame_width_ = pixels; }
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
    bool near = false;               // the figure there looked near (kept until the area is empty)
    bool cut_valid = false;
    TimePoint cut_since{};
    bool observer = false;           // published: somebody far back, not a user
    bool far_valid = false;
    TimePoint far_since{};
  };
  Users snapshot(const std::string& event, const std::string& area) const;

  std::vector<Area> areas_;
  FusionConfig config_;
  int frame_width_ = 0;
};

}  // namespace dubravka::perception
