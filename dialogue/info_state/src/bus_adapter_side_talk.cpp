// Side talk: the visitors talking to each other (thesis 5.5, step 4), not to her.
//
// In multiparty conversation the addressee of an utterance is read from its speaker's head orientation
// while it is said. Perception gives each user's attention ("agent", "other": the other visitor,
// "away"); voice activity gives when each one spoke. A voice that faced the other visitor for more than
// half of its length was said to him: its recognition result is dropped like an ignored sound (she goes
// on where she was), so a chat line heard as "goodbye" gets no goodbye and a mumble no "please repeat".
// Their turned heads are already attention away, to which the script reacts ("not interested").
//
// Half is the natural cut for "most of it"; on the side_talk_stays session the chat lines face the other
// visitor for all of their length and the questions for none of it, so any share in between separates
// them. A voice with no attention known (no face seen) counts as said to her.
#include <spdlog/spdlog.h>

#include "dubravka/dialogue/bus_adapter.hpp"

namespace dubravka::dialogue {

namespace {
constexpr double kSideTalkShare = 0.5;
}  // namespace

// A user's attention changed (or was repeated): the voice in progress is credited up to now.
void BusAdapter::side_talk_attention(const std::string& area, const std::string& attention, TimePoint origin) {
  auto& a = addressee_[area];
  if (a.open && origin > a.mark) {
    if (areas_[area].attention == "other") a.other += origin - a.mark;
    a.mark = origin;
  }
  areas_[area].attention = attention;
}

void BusAdapter::side_talk_voice(const std::string& area, bool speaking, TimePoint origin) {
  auto& a = addressee_[area];
  if (speaking) {
    a.start = a.mark = origin;
    a.other = Duration::zero();
    a.open = true;
    return;
  }
  if (!a.open) return;
  side_talk_attention(area, areas_[area].attention, std::max(origin, a.mark));
  a.open = false;
  const auto length = origin - a.start;
  const bool side = length > Duration::zero() && static_cast<double>(a.other.count()) > kSideTalkShare * static_cast<double>(length.count());
  a.side.push_back(side);
  while (a.side.size() > 8) a.side.pop_front();  // results that never came
}

// True when the result now come for `area` is of side talk (the oldest ended voice's verdict).
bool BusAdapter::side_talk_result(const std::string& area) {
  auto it = addressee_.find(area);
  if (it == addressee_.end() || it->second.side.empty()) return false;
  const bool side = it->second.side.front();
  it->second.side.pop_front();
  if (side) spdlog::info("dialogue: the {} visitor spoke facing the other visitor: side talk, not answered", area);
  return side;
}

}  // namespace dubravka::dialogue
