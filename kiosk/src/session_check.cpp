#include "dubravka/kiosk/session_check.hpp"

#include <algorithm>
#include <mutex>
#include <ostream>
#include <sstream>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::kiosk {

struct SessionCheck::Seen {
  TimePoint start;
  std::mutex mutex;
  struct UserEvent { double t; Users users; };
  struct Speech { double t; std::string area; bool speaking; };
  struct Words { double t; std::string area, text; };
  struct Said { double t; Utterance u; };
  std::vector<UserEvent> users;
  std::vector<Speech> activity;
  std::vector<Words> recognized;
  std::vector<double> collisions;
  std::vector<Said> said;
  double at(const Message& m) const { return to_seconds(m.origin - start); }
};

SessionCheck::SessionCheck(Bus& bus, TimePoint session_start) : seen_(std::make_unique<Seen>()) {
  seen_->start = session_start;
  SubscribeOptions o;
  o.name = "session check";
  o.delivery = Delivery::Inline;
  Seen& s = *seen_;
  subscriptions_.push_back(bus.subscribe(std::string(Users::kType), [&s](const Message& m) {
    if (const auto* u = m.get<Users>()) {
      std::lock_guard lock(s.mutex);
      s.users.push_back({s.at(m), *u});
    }
  }, o));
  subscriptions_.push_back(bus.subscribe(std::string(SpeechActivity::kType), [&s](const Message& m) {
    if (const auto* a = m.get<SpeechActivity>()) {
      std::lock_guard lock(s.mutex);
      s.activity.push_back({s.at(m), a->area, a->speaking});
    }
  }, o));
  subscriptions_.push_back(bus.subscribe(std::string(SpeechRecognized::kType), [&s](const Message& m) {
    if (const auto* r = m.get<SpeechRecognized>()) {
      std::lock_guard lock(s.mutex);
      s.recognized.push_back({s.at(m), r->area, r->text});
    }
  }, o));
  subscriptions_.push_back(bus.subscribe(std::string(SpeechCollision::kType), [&s](const Message& m) {
    std::lock_guard lock(s.mutex);
    s.collisions.push_back(s.at(m));
  }, o));
  subscriptions_.push_back(bus.subscribe(std::string(Utterance::kType), [&s](const Message& m) {
    if (const auto* u = m.get<Utterance>()) {
      std::lock_guard lock(s.mutex);
      s.said.push_back({s.at(m), *u});
    }
  }, o));
}

SessionCheck::~SessionCheck() {
  for (auto& s : subscriptions_) s.unsubscribe();
}

namespace {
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
}  // namespace

std::vector<CheckResult> SessionCheck::check(const SessionExpectations& expected) const {
  std::lock_guard lock(seen_->mutex);
  const Seen& s = *seen_;
  std::vector<CheckResult> results;
  auto judge = [](const Expectation& e, double t) { return t >= to_seconds(e.from) && t <= to_seconds(e.to); };
  for (const Expectation& e : expected.situations) {
    CheckResult r{&e, false, ""};
    const std::string area = attr(e, "area");
    if (e.what == "arrival" || e.what == "departure") {
      std::vector<double> ts;
      for (const auto& u : s.users)
        if (u.users.event == e.what && u.users.area == area) ts.push_back(u.t);
      r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return judge(e, t); });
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
      r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return judge(e, t); });
      if (!r.met) r.detail = "speech starts on " + area + " at " + times(ts);
    } else if (e.what == "recognized") {
      const std::string text = attr(e, "text");
      std::vector<double> ts;
      for (const auto& w : s.recognized)
        if (w.area == area && (text.empty() || w.text.find(text) != std::string::npos)) ts.push_back(w.t);
      r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return judge(e, t); });
      if (!r.met) {
        r.detail = "recognized on " + area + ":";
        for (const auto& w : s.recognized)
          if (w.area == area) r.detail += " '" + w.text + "' at " + std::to_string(w.t) + " s;";
        if (r.detail.back() == ':') r.detail += " nothing";
      }
    } else if (e.what == "collision") {
      r.met = std::any_of(s.collisions.begin(), s.collisions.end(), [&](double t) { return judge(e, t); });
      if (!r.met) r.detail = "collisions at " + times(s.collisions);
    } else {
      r.detail = "unknown situation '" + e.what + "'";
    }
    results.push_back(std::move(r));
  }
  for (const Expectation& e : expected.actions) {
    CheckResult r{&e, false, ""};
    if (e.what == "utterance") {
      const std::string addressee = attr(e, "addressee"), contains = attr(e, "contains"), state = attr(e, "state");
      std::vector<double> ts;
      for (const auto& said : s.said) {
        if (!addressee.empty() && said.u.addressee != addressee) continue;
        if (!contains.empty() && said.u.text.find(contains) == std::string::npos) continue;
        if (!state.empty() && said.u.state != state) continue;
        ts.push_back(said.t);
      }
      r.met = std::any_of(ts.begin(), ts.end(), [&](double t) { return judge(e, t); });
      if (!r.met) r.detail = "such lines at " + times(ts) + " (" + std::to_string(s.said.size()) + " lines in all)";
    } else {
      r.detail = "unknown action '" + e.what + "'";
    }
    results.push_back(std::move(r));
  }
  return results;
}

int print_check(const std::vector<CheckResult>& results, std::ostream& out) {
  int failed = 0;
  for (const CheckResult& r : results) {
    const Expectation& e = *r.expectation;
    std::string what = e.what;
    for (const char* key : {"area", "addressee", "contains", "text", "state"}) {
      auto it = e.attributes.find(key);
      if (it != e.attributes.end() && it->is_string()) what += " " + it->get<std::string>();
    }
    if (e.attributes.contains("count")) what += " " + e.attributes["count"].dump();
    out << "expected.json:" << e.line << ": " << what << " " << to_seconds(e.from) << "-" << to_seconds(e.to) << " s: "
        << (r.met ? "met" : "NOT MET (" + r.detail + ")") << "\n";
    if (!r.met) ++failed;
  }
  return failed;
}

}  // namespace dubravka::kiosk
