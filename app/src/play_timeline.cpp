// Behaviour spans as strip bars: one lane per behaviour type, labelled with the behaviour's id.
#include <algorithm>

#include "play_session.hpp"

namespace dubravka::app {

render::TimelineView timeline_view(const Realization& r) {
  render::TimelineView view;
  view.duration = r.duration();
  for (const BehaviourSpan& s : r.spans) {
    auto row = std::find(view.rows.begin(), view.rows.end(), s.type);
    if (row == view.rows.end()) row = view.rows.insert(view.rows.end(), s.type);
    view.bars.push_back({int(row - view.rows.begin()), s.start, s.end, s.id});
  }
  return view;
}

}  // namespace dubravka::app
