// Looks away and the conversation's states: when a look away is heard (thesis 5.3.1), and a look away
// no state answered heard again by the next one.
#include <string>
#include <vector>

#include "engine_impl.hpp"

namespace dubravka::dialogue {
namespace {

InputEvent look_away_event(const std::string& area, TimePoint at) {
  InputEvent e;
  e.kind = EventKind::Attention;
  e.area = area;
  e.value = "away";
  e.time = at;
  return e;
}

}  // namespace

// Thesis 5.3.1: on a look away "the agent speaks until the end of the planned utterance" and then asks.
// The look away is heard then, not when it happened, so that a visitor who looked back meanwhile is
// not asked whether she is interested, and the conversation does not change state under the utterance.
void Engine::Impl::hear_deferred_away(TimePoint at, std::vector<Output>& outs) {
  auto areas = std::move(away_deferred);
  away_deferred.clear();
  for (const std::string& area : areas) {
    const bool still = area == "left" ? left_present && left_away : right_present && right_away;
    if (!still || away_heard.count(area)) continue;  // looked back, or spoke to her: she is with her
    run(look_away_event(area, at), outs);
  }
}

// A visitor who looked away while no state had an answer for it is still away when the conversation
// reaches a new state: that state hears it as if it happened now (its "not interested" question),
// once per look away.
void Engine::Impl::reraise_attention(const InputEvent& cause, const std::string& state_before, std::vector<Output>& outs) {
  if (state == state_before || reraising) return;
  for (const char* area : {"left", "right"}) {
    const bool here = area == std::string_view("left") ? left_present && left_away : right_present && right_away;
    if (!here || away_heard.count(area)) continue;
    reraising = true;
    run(look_away_event(area, cause.time), outs);
    reraising = false;
    return;
  }
}

}  // namespace dubravka::dialogue
