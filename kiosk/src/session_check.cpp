#include "dubravka/kiosk/session_check.hpp"

#include <algorithm>
#include <ostream>
#include <sstream>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "payload_as.hpp"
#include "session_seen.hpp"

namespace dubravka::kiosk {

void SessionCheck::Seen::add(const Message& m) {
  const double t = at(m);
  if (auto u = payload_as<Users>(m)) {
    users.push_back({t, *u});
  } else if (auto a = payload_as<SpeechActivity>(m)) {
    activity.push_back({t, a->area, a->speaking});
  } else if (auto r = payload_as<SpeechRecognized>(m)) {
    recognized.push_back({t, r->area, r->text, r->duration});
  } else if (m.type == types::kSpeechCollision) {
    collisions.push_back(t);
  } else if (auto said_u = payload_as<Utterance>(m)) {
    said.push_back({t, *said_u});
  } else if (auto p = payload_as<CharacterPose>(m)) {
    poses.push_back({t, gaze_of(*p), p->root_position});
  } else {
    behaviours.add(m, t);  // output.bml, realizer.feedback
  }
}

SessionCheck::SessionCheck(Bus& bus, TimePoint session_start) : seen_(std::make_unique<Seen>()) {
  seen_->start = session_start;
  SubscribeOptions o;
  o.name = "session check";
  o.delivery = Delivery::Inline;
  Seen& s = *seen_;
  for (std::string_view type : {types::kUsers, types::kSpeechActivity, types::kSpeechRecognized, types::kSpeechCollision,
                                types::kUtterance, types::kPose, types::kBml, types::kRealizerFeedback})
    subscriptions_.push_back(bus.subscribe(std::string(type), [&s](const Message& m) {
      std::lock_guard lock(s.mutex);
      s.add(m);
    }, o));
}

SessionCheck::~SessionCheck() {
  for (auto& s : subscriptions_) s.unsubscribe();
}

std::string attr(const Expectation& e, const char* key) {
  auto it = e.attributes.find(key);
  return it != e.attributes.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::string times(const std::vector<double>& ts) {
  std::ostringstream out;
  out.precision(3);
  for (std::size_t i = 0; i < ts.size() && i < 6; ++i) out << (i ? ", " : "") << ts[i] << " s";
  if (ts.size() > 6) out << ", ...";
  return ts.empty() ? "none" : out.str();
}

namespace {

void check_situation(const SessionCheck::Seen& s, const Expectation& e, CheckResult& r) {
  const std::string area = attr(e, "area");
  if (e.what == "arrival" || e.what == "departure") {
    std::vector<double> ts;
    for (const auto& u : s.users)
      if (u.users.event == e.what && u.users.area == area) ts.push_back(u.t);
    r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
    if (!r.met) r.detail = e.what + "s on " + area + " at " + times(ts);
  } else if (e.what == "users") {
    const int want = e.attributes.value("count", -1);
    int before = 0;  // the count in force when the window opens: nobody before the first reading
    bool known = to_seconds(e.from) <= 0;  // at the start the count is known: 0
    std::vector<std::string> wrong;
    for (const auto& u : s.users) {
      if (u.t < to_seconds(e.from)) {
        before = u.users.count;
        known = true;
      } else if (u.t <= to_seconds(e.to)) {
        known = true;
        if (u.users.count != want) wrong.push_back(std::to_string(u.users.count) + " at " + std::to_string(u.t) + " s");
      }
    }
    const bool start_ok = before == want;
    r.met = known && wrong.empty() && start_ok;
    if (!known) r.detail = "no users reading at all";
    else if (!start_ok) r.detail = "count " + std::to_string(before) + " when the window opens";
    else if (!wrong.empty()) r.detail = "count " + wrong.front();
  } else if (e.what == "speech") {
    std::vector<double> ts;
    for (const auto& a : s.activity)
      if (a.speaking && a.area == area) ts.push_back(a.t);
    r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
    if (!r.met) r.detail = "speech starts on " + area + " at " + times(ts);
  } else if (e.what == "recognized") {
    const std::string text = attr(e, "text");
    std::vector<double> ts;
    for (const auto& w : s.recognized)
      if (w.area == area && (text.empty() || w.text.find(text) != std::string::npos)) ts.push_back(w.t);
    r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
    if (!r.met) {
      r.detail = "recognized on " + area + ":";
      for (const auto& w : s.recognized)
        if (w.area == area) r.detail += " '" + w.text + "' at " + std::to_string(w.t) + " s;";
      if (r.detail.back() == ':') r.detail += " nothing";
    }
  } else if (e.what == "attention") {
    // {"area", "attention": "agent|other|away"}: some users reading in the window says so.
    const std::string want = attr(e, "attention");
    if (want.empty()) {
      r.detail = "attention needs \"attention\": \"agent\", \"other\" or \"away\"";
      return;
    }
    std::vector<double> ts;
    for (const auto& u : s.users)
      for (const auto& user : u.users.users)
        if (user.area == area && user.present && user.attention == want) ts.push_back(u.t);
    r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return in_window(e, t); });
    if (!r.met) r.detail = "attention " + want + " on " + area + " at " + times(ts);
  } else if (e.what == "collision") {
    r.met = std::any_of(s.collisions.begin(), s.collisions.end(), [&](double t) { return in_window(e, t); });
    if (!r.met) r.detail = "collisions at " + times(s.collisions);
  } else {
    r.detail = "unknown situation '" + e.what + "' (" + r.file + " line " + std::to_string(e.line) +
               "; known: arrival, departure, users, speech, recognized, attention, collision)";
  }
}

}  // namespace

std::vector<CheckResult> SessionCheck::check(const SessionExpectations& expected) const {
  std::lock_guard lock(seen_->mutex);
  std::vector<CheckResult> results;
  const std::string file = expected.file.empty() ? "expected.json" : expected.file.string();
  for (const Expectation& e : expected.situations) {
    CheckResult r{&e, false, "", file};
    check_situation(*seen_, e, r);
    results.push_back(std::move(r));
  }
  for (const Expectation& e : expected.actions) {
    CheckResult r{&e, false, "", file};
    check_action(*seen_, e, r);
    results.push_back(std::move(r));
  }
  return results;
}

std::string describe(const Expectation& e) {
  std::string what = e.what;
  for (const char* key : {"area", "attention", "addressee", "target", "toward", "contains", "text_contains", "text", "state"}) {
    auto it = e.attributes.find(key);
    if (it != e.attributes.end() && it->is_string()) what += " " + it->get<std::string>();
  }
  for (const char* key : {"count", "min_share", "max_s"})
    if (e.attributes.contains(key)) what += std::string(" ") + (key == std::string("count") ? "" : key + std::string("=")) + e.attributes[key].dump();
  return what;
}

int print_check(const std::vector<CheckResult>& results, std::ostream& out) {
  int failed = 0;
  for (const CheckResult& r : results) {
    const Expectation& e = *r.expectation;
    out << std::filesystem::path(r.file).filename().string() << ":" << e.line << ": " << describe(e) << " "
        << to_seconds(e.from) << "-" << to_seconds(e.to) << " s: " << (r.met ? "met" : "NOT MET (" + r.detail + ")") << "\n";
    if (!r.met) ++failed;
  }
  return failed;
}

}  // namespace dubravka::kiosk
