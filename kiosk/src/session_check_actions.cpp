// The agent's actions in expected.json: utterance, no_utterance, gaze, locomotion, answer_latency.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "session_seen.hpp"

namespace dubravka::kiosk {
namespace {


std::string percent(double share) { return std::to_string(static_cast<int>(std::lround(share * 100))) + " %"; }

// A number attribute: the default when absent, nullopt (with `error` set) when it is not a number in range.
std::optional<double> number(const Expectation& e, const char* key, std::optional<double> fallback, double lo, double hi,
                             std::string& error) {
  auto it = e.attributes.find(key);
  if (it == e.attributes.end()) {
    if (!fallback) error = e.what + " needs \"" + key + "\"";
    return fallback;
  }
  if (!it->is_number() || it->get<double>() < lo || it->get<double>() > hi) {
    error = fmt::format("\"{}\" must be a number in [{:.1f}, {:.1f}], not {}", key, lo, hi, it->dump());
    return std::nullopt;
  }
  return it->get<double>();
}

void utterance(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  const std::string addressee = attr(e, "addressee"), state = attr(e, "state");
  const std::string contains = !attr(e, "text_contains").empty() ? attr(e, "text_contains") : attr(e, "contains");
  std::vector<double> ts;
  for (const auto& said : s.said) {
    if (!addressee.empty() && said.u.addressee != addressee) continue;
    if (!contains.empty() && said.u.text.find(contains) == std::string::npos) continue;
    if (!state.empty() && said.u.state != state) continue;
    ts.push_back(said.t);
  }
  r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
  if (!r.met) r.detail = "such lines at " + times(ts) + " (" + std::to_string(s.said.size()) + " lines in all)";
}

void no_utterance(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  std::string said;
  for (const auto& line : s.said)
    if (in_window(e, line.t)) said += fmt::format("{}{:.2f} s to {}: '{}'", said.empty() ? "" : "; ", line.t, line.u.addressee, line.u.text.substr(0, 40));
  r.met = said.empty();
  if (!r.met) r.detail = "said " + said;
}

// The gaze samples hold until the next one, at most this long (a gap in the stream is time unseen).
constexpr double kMaxHold = 0.5;

void gaze(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  const std::string target = attr(e, "target");
  std::string error;
  const auto min_share = number(e, "min_share", 0.7, 0.0, 1.0, error);
  if (target != "left" && target != "right") error = "gaze needs \"target\": \"left\" or \"right\", not '" + target + "'";
  if (!error.empty() || !min_share) {
    r.detail = error;
    return;
  }
  const double from = to_seconds(e.from), to = to_seconds(e.to), length = std::max(to - from, 1e-9);
  std::map<std::string, double> on;  // "left", "right", "" (neither)
  double seen = 0;
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    const auto& p = s.poses[i];
    if (!p.gaze) continue;
    const double next = i + 1 < s.poses.size() ? s.poses[i + 1].t : p.t + kMaxHold;
    const double a = std::max(p.t, from), b = std::min({next, p.t + kMaxHold, to});
    if (b <= a) continue;
    on[gaze_user(*p.gaze, p.root)] += b - a;
    seen += b - a;
  }
  const double share = on[target] / length;
  r.met = seen > 0 && share >= *min_share;
  if (seen <= 0) {
    r.detail = "no realizer.pose with gaze.yaw_deg in the window";
  } else if (!r.met) {
    r.detail = "gaze on " + target + " " + percent(share) + " < " + percent(*min_share) + " (left " + percent(on["left"] / length) +
               ", right " + percent(on["right"] / length) + ", neither " + percent(on[""] / length) + ", no pose " +
               percent(1 - seen / length) + ")";
  }
}

// Walking toward a place: her distance to it falls by at least this much inside the window.
constexpr double kMinApproach = 0.2;

void locomotion(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  const std::string toward = attr(e, "toward");
  if (toward != "left" && toward != "right" && toward != "home") {
    r.detail = "locomotion needs \"toward\": \"left\", \"right\" or \"home\", not '" + toward + "'";
    return;
  }
  if (!s.poses.empty()) {
    // Where she stood when the session began is her place; the users stand where the realizer aims.
    const Vec3 home = s.poses.front().root;
    const double tx = toward == "home" ? home.x : toward == "left" ? 0.9 : -0.9, tz = toward == "home" ? home.z : 1.6;
    auto distance = [&](const Vec3& p) { return std::hypot(p.x - tx, p.z - tz); };
    std::optional<double> reference, closest;
    for (const auto& p : s.poses) {
      if (p.t <= to_seconds(e.from)) reference = distance(p.root);  // where she was when the window opened
      else if (p.t <= to_seconds(e.to)) {
        if (!reference) reference = distance(p.root);
        closest = std::min(closest.value_or(1e9), distance(p.root));
      }
    }
    const double approach = reference && closest ? *reference - *closest : 0.0;
    r.met = approach >= kMinApproach;
    if (!r.met) r.detail = fmt::format("she came {:.2f} m closer to {} (at least {:.1f} m wanted, from the pose stream)", approach, toward, kMinApproach);
    return;
  }
  // No pose stream: the realizer's start feedback of a locomotion behaviour that goes that way.
  std::vector<double> ts;
  for (const auto& b : s.behaviours.events())
    if (b.element == "locomotion" && b.start && locomotion_toward(b.target) == toward) ts.push_back(*b.start);
  r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
  if (!r.met) r.detail = "locomotion toward " + toward + " started at " + times(ts) + " (no pose stream: from the realizer's feedback)";
}

void answer_latency(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  std::string error;
  const auto max_s = number(e, "max_s", std::nullopt, 0.0, 60.0, error);
  if (!max_s) {
    r.detail = error;
    return;
  }
  // The ends of visitor speech in the window: voice activity, else recognized utterances' ends.
  std::vector<double> ends;
  for (const auto& a : s.activity)
    if (!a.speaking && in_window(e, a.t)) ends.push_back(a.t);
  if (ends.empty())
    for (const auto& w : s.recognized)
      if (in_window(e, w.t + w.duration)) ends.push_back(w.t + w.duration);
  std::sort(ends.begin(), ends.end());
  if (ends.empty()) {
    r.detail = "no visitor speech ends in the window";
    return;
  }
  std::vector<double> starts;
  for (const auto& line : s.said) starts.push_back(line.t);
  std::sort(starts.begin(), starts.end());
  // Ends followed by the same line are one turn: its latency runs from the turn's last end.
  std::string worst;
  double worst_latency = -1;
  bool answered = true;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    auto next = std::lower_bound(starts.begin(), starts.end(), ends[i]);
    if (i + 1 < ends.size() && (next == starts.end() || *next >= ends[i + 1])) continue;  // the turn goes on
    if (next == starts.end()) {
      answered = false;
      worst = fmt::format("no line after the visitor's speech ending at {:.2f} s", ends[i]);
      break;
    }
    const double latency = *next - ends[i];
    if (latency > worst_latency) {
      worst_latency = latency;
      worst = fmt::format("{:.2f} s from the speech end at {:.2f} s to the line at {:.2f} s", latency, ends[i], *next);
    }
  }
  r.met = answered && worst_latency <= *max_s;
  if (!r.met) r.detail = answered ? fmt::format("{} (at most {:.2f} s wanted)", worst, *max_s) : worst;
}

}  // namespace

void check_action(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  if (e.what == "utterance") utterance(s, e, r);
  else if (e.what == "no_utterance") no_utterance(s, e, r);
  else if (e.what == "gaze") gaze(s, e, r);
  else if (e.what == "locomotion") locomotion(s, e, r);
  else if (e.what == "answer_latency") answer_latency(s, e, r);
  else
    r.detail = "unknown action '" + e.what + "' (" + r.file + " line " + std::to_string(e.line) +
               "; known: utterance, no_utterance, gaze, locomotion, answer_latency)";
}

}  // namespace dubravka::kiosk
