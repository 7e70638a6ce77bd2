// expected.json of a built session: the situations come from the ground truth (when heads cross into
// and out of the user areas, when lines are spoken, when heads turn), the agent's actions from the
// scenario, whose windows may be anchored to those moments ("after": "anna.line2").
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "session_builder_parts.hpp"

namespace dubravka::kiosk::builder {
namespace {

using nlohmann::ordered_json;
using scenario::Scenario;

double round2(double x) { return std::round(x * 100) / 100; }

struct Window {
  double from, to;
};

// The user count between changes, once each change has settled.
void user_counts(const Scenario& s, const std::vector<Presence>& presence, ordered_json& out) {
  std::map<double, int> change;  // time -> +1 / -1
  for (const auto& p : presence) {
    if (p.arrival >= 0) change[p.arrival] += 1;
    if (p.departure >= 0) change[p.departure] -= 1;
  }
  int count = 0;
  double from = 0;
  auto emit = [&](double to) {
    if (to - from >= 0.5) out.push_back({{"what", "users"}, {"count", count}, {"from_s", round2(from)}, {"to_s", round2(to)}});
  };
  for (const auto& [t, d] : change) {
    emit(t - 0.3);
    count += d;
    from = t + 1.5;
  }
  emit(s.duration);
}

// `"anna.line2"`, `"anna.line2.start"`, `"anna.arrival"`, `"anna.departure"` or a number of seconds.
std::optional<double> anchor(const nlohmann::json& a, const Scenario& s, const std::vector<Presence>& presence,
                             const std::vector<SpokenLine>& lines, std::string& why) {
  if (a.is_number()) return a.get<double>();
  if (!a.is_string()) {
    why = "'after' must be a number of seconds or \"visitor.event\"";
    return std::nullopt;
  }
  const std::string text = a.get<std::string>();
  const auto dot = text.find('.');
  const std::string who = text.substr(0, dot), event = dot == std::string::npos ? "" : text.substr(dot + 1);
  if (std::none_of(s.visitors.begin(), s.visitors.end(), [&](const auto& v) { return v.id == who; })) {
    why = "no visitor '" + who + "'";
    return std::nullopt;
  }
  if (event == "arrival" || event == "departure") {
    for (const auto& p : presence)
      if (p.visitor == who) {
        const double t = event == "arrival" ? p.arrival : p.departure;
        if (t >= 0) return t;
      }
    why = "visitor '" + who + "' has no " + event + " within the session";
    return std::nullopt;
  }
  if (event.rfind("line", 0) == 0) {
    const bool start = event.size() > 6 && event.ends_with(".start");
    const int n = std::atoi(event.c_str() + 4);
    int k = 0;
    for (const auto& l : lines)
      if (l.visitor == who && ++k == n) return start ? l.start : l.end;
    why = "visitor '" + who + "' has no line " + std::to_string(n) + " (lines count from 1)";
    return std::nullopt;
  }
  why = "'" + event + "': use arrival, departure, lineN or lineN.start";
  return std::nullopt;
}

}  // namespace

ordered_json expectations(const Scenario& s, const std::vector<Presence>& presence, const std::vector<SpokenLine>& lines) {
  ordered_json situations = ordered_json::array();
  auto clamp_to = [&](double t) { return round2(std::min(t, s.duration)); };
  for (const auto& p : presence) {
    if (p.arrival >= 0)
      situations.push_back({{"what", "arrival"}, {"area", p.area}, {"from_s", round2(std::max(0.0, p.arrival - 0.5))},
                            {"to_s", clamp_to(p.arrival + 1.5)}});
    if (p.departure >= 0)
      situations.push_back({{"what", "departure"}, {"area", p.area}, {"from_s", round2(p.departure - 0.5)},
                            {"to_s", clamp_to(p.departure + 1.5)}});
  }
  user_counts(s, presence, situations);
  for (const auto& l : lines) {
    if (l.area.empty()) continue;  // a passer's voice is not a user's speech
    situations.push_back({{"what", "speech"}, {"area", l.area}, {"from_s", round2(std::max(0.0, l.start - 0.2))},
                          {"to_s", clamp_to(std::min(l.end, l.start + 1.5))}, {"end_s", clamp_to(l.end)}});
  }
  // Two visitors speaking at once for more than a moment.
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      const auto &a = lines[i], &b = lines[j];
      if (a.area.empty() || b.area.empty() || a.area == b.area) continue;
      const double from = std::max(a.start, b.start), to = std::min(a.end, b.end);
      if (to - from >= 0.3)
        situations.push_back({{"what", "collision"}, {"from_s", round2(from)}, {"to_s", clamp_to(to + 1.0)}});
    }
  for (const auto& v : s.visitors) {
    if (v.role == scenario::Role::Passer) continue;
    for (const auto& t : v.turns) {
      if (v.role == scenario::Role::Observer && (v.join < 0 || t.from < v.join)) continue;
      const std::string attention = t.toward == "other" ? "other" : "away";
      situations.push_back({{"what", "attention"}, {"area", v.area}, {"attention", attention}, {"from_s", round2(t.from)},
                            {"to_s", clamp_to(std::min(t.from + 2.0, t.to + 0.5))}});
      // The head comes back to the agent only if the visitor stays: one who walks off as the turn ends
      // faces the way out (the camera never sees that face again).
      if (v.leave >= t.to + 1.0)
        situations.push_back({{"what", "attention"}, {"area", v.area}, {"attention", "agent"}, {"from_s", round2(t.to)},
                              {"to_s", clamp_to(t.to + 2.0)}});
    }
  }
  std::stable_sort(situations.begin(), situations.end(),
                   [](const auto& a, const auto& b) { return a["from_s"].template get<double>() < b["from_s"].template get<double>(); });

  ordered_json actions = ordered_json::array();
  std::vector<Diagnostic> errors;
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    const auto& a = s.actions[i];
    ordered_json out;
    out["what"] = a["what"];
    double from = a.value("from_s", 0.0), to = a.value("to_s", s.duration);
    if (a.contains("after")) {
      std::string why;
      auto t = anchor(a["after"], s, presence, lines, why);
      if (!t) {
        errors.push_back({s.file, s.action_lines[i], 0, "actions[" + std::to_string(i) + "]: " + why});
        continue;
      }
      from = *t + a.value("delay_s", 0.0);
      to = from + a.value("within_s", 5.0);
    }
    out["from_s"] = round2(std::max(0.0, from));
    out["to_s"] = clamp_to(to);
    for (auto& [k, v] : a.items())
      if (k != "what" && k != "after" && k != "delay_s" && k != "within_s" && k != "from_s" && k != "to_s" && k != "why")
        out[k] = v;
    if (a.contains("why")) out["why"] = a["why"];
    actions.push_back(out);
  }
  if (!errors.empty()) throw InputError(errors);
  return {{"version", 1}, {"situations", situations}, {"actions", actions}};
}

}  // namespace dubravka::kiosk::builder
