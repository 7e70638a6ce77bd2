#include "dubravka/perception/user_fusion.hpp"

#include <algorithm>

namespace dubravka::perception {

UserFusion::UserFusion(std::vector<std::string> areas, FusionConfig config) : config_(config) {
  for (auto& name : areas) {
    Area a;
    a.name = std::move(name);
    areas_.push_back(std::move(a));
  }
}

Users UserFusion::snapshot(const std::string& event, const std::string& area) const {
  Users u;
  u.event = event;
  u.area = area;
  for (const auto& a : areas_) {
    u.users.push_back(UserState{a.name, a.present, a.present ? a.attention : "", a.present ? a.track : -1, a.observer && !a.present});
    if (a.present) ++u.count;
  }
  return u;
}

Users UserFusion::state() const { return snapshot("", ""); }

std::vector<Users> UserFusion::update(TimePoint time, const std::vector<MotionArea>& motion,
                                      const std::vector<FaceOrientation>& faces) {
  std::vector<Users> out;
  for (auto& a : areas_) {
    double extent = 0;
    bool cut = false;
    for (const auto& m : motion)
      if (m.area == a.name) {
        a.motion = m.present;
        extent = m.extent;
        cut = m.cut;
      }
    // The area's face: the largest one in it that is near (a face far back belongs to an observer).
    const FaceOrientation* face = nullptr;
    for (const auto& f : faces)
      if (f.area == a.name && f.width >= config_.near_face * frame_width_ && (!face || f.width * f.height > face->width * face->height))
        face = &f;
    if (face) {
      if (!a.face_streak) a.face_first = time;
      a.face_streak = true;
      a.face_last = time;
      a.track = face->track;
      a.last_face_attention = face->attention;
    } else if (a.face_streak && time - a.face_last > config_.face_hold) {
      a.face_streak = false;
    }
    a.face_now = face != nullptr;
    const bool face_holds = a.face_streak && time - a.face_last <= config_.face_hold;
    const bool face_arrives = a.face_streak && time - a.face_first >= config_.face_arrival;

    // Motion makes a user of what is there unless it looks like an upright figure standing far back; a
    // figure walking in off the picture's side counts once what is in view is as wide as a near one
    // (or after cut_wait: somebody standing at the picture's edge).
    const bool far_look = extent > 0 && extent < config_.near_extent;
    if (a.motion && !far_look) a.near = true;
    if (cut) {
      if (!a.cut_valid) a.cut_since = time;
      a.cut_valid = true;
      if (a.motion && time - a.cut_since >= config_.cut_wait) a.near = true;
    } else {
      a.cut_valid = false;
    }
    if (face) a.near = true;
    if (!a.motion && !face_holds) a.near = false;
    const bool motion_user = a.motion && a.near;
    const bool present = a.present ? (motion_user || face_holds) : (motion_user || face_arrives);
    // Somebody there, far back, for a while: an observer (published on each change).
    const bool far = !present && a.motion && !a.near;
    if (far && !a.far_valid) a.far_since = time;
    a.far_valid = far;
    const bool observer = far && time - a.far_since >= config_.observer_after;
    if (observer != a.observer) {
      a.observer = observer;
      if (present == a.present) {
        out.push_back(snapshot("observer", a.name));
        continue;
      }
    }
    if (present != a.present) {
      a.present = present;
      if (present) {
        a.face_seen_since_arrival = a.face_now;
        a.attention = a.face_now ? a.last_face_attention : "";
        a.candidate = a.attention;
        a.candidate_since = time;
        if (!a.face_now) a.track = -1;
        out.push_back(snapshot("arrival", a.name));
      } else {
        a.attention.clear();
        a.candidate.clear();
        a.track = -1;
        a.face_seen_since_arrival = false;
        out.push_back(snapshot("departure", a.name));
      }
      continue;
    }
    if (!a.present) continue;

    // Attention: the face's while it is seen; once lost, "away" (or still "other").
    std::string wanted = a.attention;
    if (a.face_now) {
      a.face_seen_since_arrival = true;
      wanted = a.last_face_attention;
    } else if (a.face_seen_since_arrival && time - a.face_last >= config_.lost_face_grace) {
      wanted = a.last_face_attention == "other" ? "other" : "away";
      a.track = -1;
    }
    if (wanted != a.candidate) {
      a.candidate = wanted;
      a.candidate_since = time;
    }
    // A first attention after "unknown" counts at once; a change must hold a little.
    if (a.candidate != a.attention && (a.attention.empty() || time - a.candidate_since >= config_.attention_hold)) {
      a.attention = a.candidate;
      out.push_back(snapshot("attention", a.name));
    }
  }
  return out;
}

}  // namespace dubravka::perception
