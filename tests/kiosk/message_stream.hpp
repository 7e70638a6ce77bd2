#pragma once
// Hand-made message streams for the kiosk's checks and timeline: payloads published on a real LocalBus
// at chosen session times.
#include <string>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::test {

inline const TimePoint kStart = from_ns(1'800'000'000'000'000'000);

class MessageStream {
 public:
  explicit MessageStream(Bus& bus) : bus_(bus), clock_(kStart) {}
  template <class T>
  void at(double seconds, T payload, std::string source = "test") {
    const TimePoint t = kStart + from_seconds(seconds);
    if (t > clock_.now()) clock_.set(t);
    bus_.publish(make_message(std::move(payload), std::move(source), t, clock_));
  }
  void users(double t, int count, const std::string& event, const std::string& area, const std::string& left_attention,
             const std::string& right_attention) {
    Users u;
    u.count = count;
    u.event = event;
    u.area = area;
    u.users = {{"left", !left_attention.empty(), left_attention == "?" ? "" : left_attention, 1},
               {"right", !right_attention.empty(), right_attention == "?" ? "" : right_attention, 2}};
    at(t, u);
  }
  void speech(double from, double to, const std::string& area, const std::string& text = "") {
    at(from, SpeechActivity{"mic." + area, area, true});
    at(to, SpeechActivity{"mic." + area, area, false});
    if (!text.empty()) {
      SpeechRecognized r;
      r.area = area;
      r.text = text;
      r.duration = to - from;
      r.confidence = 0.9;
      at(from, r);
    }
  }
  void line(double t, const std::string& addressee, const std::string& text, const std::string& block, const std::string& state = "Tour") {
    at(t, Utterance{text, addressee, state, block});
  }
  // A pose with gaze channels (yaw in degrees, positive toward her left) and a root position.
  void pose(double t, double yaw_deg, Vec3 root = {}) {
    CharacterPose p;
    p.character = "dubravka";
    p.time = t;
    p.root_position = root;
    p.channels = {{"gaze.yaw_deg", static_cast<float>(yaw_deg)}, {"gaze.pitch_deg", 0.0f}};
    at(t, p);
  }
  void bml(double t, const std::string& xml) { at(t, BmlRequest{"dubravka", xml, BmlPriority::Normal}); }
  void sync(double t, const std::string& block, const std::string& behaviour, const std::string& sync_name) {
    at(t, RealizerFeedback{"syncPointProgress", block, block + ":" + behaviour + ":" + sync_name, "<syncPointProgress/>"}, "realizer");
  }

 private:
  Bus& bus_;
  VirtualClock clock_;
};

inline Expectation expect(const std::string& what, double from, double to, nlohmann::json attributes = nlohmann::json::object(),
                          int line = 7) {
  Expectation e;
  e.what = what;
  e.from = from_seconds(from);
  e.to = from_seconds(to);
  e.attributes = std::move(attributes);
  e.line = line;
  return e;
}

}  // namespace dubravka::test
