#pragma once
// What the agent was asked to do (output.bml) and when the realizer said it happened
// (realizer.feedback): one entry per behaviour element, shared by the session check and the timeline.
#include <optional>
#include <string>
#include <vector>

#include "dubravka/core/message.hpp"

namespace dubravka::kiosk {

struct BehaviourEvent {
  std::string block, id;
  std::string element;          // "speech", "gaze", "gesture", "head", "face", "locomotion", ...
  std::string target, lexeme;   // the element's target / lexeme attribute ("" when absent)
  double requested = 0;         // when the BML block was sent, seconds from the session start
  std::optional<double> start;  // the realizer's start feedback for it (or the block's start)
  std::optional<double> end;
};

// Where a locomotion target leads: "left", "right" (user.left / user.right), "both" (user, user.both)
// or "home" (anything else: her place, a point of the town).
std::string locomotion_toward(const std::string& target);

class BehaviourTrack {
 public:
  // `t`: the message's time in seconds from the session start. Ignores other message types.
  void add(const Message& m, double t);
  const std::vector<BehaviourEvent>& events() const { return events_; }
  // The time of a block's first speech start / end feedback, when seen.
  std::optional<double> speech_start(const std::string& block) const;
  std::optional<double> speech_end(const std::string& block) const;

 private:
  std::vector<BehaviourEvent> events_;
  struct BlockTimes { std::string block; std::optional<double> start, end; };
  std::vector<BlockTimes> blocks_;
  BlockTimes& block(const std::string& id);
};

}  // namespace dubravka::kiosk
