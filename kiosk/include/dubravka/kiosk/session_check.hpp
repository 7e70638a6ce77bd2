#pragma once
// Checks a replayed session against its expected.json: what the inputs should have reported
// (situations) and what the agent should have done (actions), each within its time window.
//   situations: "arrival" / "departure" {area}: an input.users event for that area in the window;
//               "users" {count}: every input.users message in the window has that count (and there is
//               at least one reading of the count, from before or inside the window);
//               "speech" {area}: voice activity starting on that area in the window;
//               "recognized" {area, text?}: speech recognized from that area (containing text) in it;
//               "attention" {area, attention}: a users reading in the window gives that user that attention;
//               "collision": a speech collision in the window.
//   actions:    "utterance" {addressee?, text_contains? (or contains), state?}: such a line's first audio
//               sample (the dialogue.utterance origin) lies in the window;
//               "no_utterance": no line starts in the window;
//               "gaze" {target, min_share? 0.7}: share of the window her gaze (realizer.pose) is on target;
//               "locomotion" {toward: left|right|home}: she walks that way in the window;
//               "answer_latency" {max_s}: from each end of visitor speech in the window to her next line.
// docs/recording-format.md gives every rule. Messages are gathered while the session replays (attach
// before replaying).
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct CheckResult {
  const Expectation* expectation = nullptr;
  bool met = false;
  std::string detail;  // what was seen instead, when not met
  std::string file;    // the expected.json it comes from
};

class SessionCheck {
 public:
  SessionCheck(Bus& bus, TimePoint session_start);
  ~SessionCheck();
  SessionCheck(const SessionCheck&) = delete;
  SessionCheck& operator=(const SessionCheck&) = delete;

  std::vector<CheckResult> check(const SessionExpectations& expected) const;

  struct Seen;

 private:
  std::unique_ptr<Seen> seen_;
  std::vector<Subscription> subscriptions_;
};

// "arrival left", "gaze left min_share=0.7": an expectation in a few words.
std::string describe(const Expectation& e);

// "expected.json:12: arrival left 2.0-3.5 s: met" lines; returns the number not met.
int print_check(const std::vector<CheckResult>& results, std::ostream& out);

}  // namespace dubravka::kiosk
