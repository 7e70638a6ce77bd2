// The timeline's lanes from what the recorder kept: per user, the dialogue, the agent, the expectations.
#include <algorithm>
#include <map>
#include <set>

#include "timeline_model.hpp"

namespace dubravka::kiosk {
namespace {

using Data = TimelineRecorder::Data;
constexpr double kMaxHold = 0.5;  // a pose sample stands for at most this long

std::string window_text(double a, double b) { return seconds_text(a) + "–" + seconds_text(b) + " s"; }

std::vector<std::string> areas_of(const Data& d) {
  std::set<std::string> found;
  for (const auto& u : d.seen.users)
    for (const auto& user : u.users.users) found.insert(user.area);
  for (const auto& a : d.seen.activity) found.insert(a.area);
  for (const auto& w : d.seen.recognized) found.insert(w.area);
  for (const auto& w : d.unrecognized) found.insert(w.area);
  found.erase("");
  std::vector<std::string> order;
  for (const char* known : {"left", "right"})
    if (found.erase(known)) order.push_back(known);
  order.insert(order.end(), found.begin(), found.end());
  return order;
}

TimelineLane presence(const Data& d, const std::string& area, double duration) {
  TimelineLane lane{area, area + " · presence", "presence and attention of the " + area + " user (input.users)", {}, {}};
  std::string open;  // "" absent, else the attention ("unknown" when no face is seen)
  double since = 0;
  auto close = [&](double t) {
    if (!open.empty() && t > since)
      lane.spans.push_back({since, t, "present-" + open, open == "unknown" ? "present" : open,
                            area + " present, attention " + open + ", " + window_text(since, t)});
  };
  for (const auto& u : d.seen.users) {
    std::string now;
    for (const auto& user : u.users.users)
      if (user.area == area && user.present) now = user.attention.empty() ? "unknown" : user.attention;
    if (now == open) continue;
    close(u.t);
    open = now;
    since = u.t;
  }
  close(duration);
  return lane;
}

TimelineLane voice(const Data& d, const std::string& area, double duration) {
  TimelineLane lane{area, area + " · voice", "voice activity on the " + area + " microphone; black marks: collisions", {}, {}};
  std::optional<double> since;
  for (const auto& a : d.seen.activity) {
    if (a.area != area) continue;
    if (a.speaking && !since) since = a.t;
    if (!a.speaking && since) {
      lane.spans.push_back({*since, a.t, "voice", "", area + " speaking " + window_text(*since, a.t)});
      since.reset();
    }
  }
  if (since) lane.spans.push_back({*since, duration, "voice", "", area + " speaking from " + seconds_text(*since) + " s"});
  for (double t : d.seen.collisions) lane.marks.push_back({t, "collision", "speech collision at " + seconds_text(t) + " s"});
  return lane;
}

TimelineLane words(const Data& d, const std::string& area) {
  TimelineLane lane{area, area + " · words", "what the recognizer understood from the " + area + " user", {}, {}};
  for (const auto& w : d.seen.recognized)
    if (w.area == area)
      lane.spans.push_back({w.t, w.t + std::max(w.duration, 0.3), "words", w.text,
                            "recognized '" + w.text + "', " + window_text(w.t, w.t + w.duration)});
  for (const auto& w : d.unrecognized)
    if (w.area == area)
      lane.spans.push_back({w.t, w.t + std::max(w.duration, 0.3), "unheard", "?",
                            "speech not understood" + (w.hypothesis.empty() ? "" : " (heard '" + w.hypothesis + "')") + " at " +
                                seconds_text(w.t) + " s"});
  return lane;
}

TimelineLane states(const Data& d, double duration) {
  TimelineLane lane{"dialogue", "dialogue · state", "the dialogue state (from the grammar it publishes on each change)", {}, {}};
  std::vector<Data::State> list = d.states;
  if (list.empty())  // no grammar messages: the states the lines were said in
    for (const auto& s : d.seen.said)
      if (list.empty() || list.back().name != s.u.state) list.push_back({s.t, s.u.state});
  for (std::size_t i = 0; i < list.size(); ++i) {
    const double to = i + 1 < list.size() ? list[i + 1].t : duration;
    lane.spans.push_back({list[i].t, to, i % 2 ? "state-b" : "state-a", list[i].name,
                          "state " + list[i].name + ", " + window_text(list[i].t, to)});
  }
  return lane;
}

TimelineLane lines(const Data& d) {
  TimelineLane lane{"agent", "agent · says", "the agent's lines, from the first audio sample, coloured by addressee", {}, {}};
  for (const auto& s : d.seen.said) {
    // The bar runs while she speaks it: from the realizer's speech start when it reports a later one
    // (a queued line), to its speech end.
    double start = s.t;
    if (auto b = d.seen.behaviours.speech_start(s.u.bml_id); b && *b > s.t + 0.05) start = *b;
    double end = start + 0.06 * static_cast<double>(std::max<std::size_t>(s.u.text.size(), 5));  // about 16 characters a second
    if (auto e = d.seen.behaviours.speech_end(s.u.bml_id); e && *e > start) end = *e;
    std::string title = "to " + s.u.addressee + ", " + window_text(start, end) +
                        " (" + (start > s.t ? "decided at " + seconds_text(s.t) + " s, " : std::string()) + "state " + s.u.state +
                        ", block " + s.u.bml_id + "): " + (s.u.text.empty() ? "(an empty line)" : s.u.text);
    lane.spans.push_back({start, end, "to-" + (s.u.addressee.empty() ? std::string("none") : s.u.addressee),
                          "→" + s.u.addressee + ": " + (s.u.text.empty() ? "(empty)" : s.u.text), title});
  }
  return lane;
}

// Behaviours of the given elements: from their start feedback to their end (or a default length).
TimelineLane behaviours(const Data& d, const std::string& name, const std::set<std::string>& elements, double fallback) {
  TimelineLane lane{"agent", "agent · " + name, name + " behaviours the realizer started (output.bml and its feedback)", {}, {}};
  for (const auto& b : d.seen.behaviours.events()) {
    if (!elements.count(b.element) || !b.start) continue;
    const double end = b.end && *b.end > *b.start ? *b.end : *b.start + fallback;
    std::string what = b.lexeme.empty() ? b.element : b.lexeme;
    std::string css = "behaviour";
    if (b.element == "gaze") {
      what = b.target.rfind("user.", 0) == 0 ? b.target.substr(5) : b.target;
      css = what == "left" ? "gaze-left" : what == "right" ? "gaze-right" : "gaze-other";
    } else if (b.element == "locomotion") {
      what = "walk → " + locomotion_toward(b.target);
      css = "walk";
    } else if (b.element.rfind("face", 0) == 0) {
      css = "face";
    }
    lane.spans.push_back({*b.start, end, css, what,
                          b.element + " " + b.id + " (" + what + (b.target.empty() ? "" : ", target " + b.target) + "), block " + b.block +
                              ", " + window_text(*b.start, end)});
  }
  return lane;
}

// The pose stream: where her gaze is (gaze channels) and when she walks (root movement).
void pose_lanes(const Data& d, std::vector<TimelineLane>& lanes) {
  const auto& poses = d.seen.poses;
  TimelineLane gaze{"agent", "agent · gaze (pose)", "which user her eyes are on, from the pose stream's gaze channels", {}, {}};
  TimelineLane walk{"agent", "agent · walking (pose)", "when her root moves faster than 0.1 m/s (pose stream)", {}, {}};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double next = i + 1 < poses.size() ? std::min(poses[i + 1].t, poses[i].t + kMaxHold) : poses[i].t + kMaxHold;
    if (poses[i].gaze) {
      std::string on = gaze_user(*poses[i].gaze, poses[i].root);
      const std::string css = on.empty() ? "gaze-none" : "gaze-" + on;
      if (!gaze.spans.empty() && gaze.spans.back().css == css && gaze.spans.back().to >= poses[i].t - 1e-6) gaze.spans.back().to = next;
      else gaze.spans.push_back({poses[i].t, next, css, on.empty() ? "" : on, ""});
    }
    if (i + 1 < poses.size() && poses[i + 1].t > poses[i].t) {
      const Vec3 &a = poses[i].root, &b = poses[i + 1].root;
      const double speed = std::hypot(b.x - a.x, b.z - a.z) / (poses[i + 1].t - poses[i].t);
      if (speed > 0.1) {
        if (!walk.spans.empty() && walk.spans.back().to >= poses[i].t - 1e-6) walk.spans.back().to = poses[i + 1].t;
        else walk.spans.push_back({poses[i].t, poses[i + 1].t, "walk", "walking", ""});
      }
    }
  }
  for (auto& s : gaze.spans) s.title = "gaze on " + (s.label.empty() ? std::string("neither user") : s.label) + ", " + window_text(s.from, s.to);
  for (auto& s : walk.spans) s.title = "walking, " + window_text(s.from, s.to);
  if (!gaze.spans.empty()) lanes.push_back(std::move(gaze));
  if (!walk.spans.empty()) lanes.push_back(std::move(walk));
}

bool is_situation(const std::string& what) {
  static const std::set<std::string> kinds = {"arrival", "departure", "users", "speech", "recognized", "attention", "collision"};
  return kinds.count(what) != 0;
}

}  // namespace

