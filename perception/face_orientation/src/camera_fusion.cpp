#include "dubravka/perception/camera_fusion.hpp"

#include <algorithm>

namespace dubravka::perception {

CameraFusion::CameraFusion(std::vector<std::pair<std::string, std::vector<std::string>>> cameras) {
  std::vector<std::string> names;
  for (auto& [id, areas] : cameras) {
    for (const auto& a : areas)
      if (std::find(names.begin(), names.end(), a) == names.end()) names.push_back(a);
    cameras_.push_back(Camera{id, std::move(areas), true, false, {}});
  }
  // Left first, then right, then any other area in the order the cameras name them.
  std::stable_sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& n) { return n == "left" ? 0 : n == "right" ? 1 : 2; };
    return rank(a) < rank(b);
  });
  for (auto& n : names) fused_.push_back(UserState{n, false, "", -1, false});
}

Users CameraFusion::snapshot(const std::string& event, const std::string& area) const {
  Users u;
  u.event = event;
  u.area = area;
  u.users = fused_;
  for (const auto& s : fused_) u.count += s.present ? 1 : 0;
  return u;
}

Users CameraFusion::state() const { return snapshot("", ""); }

std::vector<std::string> CameraFusion::working() const {
  std::vector<std::string> out;
  for (const auto& c : cameras_)
    if (c.working) out.push_back(c.id);
  return out;
}

std::vector<Users> CameraFusion::update(const std::string& camera, const Users& seen) {
  for (auto& c : cameras_) {
    if (c.id != camera) continue;
    c.seen = true;
    for (const auto& u : seen.users) c.users[u.area] = u;
  }
  return refresh();
}

std::vector<Users> CameraFusion::stopped(const std::string& camera) {
  for (auto& c : cameras_)
    if (c.id == camera) c.working = false;
  return refresh();
}

std::vector<Users> CameraFusion::started(const std::string& camera) {
  for (auto& c : cameras_)
    if (c.id == camera) c.working = true;
  return refresh();
}

std::vector<Users> CameraFusion::refresh() {
  std::vector<Users> out;
  for (auto& f : fused_) {
    bool covered = false, present = false, observer = false;
    const UserState* face = nullptr;   // the first camera with a tracked face there
    const UserState* known = nullptr;  // the first with any attention
    for (const auto& c : cameras_) {
      if (!c.working || !c.seen) continue;
      auto it = c.users.find(f.area);
      if (it == c.users.end()) continue;
      covered = true;
      const UserState& u = it->second;
      observer = observer || u.observer;
      if (!u.present) continue;
      present = true;
      if (!face && u.track >= 0) face = &u;
      if (!known && !u.attention.empty()) known = &u;
    }
    if (!covered) continue;  // nobody working sees it: hold
    UserState next{f.area, present, "", -1, observer && !present};
    if (present) {
      const UserState* from = face ? face : known;
      if (from) {
        next.attention = from->attention;
        next.track = from->track;
      }
      // Attention stays as it was while no camera has a judgement (as one camera's fusion does).
      if (!from && f.present) next.attention = f.attention;
    }
    if (next.present != f.present) {
      f = next;
      out.push_back(snapshot(next.present ? "arrival" : "departure", f.area));
    } else if (next.attention != f.attention) {
      f = next;
      out.push_back(snapshot("attention", f.area));
    } else if (next.observer != f.observer) {
      f = next;
      out.push_back(snapshot("observer", f.area));
    } else {
      f.track = next.track;
    }
  }
  return out;
}

}  // namespace dubravka::perception
