// A visitor cutting in while she speaks (thesis 5.5, step 3: "the agent stops and listens to the user").
//
// Recognition comes only after the visitor has finished (plus the endpointer's end silence), so waiting
// for it means talking over him for his whole question. Voice activity alone would stop her at every
// cough, so she yields once his voice has lasted BusAdapterOptions::barge_in_grace over hers.
//
// The grace was chosen on the author sessions' replays (voice activity spans and what the ASR made of
// them). The adapter learns that a voice has ended ~0.48 s after it did (the endpointer's end silence),
// so a sound counts as long as it lasts plus that: non-speech (coughs, doors, music, a tone, her echo;
// 0.14-0.92 s of voice) was active for at most 1.40 s, questions (1.11-2.83 s of voice) for at least
// 1.60 s; 1.5 s lies between. Answers as short as "yes" need no pause: their result is there 0.5 s after
// them. The first choice, 1.0 s on the voices' own lengths, paused her for a 0.6 s cough in the
// held-out interruption session; that was seen after the choice, not used for it.
//
// The pause is realizer work, asked for in BML over the bus: a high-priority block (it pauses every other
// block, RealActor's high-priority queue) that turns her head to the visitor and waits. His result ends
// it with a block whose bmla:interrupt names it: the paused line then goes on where it stopped, unless
// the answer replaced it first (the engine resumes a replaced line from the sentence that was cut off).
// If no result ever comes the block's own wait ends the pause.
#include <algorithm>

#include <spdlog/spdlog.h>

#include "dubravka/dialogue/bus_adapter.hpp"

namespace dubravka::dialogue {

namespace {
// Longer than the adapter's wait for a result (10 s): the pause outlives no conversation.
constexpr const char* kLongestPause = "12";
}  // namespace

void BusAdapter::pause_for_barge_in() {
  if (!speaks_ || barge_in_grace_ <= Duration::zero() || listening_ || agent_speaking_.empty()) return;
  // Her voice is heard from its first sample: a visitor who was already talking counts from then.
  TimePoint hers = TimePoint::max();
  for (const auto& [block, since] : speech_since_)
    if (agent_speaking_.count(block)) hers = std::min(hers, since);
  if (hers == TimePoint::max()) return;
  const TimePoint now = clock_.now();
  for (const auto& [area, speaking] : talking_) {
    if (!speaking || (area != "left" && area != "right")) continue;
    if (areas_[area].attention == "other") continue;  // side talk: said to the other visitor, not over her
    const auto since = voice_since_.find(area);
    if (since == voice_since_.end() || now - std::max(since->second, hers) < barge_in_grace_) continue;
    listening_ = Listening{"dialogue" + std::to_string(own_blocks_ + 1), area, false};
    send_own_bml("<gazeShift id=\"listen\" target=\"user." + area + "\" influence=\"HEAD\"/><wait id=\"hold\" max-wait=\"" +
                     kLongestPause + "\"/>",
                 BmlPriority::Interrupt, "");
    spdlog::debug("dialogue: the {} visitor speaks over her: she pauses ({})", area, listening_->block);
    return;
  }
}

// His turn is over; the pause ends once nobody else is speaking either (in a collision the other
// visitor may still be): she neither goes on with her line nor answers over a visitor.
void BusAdapter::end_listening(const std::string& area) {
  if (!listening_ || listening_->area != area) return;
  listening_->over = true;
  finish_listening();
}

void BusAdapter::finish_listening() {
  if (!listening_ || !listening_->over || visitor_turn()) return;
  const std::string block = listening_->block;
  listening_.reset();
  send_own_bml("", BmlPriority::Merge,
               " xmlns:bmla=\"http://www.asap-project.org/bmla\" bmla:interrupt=\"" + block + "\"");
}

}  // namespace dubravka::dialogue
