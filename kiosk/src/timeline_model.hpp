#pragma once
// The timeline's parts (private to the kiosk library): what the recorder keeps (timeline.cpp), the
// lanes made of it (timeline_lanes.cpp) and the page drawn from the lanes (timeline_html.cpp).
#include <string>
#include <vector>

#include "dubravka/kiosk/timeline.hpp"
#include "session_seen.hpp"

namespace dubravka::kiosk {

struct TimelineRecorder::Data {
  SessionCheck::Seen seen;  // users, speech, lines, poses, behaviours: what the checks read too
  struct Unheard { double t, duration; std::string area, hypothesis; };
  struct State { double t; std::string name; };
  std::vector<Unheard> unrecognized;
  std::vector<State> states;  // dialogue.grammar names: the state the dialogue is in
  double last = 0;
};

// A coloured bar from `from` to `to` seconds; `css` picks its colour, `title` is the hover text.
struct TimelineSpan {
  double from = 0, to = 0;
  std::string css, label, title;
};
// A thin vertical mark (a collision, an instant).
struct TimelineMark {
  double t = 0;
  std::string css, title;
};
struct TimelineLane {
  std::string group;  // "left", "right", "dialogue", "agent", "expected"
  std::string name;   // shown in the label column
  std::string title;  // hover text of the label
  std::vector<TimelineSpan> spans;
  std::vector<TimelineMark> marks;
};

std::vector<TimelineLane> timeline_lanes(const TimelineRecorder::Data& data, const TimelinePage& page, double duration);
std::string timeline_html(const std::vector<TimelineLane>& lanes, const TimelinePage& page, double duration);

// "12.34" (seconds, two decimals) for titles.
std::string seconds_text(double t);

}  // namespace dubravka::kiosk
