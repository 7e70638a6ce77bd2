#pragma once
// A small two-visitor session as bus traffic, for the timeline tests: the left visitor arrives and is
// welcomed, the right one arrives and asks a question, both are told goodbye; her gaze and walk are in
// the pose stream. Known times, so a test knows where each bar must be drawn.
#include "message_stream.hpp"
#include "dubravka/kiosk/session_check.hpp"
#include "dubravka/kiosk/timeline.hpp"
#include "dubravka/core/local_bus.hpp"

namespace dubravka::test {

inline void demo_session(MessageStream& s) {
  s.at(0.0, RecognitionGrammar{"Waiting", "", {}, {}});
  s.users(1.0, 1, "arrival", "left", "agent", "");
  s.at(1.2, RecognitionGrammar{"FirstTime", "", {}, {}});
  s.bml(1.2, R"(<bml id="bml1" characterId="dubravka"><speech id="speech1"><text>Hello and welcome</text></speech>)"
             R"(<gaze id="gaze1" target="user.left" start="speech1:start"/><gesture id="wave1" lexeme="WAVE" start="speech1:start"/>)"
             R"(<locomotion id="approach" target="user.left" manner="WALK"/></bml>)");
  s.line(1.5, "left", "Hello and welcome to Dubrovnik! I am Dubravka, and I will be your guide through the old town.", "bml1", "FirstTime");
  for (const char* b : {"speech1", "gaze1", "wave1", "approach"}) s.sync(1.5, "bml1", b, "start");
  s.sync(2.5, "bml1", "wave1", "end");
  s.sync(3.5, "bml1", "approach", "end");
  s.users(3.0, 2, "arrival", "right", "agent", "other");
  s.sync(4.5, "bml1", "speech1", "end");
  s.sync(4.5, "bml1", "gaze1", "end");
  s.speech(5.0, 6.0, "right", "how old are the walls");
  s.at(6.2, RecognitionGrammar{"Tour", "", {}, {}});
  s.bml(6.2, R"(<bml id="bml2" characterId="dubravka"><speech id="speech1"><text>The walls</text></speech>)"
             R"(<gaze id="gaze1" target="user.right" start="speech1:start"/><head id="nod1" lexeme="NOD"/></bml>)");
  s.line(6.4, "right", "The walls are about seven hundred years old.", "bml2", "Tour");
  for (const char* b : {"speech1", "gaze1", "nod1"}) s.sync(6.4, "bml2", b, "start");
  s.sync(7.2, "bml2", "nod1", "end");
  s.sync(9.0, "bml2", "speech1", "end");
  s.sync(9.0, "bml2", "gaze1", "end");
  s.line(10.0, "both", "Goodbye! Thank you for visiting.", "bml3", "Tour");
  s.sync(12.0, "bml3", "speech1", "end");
  s.users(14.0, 1, "departure", "left", "", "agent");
  s.users(16.0, 0, "departure", "right", "", "");
  // The pose stream, 10 a second: on the left user while welcoming her, on the right while answering.
  for (int i = 0; i <= 180; ++i) {
    const double t = i * 0.1;
    const double yaw = t >= 1.5 && t < 4.5 ? 29.0 : t >= 6.4 && t < 9.0 ? -29.0 : 0.0;
    const float x = t < 1.5 ? 0.0f : t < 3.5 ? static_cast<float>(0.2 * (t - 1.5)) : 0.4f;
    s.pose(t, yaw, {x, 0, 0});
  }
}

// Two expectations on the demo: the welcome (met) and an answer to the left visitor (not met).
inline SessionExpectations demo_expected() {
  SessionExpectations e;
  e.file = "demo/expected.json";
  e.situations.push_back(expect("arrival", 0.5, 1.5, {{"area", "left"}}, 3));
  e.actions.push_back(expect("utterance", 1.0, 2.0, {{"addressee", "left"}, {"text_contains", "welcome"}}, 6));
  e.actions.push_back(expect("utterance", 6.0, 8.0, {{"addressee", "left"}}, 7));
  return e;
}

// The demo session's timeline page with its verdicts, as a replay would draw it.
inline std::string demo_page() {
  LocalBus bus;
  kiosk::SessionCheck check(bus, kStart);
  kiosk::TimelineRecorder timeline(bus, kStart);
  MessageStream stream(bus);
  demo_session(stream);
  static const SessionExpectations expected = demo_expected();
  return timeline.html({"demo", 18.0, check.check(expected)});
}

}  // namespace dubravka::test
