#pragma once
// A block as the scheduler keeps it (internal to the realizer's sources: realizer.cpp, the control API
// in realizer_control.cpp and the body-part conflicts between blocks in realizer_conflicts.cpp).
#include <string>
#include <vector>

#include "dubravka/realizer/realizer.hpp"

namespace dubravka::realizer {

namespace detail {
constexpr double kOverlapTolerance = 0.001;  // behaviours that merely touch do not conflict
constexpr std::size_t kKeepDone = 64;        // finished blocks kept for state() queries

struct Event {
  double local;  // seconds from block start
  int behaviour;
  int sync;
};
}  // namespace detail

struct Realizer::Scheduled {
  PlannedBlock plan;
  std::string character;
  std::uint64_t seq = 0;
  TimePoint submitted;
  TimePoint start;
  double end_local = 0;
  BlockState state = BlockState::Pending;
  bool started = false;
  bool high_priority = false;
  bool silent = false;
  bool user_paused = false;
  std::string suspended_by;  // the high-priority block that paused this one
  TimePoint paused_since;
  bool waiting = false;      // APPEND whose predecessor is paused: start unknown
  bool held = false;         // preplanned: waits for an activation
  bool predicted = false;
  bool chunk = false;              // bmla:chunkAfter: starts at the predecessors' chunk_point()
  std::vector<std::string> after;  // APPEND / APPEND-AFTER / chunkAfter predecessors
  std::vector<detail::Event> events;
  std::size_t next = 0;
  std::vector<char> interrupted;  // per behaviour
  TimePoint ended;

  bool active() const { return state != BlockState::Done; }
  bool paused() const { return user_paused || !suspended_by.empty(); }
  TimePoint at(double local) const { return start + from_seconds(local); }
};

}  // namespace dubravka::realizer