std::vector<TimelineLane> timeline_lanes(const Data& d, const TimelinePage& page, double duration) {
  std::vector<TimelineLane> lanes;
  for (const std::string& area : areas_of(d)) {
    lanes.push_back(presence(d, area, duration));
    lanes.push_back(voice(d, area, duration));
    lanes.push_back(words(d, area));
  }
  lanes.push_back(states(d, duration));
  lanes.push_back(lines(d));
  lanes.push_back(behaviours(d, "gaze (BML)", {"gaze", "gazeShift"}, 1.0));
  pose_lanes(d, lanes);
  lanes.push_back(behaviours(d, "gestures", {"gesture", "head", "headDirectionShift", "pointing", "posture", "postureShift"}, 0.8));
  lanes.push_back(behaviours(d, "face", {"face", "faceLexeme", "faceFacs", "faceShift"}, 0.8));
  lanes.push_back(behaviours(d, "locomotion", {"locomotion"}, 2.0));
  for (const CheckResult& r : page.results) {
    const Expectation& e = *r.expectation;
    const double from = to_seconds(e.from), to = to_seconds(e.to);
    const std::string what = describe(e);
    TimelineLane lane{"expected", (is_situation(e.what) ? "seen · " : "done · ") + what,
                      what + " (" + std::filesystem::path(r.file).filename().string() + " line " + std::to_string(e.line) + ")", {}, {}};
    lane.spans.push_back({from, std::max(to, from + 0.05), r.met ? "met" : "unmet", r.met ? "met" : "NOT MET",
                          what + ", " + window_text(from, to) + ": " + (r.met ? "met" : "not met: " + r.detail)});
    lanes.push_back(std::move(lane));
  }
  return lanes;
}

}  // namespace dubravka::kiosk
