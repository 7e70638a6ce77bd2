#pragma once
// Checks a replayed session against its expected.json: what the inputs should have reported
// (situations) and what the agent should have done (actions), each within its time window.
//   situations: "arrival" / "departure" {area}: an input.users event for that area in the window;
//               "users" {count}: every input.users message in the window has that count (and there is
//               at least one reading of the count, from before or inside the window);
//               "speech" {area}: voice activity starting on that area in the window;
//               "recognized" {area, text?}: speech recognized from that area (containing text) in it;
//               "collision": a speech collision in the window.
//   actions:    "utterance" {addressee?, contains?, state?}: the agent said such a line in the window.
// Messages are gathered while the session replays (attach before replaying).
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct CheckResult {
  const Expectation* expectation = nullptr;
  bool met = false;
  std::string detail;  // what was seen instead, when not met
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

// "expected.json:12: arrival left 2.0-3.5 s: met" lines; returns the number not met.
int print_check(const std::vector<CheckResult>& results, std::ostream& out);

}  // namespace dubravka::kiosk
