#pragma once
// What a session check gathers from the bus while a session replays (private to the kiosk library).
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "behaviour_track.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/kiosk/session_check.hpp"
#include "gaze_on.hpp"

namespace dubravka::kiosk {

struct SessionCheck::Seen {
  TimePoint start;
  std::mutex mutex;
  struct UserEvent { double t; Users users; };
  struct Speech { double t; std::string area; bool speaking; };
  struct Words { double t; std::string area, text; double duration; };
  struct Said { double t; Utterance u; };
  struct PoseSample { double t; std::optional<GazeSample> gaze; Vec3 root; };
  std::vector<UserEvent> users;
  std::vector<Speech> activity;
  std::vector<Words> recognized;
  std::vector<double> collisions;
  std::vector<Said> said;
  std::vector<PoseSample> poses;
  BehaviourTrack behaviours;
  double at(const Message& m) const { return to_seconds(m.origin - start); }
  void add(const Message& m);  // takes what the checks need, ignores the rest
};

// The action checks (session_check_actions.cpp): `r` is filled with met and detail.
void check_action(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r);

// Shared helpers of the two files.
std::string attr(const Expectation& e, const char* key);
std::string times(const std::vector<double>& ts);
inline bool in_window(const Expectation& e, double t) { return t >= to_seconds(e.from) && t <= to_seconds(e.to); }

}  // namespace dubravka::kiosk
