// A dialogue process killed and restarted mid-session: the engine's and the bus adapter's state saved
// (Engine::save, BusAdapter::save) and restored into fresh ones continue exactly as the ones that were
// never stopped; a fresh start without it does not (it greets again). Bad saved states are refused
// with a reason and change nothing.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "dubravka/dialogue/bus_adapter.hpp"
#include "dubravka/dialogue/script.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue {
namespace {

using testing::aiml;
using testing::must_load;

// One step of a conversation: at `t` seconds an event (or only the timers when kind is empty).
struct Step {
  double t;
  std::optional<EventKind> kind;
  std::string area, text, value;
};

// Everything an output says, as one line.
std::string line(const Output& o) {
  return std::to_string(to_ns(o.time)) + " " + o.trigger + " | " + o.utterance.addressee + " | " + o.utterance.text +
         " | " + o.bml.xml;
}

std::vector<std::string> drive(Engine& engine, VirtualClock& clock, const std::vector<Step>& steps) {
  std::vector<std::string> out;
  for (const Step& s : steps) {
    clock.set(TimePoint{} + from_seconds(s.t));
    std::vector<Output> outs;
    if (s.kind) {
      InputEvent e;
      e.kind = *s.kind;
      e.area = s.area;
      e.text = s.text;
      e.value = s.value;
      e.time = clock.now();
      outs = engine.handle(e);
    } else {
      outs = engine.poll();
    }
    for (const Output& o : outs) out.push_back(line(o));
    // The realizer's progress through the block just started (resumption counts from it).
    if (!outs.empty()) engine.progress(outs.back().utterance.bml_id, 12);
  }
  return out;
}

EngineOptions kiosk_like() {
  EngineOptions o;
  o.timers_after_speech = true;
  return o;
}

const std::vector<Step> kBefore = {
    {1, EventKind::Arrive, "left", "", ""},
    {9, EventKind::Finished, "", "", "bml1"},
    {12, EventKind::Arrive, "right", "", ""},
};
const std::vector<Step> kAfter = {
    {13, EventKind::Speech, "left", "no", ""},     // interrupts the welcome of the second visitor
    {20, EventKind::Finished, "", "", "bml3"},
    {25, EventKind::Finished, "", "", "bml4"},
    {40, std::nullopt, "", "", ""},
    {41, EventKind::Attention, "left", "", "away"},
    {47, EventKind::Speech, "right", "what about the walls", ""},
    {60, EventKind::Finished, "", "", "bml6"},
    {75, std::nullopt, "", "", ""},
    {80, EventKind::Leave, "right", "", ""},
    {95, std::nullopt, "", "", ""},
    {130, std::nullopt, "", "", ""},
};

TEST(SavedDialogueState, TheDubrovnikScriptRestoredIntoAFreshEngineContinuesAsTheOneNeverStopped) {
  auto script = require_usable_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  VirtualClock clock_a(TimePoint{}), clock_b(TimePoint{}), clock_c(TimePoint{});
  Engine never_stopped(script, clock_a, kiosk_like());
  drive(never_stopped, clock_a, kBefore);
  const nlohmann::json saved = never_stopped.save();
  const auto expected = drive(never_stopped, clock_a, kAfter);
  ASSERT_GT(expected.size(), 3u);

  Engine restarted(script, clock_b, kiosk_like());
  restarted.restore(saved);
  EXPECT_EQ(restarted.state(), saved.at("state").get<std::string>());
  EXPECT_EQ(drive(restarted, clock_b, kAfter), expected);
  EXPECT_EQ(restarted.save(), never_stopped.save());  // variables, timers, queue: all the same at the end

  // Without the saved state the same continuation goes otherwise (this test would catch a restore that
  // did nothing).
  Engine fresh(script, clock_c, kiosk_like());
  EXPECT_NE(drive(fresh, clock_c, kAfter), expected);
}

// The random generator and a pending timer cross the restart too.
TEST(SavedDialogueState, RandomChoicesAndPendingTimersGoOnFromWhereTheyWere) {
  const auto script = must_load(aiml(R"(
    <category><pattern>PICK</pattern><template><d:timer name="again" after="5s"/><random><li>a</li><li>b</li><li>c</li><li>d</li><li>e</li><li>f</li></random></template></category>
    <category><d:event on="timer" name="again"/><template>again <random><li>1</li><li>2</li><li>3</li><li>4</li></random></template></category>)"));
  std::vector<Step> before, after;
  for (int i = 0; i < 7; ++i) before.push_back({1.0 + i, EventKind::Speech, "left", "pick", ""});
  for (int i = 0; i < 12; ++i) after.push_back({10.0 + i * 3.5, i % 3 ? std::nullopt : std::optional(EventKind::Speech), "left", "pick", ""});
  VirtualClock a(TimePoint{}), b(TimePoint{}), c(TimePoint{});
  Engine never_stopped(script, a);
  drive(never_stopped, a, before);
  const nlohmann::json saved = never_stopped.save();
  ASSERT_EQ(saved.at("timers").size(), 1u);
  const auto expected = drive(never_stopped, a, after);
  Engine restarted(script, b);
  restarted.restore(saved);
  EXPECT_EQ(drive(restarted, b, after), expected);
  Engine fresh(script, c);
  EXPECT_NE(drive(fresh, c, after), expected);
}

// The adapter: a visitor already greeted, still there after the restart, is not greeted again.
TEST(SavedDialogueState, ARestoredBusAdapterDoesNotGreetTheVisitorAgain) {
  auto script = require_usable_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  auto users = [](bool left) {
    Users u;
    u.count = left ? 1 : 0;
    u.users = {{"left", left, left ? "agent" : "", left ? 1 : -1}, {"right", false, "", -1}};
    return u;
  };
  // One kiosk-like dialogue on its own bus: the visitor seen at 1 s (`first`), then the state saved,
  // then the same picture at 5 and 6 s; returns the BML sent from 5 s on.
  auto run = [&](const nlohmann::json& resume, bool first, nlohmann::json* saved) {
    LocalBus bus;
    VirtualClock clock(TimePoint{});
    Engine engine(script, clock, kiosk_like());
    std::vector<std::string> bml;
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    auto sub = bus.subscribe("output.bml", [&](const Message& m) { bml.push_back(m.get<BmlRequest>()->xml); }, now);
    BusAdapterOptions o;
    o.speaks = true;
    o.resume = resume;
    BusAdapter adapter(engine, bus, clock, o);
    auto send = [&](double at, Users value) {
      clock.set(TimePoint{} + from_seconds(at));
      bus.publish(make_message(std::move(value), "test", clock.now(), clock));
      adapter.poll();
    };
    if (first) send(1, users(true));
    if (saved) *saved = adapter.save();
    bml.clear();
    send(5, users(true));
    send(6, users(true));
    sub.unsubscribe();
    return bml;
  };
  nlohmann::json saved;
  const auto never_stopped = run(nullptr, true, &saved);
  EXPECT_EQ(saved.at("areas").at("left").at("present"), true);
  EXPECT_EQ(saved.at("engine").at("state"), "FirstTime");
  EXPECT_EQ(run(saved, false, nullptr), never_stopped);
  // A fresh start takes the visitor for a newcomer and welcomes her a second time.
  const auto fresh = run(nullptr, false, nullptr);
  ASSERT_FALSE(fresh.empty());
  EXPECT_NE(fresh.front().find("WAVE"), std::string::npos) << fresh.front();
}

// A restart while a visitor's barge-in holds her paused: the restored adapter still ends the pause
// (bmla:interrupt of its block) when his result comes, as the one never stopped does. Without the pause
// in the saved state she stayed paused until the block's own 12 s wait ran out.
TEST(SavedDialogueState, ARestoredBusAdapterEndsTheBargeInPauseItWasIn) {
  auto script = require_usable_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  // Her line's speech starts at 1 s, the left visitor speaks over it from 2 s, she pauses at 3.6 s
  // (the state saved then, when `saved`), his voice ends at 4 s and at 4.5 s its result is that it
  // was nothing to answer. Returns the BML sent from the save on.
  auto run = [&](const nlohmann::json& resume, bool first, nlohmann::json* saved) {
    LocalBus bus;
    VirtualClock clock(TimePoint{});
    Engine engine(script, clock, kiosk_like());
    std::vector<std::string> bml;
    SubscribeOptions now;
    now.delivery = Delivery::Inline;
    auto sub = bus.subscribe("output.bml", [&](const Message& m) { bml.push_back(m.get<BmlRequest>()->xml); }, now);
    BusAdapterOptions o;
    o.speaks = true;
    o.resume = resume;
    BusAdapter adapter(engine, bus, clock, o);
    auto send = [&](double at, auto value) {
      clock.set(TimePoint{} + from_seconds(at));
      bus.publish(make_message(std::move(value), "test", clock.now(), clock));
      adapter.poll();
    };
    if (first) {
      send(1, RealizerFeedback{"syncPointProgress", "line", "line:speech1:start", ""});
      send(2, SpeechActivity{"mic.left", "left", true});
      clock.set(TimePoint{} + from_seconds(3.6));
      adapter.poll();
      EXPECT_EQ(bml.size(), 1u);
    }
    if (saved) *saved = adapter.save();
    bml.clear();
    send(4, SpeechActivity{"mic.left", "left", false});
    send(4.5, SpeechIgnored{"left", 2.0, "non-speech"});
    sub.unsubscribe();
    return bml;
  };
  nlohmann::json saved;
  const auto never_stopped = run(nullptr, true, &saved);
  ASSERT_EQ(never_stopped.size(), 1u);
  EXPECT_NE(never_stopped[0].find("bmla:interrupt=\"dialogue1\""), std::string::npos) << never_stopped[0];
  EXPECT_EQ(saved.at("listening").at("block"), "dialogue1");
  EXPECT_EQ(run(saved, false, nullptr), never_stopped);
  // Saved before barge-in was kept: read as no pause at all.
  nlohmann::json old = saved;
  for (const char* key : {"listening", "voice_since", "speech_since"}) old.erase(key);
  EXPECT_TRUE(run(old, false, nullptr).empty());
}

TEST(SavedDialogueState, ABadSavedStateIsRefusedWithItsReasonAndChangesNothing) {
  auto script = require_usable_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  VirtualClock clock(TimePoint{});
  Engine engine(script, clock, kiosk_like());
  drive(engine, clock, kBefore);
  const nlohmann::json before = engine.save();
  auto refused = [&](const nlohmann::json& bad) -> std::string {
    try {
      engine.restore(bad);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(engine.save(), before);
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(refused(nlohmann::json::array()), "saved dialogue state: not a JSON object");
  EXPECT_NE(refused({{"format", "x"}}).find("format 'x', expected 'dubravka.dialogue.engine/1'"), std::string::npos);
  nlohmann::json other = before;
  other["script"]["file"] = "other.aiml";
  EXPECT_NE(refused(other).find("saved for script"), std::string::npos);
  nlohmann::json no_state = before;
  no_state["state"] = "Nowhere";
  EXPECT_EQ(refused(no_state), "saved dialogue state: state 'Nowhere' is not in the script");
  nlohmann::json broken = before;
  broken["timers"] = {{{"name", "answer"}}};
  EXPECT_NE(refused(broken).find("saved dialogue state: [json.exception.out_of_range"), std::string::npos);
  nlohmann::json random = before;
  random["random"] = "not a generator";
  EXPECT_EQ(refused(random), "saved dialogue state: 'random' is not a generator state");
  nlohmann::json missing = before;
  missing["variables"].erase("UserNumber");
  EXPECT_EQ(refused(missing), "saved dialogue state: variable 'UserNumber' is missing");
  EXPECT_EQ(engine.state(), before.at("state").get<std::string>());
}

}  // namespace
}  // namespace dubravka::dialogue
