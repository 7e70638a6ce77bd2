// States, events, timers, built-in variables and addressees (interruptions: interruptions_test.cpp).
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

const std::string kTwoStates = aiml(R"(
  <d:state name="Waiting" initial="true">
    <category><d:event on="arrive"/><template><d:goto state="Talking"/>Hello!</template></category>
    <category><pattern>YES</pattern><template>waiting yes</template></category>
  </d:state>
  <d:state name="Talking">
    <category><pattern>YES</pattern><template>talking yes</template></category>
    <category><d:event on="leave"/><template d:if="UserNumber == 0"><d:goto state="Waiting"/>Goodbye!</template></category>
  </d:state>)");

TEST(States, OnlyTheCurrentStatesCategoriesMatch) {
  Harness h(kTwoStates);
  EXPECT_EQ(h.engine().state(), "Waiting");
  EXPECT_EQ(h.say("yes"), "waiting yes");
  auto outs = h.send(EventKind::Arrive, "left");
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0].utterance.state, "Waiting");  // the state that produced it
  EXPECT_EQ(h.engine().state(), "Talking");
  EXPECT_EQ(h.engine().variable("GlobalState"), "Talking");
  EXPECT_EQ(h.say("yes"), "talking yes");
}

TEST(States, UserNumberAndStatusFollowArrivalsAndDepartures) {
  Harness h(kTwoStates);
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Arrive, "right");
  EXPECT_EQ(h.engine().variable("UserNumber"), "2");
  EXPECT_EQ(h.engine().variable("UserStatus"), "both");
  EXPECT_TRUE(h.send(EventKind::Leave, "left").empty());  // one still there: the d:if fails
  EXPECT_EQ(h.engine().variable("UserStatus"), "right");
  EXPECT_EQ(h.engine().variable("FreePlace"), "left");
  auto outs = h.send(EventKind::Leave, "right");
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0].utterance.text, "Goodbye!");
  EXPECT_EQ(h.engine().state(), "Waiting");
}

TEST(States, EventsForAnUnknownAreaAreIgnoredWithAWarning) {
  Harness h(kTwoStates);
  EXPECT_TRUE(h.send(EventKind::Arrive, "middle").empty());
  EXPECT_EQ(h.engine().variable("UserNumber"), "0");
  EXPECT_EQ(h.engine().state(), "Waiting");
  ASSERT_EQ(h.engine().warnings().size(), 1u);
}

TEST(States, CountersDoNotOverflow) {
  Harness h(aiml(R"(
    <d:variable name="Big" type="int" default="9223372036854775806"/>
    <category><pattern>UP</pattern><template><d:set var="Big" add="1"/><get name="Big"/></template></category>)"));
  EXPECT_EQ(h.say("up"), "9223372036854775807");
  EXPECT_EQ(h.say("up"), "9223372036854775807");
  EXPECT_EQ(h.engine().warnings().size(), 1u);
}

TEST(States, AttentionDropsAndRecovers) {
  Harness h(aiml(R"(
    <category><d:event on="attention" value="away"/><template>Are you still with me?</template></category>
    <category><d:event on="attention" value="toward"/><template>Good.</template></category>)"));
  h.send(EventKind::Arrive, "right");
  auto away = h.send(EventKind::Attention, "right", "", "away");
  ASSERT_EQ(away.size(), 1u);
  EXPECT_EQ(away[0].utterance.addressee, "right");
  EXPECT_EQ(h.engine().variable("UserAttention"), "low");
  EXPECT_EQ(h.send(EventKind::Attention, "right", "", "toward").at(0).utterance.text, "Good.");
  EXPECT_EQ(h.engine().variable("UserAttention"), "high");
}

const std::string kTimers = aiml(R"(
  <category><pattern>START</pattern><template><d:timer name="nudge" after="10s"/>started</template></category>
  <category><pattern>STOP</pattern><template><d:cancel name="nudge"/>stopped</template></category>
  <category><d:event on="timer" name="nudge"/><template>Still there?<d:timer name="nudge" after="500ms"/></template></category>)");

TEST(Timers, FireOnTheVirtualClockOnly) {
  Harness h(kTimers);
  h.say("start");
  EXPECT_TRUE(h.wait(9.9).empty());
  auto fired = h.wait(0.1);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].utterance.text, "Still there?");
  EXPECT_EQ(fired[0].trigger, "timer nudge");
  EXPECT_EQ(fired[0].time, TimePoint{} + std::chrono::seconds(10));
  // Re-armed from its own template: two more fire within the next second, each at its due time.
  auto more = h.wait(1.0);
  ASSERT_EQ(more.size(), 2u);
  EXPECT_EQ(more[1].time, TimePoint{} + std::chrono::seconds(11));
}

TEST(Timers, CancelAndRestart) {
  Harness h(kTimers);
  h.say("start");
  h.wait(5);
  h.say("stop");
  EXPECT_TRUE(h.wait(20).empty());
  h.say("start");
  h.wait(5);
  h.say("start");  // restarting pushes the deadline back
  EXPECT_TRUE(h.wait(9).empty());
  EXPECT_EQ(h.wait(1).size(), 1u);
}

TEST(Timers, DueTimersFireBeforeTheNextEvent) {
  Harness h(kTimers);
  h.say("start");
  h.advance(10.2);  // the clock moves, nobody polls
  auto outs = h.send(EventKind::Speech, "left", "stop");
  ASSERT_EQ(outs.size(), 2u);
  EXPECT_EQ(outs[0].utterance.text, "Still there?");
  EXPECT_EQ(outs[1].utterance.text, "stopped");
}

// In the kiosk (timers_after_speech) a timer waits for the end of its template's line; from="now" does
// not: "introduced" marks the first seconds of a greeting, however long the greeting is.
TEST(Timers, FromNowRunsFromTheChoiceNotFromTheEndOfTheLine) {
  EngineOptions o;
  o.timers_after_speech = true;
  Harness h(aiml(R"(
    <category><pattern>GREET</pattern><template><d:timer name="introduced" after="3s" from="now"/><d:timer name="answer" after="3s"/>Hello and welcome.</template></category>
    <category><d:event on="timer" name="introduced"/><template>introduced over</template></category>
    <category><d:event on="timer" name="answer"/><template>no answer</template></category>)"),
            o);
  auto greeting = h.send(EventKind::Speech, "left", "greet");
  ASSERT_EQ(greeting.size(), 1u);
  auto fired = h.wait(3.0);  // the greeting is still being said
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].utterance.text, "introduced over");
  h.send(EventKind::Finished, "", "", greeting[0].utterance.bml_id);
  EXPECT_TRUE(h.wait(2.9).empty());
  auto answer = h.wait(0.2);
  ASSERT_EQ(answer.size(), 1u);
  EXPECT_EQ(answer[0].utterance.text, "no answer");
}

TEST(Timers, CheckRefusesAFromThatIsNotNowOrEnd) {
  const auto problems = problems_of(aiml(R"(<category><pattern>GO</pattern><template><d:timer name="t" after="1s" from="later"/>go</template></category>)"));
  EXPECT_NE(problems.find("bad.aiml:2:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("from='later' must be now or end"), std::string::npos) << problems;
}

TEST(Attention, AVisitorAwayWhenANewStateBeginsIsHeardThere) {
  // He looked away while she greeted him (no question about it there); when the tour begins he is
  // still away, and the tour's "not interested" question comes when its first line ends, once.
  Harness h(aiml(R"(
    <d:state name="Greeting" initial="true">
      <category><d:event on="arrive"/><template><d:timer name="answer" after="20s"/>Hello!</template></category>
      <category><d:event on="timer" name="answer"/><template><d:goto state="Tour"/>Let us go.</template></category>
    </d:state>
    <d:state name="Tour">
      <category><d:event on="attention" value="away"/><template><d:goto state="Choice"/>Seems you are not interested.</template></category>
    </d:state>
    <d:state name="Choice"><category><pattern>NO</pattern><template>Carry on.</template></category></d:state>)"));
  h.send(EventKind::Arrive, "left");
  EXPECT_TRUE(h.send(EventKind::Attention, "left", "", "away").empty());
  auto outs = h.wait(20);
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0].utterance.text, "Let us go.");
  EXPECT_EQ(h.engine().state(), "Tour");  // heard when "Let us go." ends (thesis 5.3.1)
  auto asked = h.send(EventKind::Finished, "", "", outs[0].utterance.bml_id);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].utterance.text, "Seems you are not interested.");
  EXPECT_EQ(h.engine().state(), "Choice");
  EXPECT_TRUE(h.send(EventKind::Finished, "", "", asked[0].utterance.bml_id).empty());  // once
  // A visitor who speaks is with her: his look away is not asked about when a state begins.
  Harness spoke(aiml(R"(
    <d:state name="Greeting" initial="true">
      <category><d:event on="arrive"/><template>Hello!</template></category>
      <category><pattern>GO</pattern><template><d:goto state="Tour"/>Let us go.</template></category>
    </d:state>
    <d:state name="Tour">
      <category><d:event on="attention" value="away"/><template>Seems you are not interested.</template></category>
    </d:state>)"));
  spoke.send(EventKind::Arrive, "left");
  spoke.send(EventKind::Attention, "left", "", "away");
  EXPECT_EQ(spoke.send(EventKind::Speech, "left", "go").size(), 1u);
}


TEST(Addressee, SpeakerOtherAndPresent) {
  Harness h(aiml(R"(
    <category><pattern>ME</pattern><template>you</template></category>
    <category><pattern>OTHER</pattern><template d:to="other">the other one</template></category>
    <category><pattern>ALL</pattern><template d:to="present">everyone</template></category>)"));
  h.send(EventKind::Arrive, "left");
  EXPECT_EQ(h.send(EventKind::Speech, "left", "other").at(0).utterance.addressee, "left");  // nobody else
  h.send(EventKind::Arrive, "right");
  EXPECT_EQ(h.send(EventKind::Speech, "right", "me").at(0).utterance.addressee, "right");
  EXPECT_EQ(h.send(EventKind::Speech, "right", "other").at(0).utterance.addressee, "left");
  EXPECT_EQ(h.send(EventKind::Speech, "right", "all").at(0).utterance.addressee, "both");
  EXPECT_EQ(h.engine().variable("Addressee"), "both");
}

// The reply of a category reached by srai is that category's, so it goes where that one's d:to says
// ("yes it is" through YES * asks the other visitor, as "yes" does); a d:to of the forwarding
// template still wins.
TEST(Addressee, ACategoryReachedBySraiKeepsItsOwn) {
  Harness h(aiml(R"(
    <category><pattern>YES</pattern><template d:to="other">and you?</template></category>
    <category><pattern>YES *</pattern><template><srai>YES</srai></template></category>
    <category><pattern>SURE *</pattern><template d:to="speaker"><srai>YES</srai></template></category>)"));
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Arrive, "right");
  EXPECT_EQ(h.send(EventKind::Speech, "left", "yes").at(0).utterance.addressee, "right");
  const auto forwarded = h.send(EventKind::Speech, "left", "yes it is").at(0);
  EXPECT_EQ(forwarded.utterance.text, "and you?");
  EXPECT_EQ(forwarded.utterance.addressee, "right");
  EXPECT_EQ(h.engine().variable("Addressee"), "right");
  EXPECT_EQ(h.send(EventKind::Speech, "left", "sure it is").at(0).utterance.addressee, "left");
}

// The same for d:priority: "show it" through SHOW * is said alongside, as "show" is; a priority on
// the forwarding template still wins.
TEST(Priority, ACategoryReachedBySraiKeepsItsOwn) {
  Harness h(aiml(R"(
    <category><pattern>TELL</pattern><template>A long story.</template></category>
    <category><pattern>SHOW</pattern><template d:priority="merge">Look there.</template></category>
    <category><pattern>SHOW *</pattern><template><srai>SHOW</srai></template></category>
    <category><pattern>PLEASE *</pattern><template d:priority="interrupt"><srai>SHOW</srai></template></category>)"));
  h.send(EventKind::Arrive, "left");
  h.say("tell");
  EXPECT_EQ(h.send(EventKind::Speech, "left", "show").at(0).bml.priority, BmlPriority::Merge);
  const auto forwarded = h.send(EventKind::Speech, "left", "show it").at(0);
  EXPECT_EQ(forwarded.utterance.text, "Look there.");
  EXPECT_EQ(forwarded.bml.priority, BmlPriority::Merge);
  EXPECT_EQ(h.send(EventKind::Speech, "left", "please show").at(0).bml.priority, BmlPriority::Interrupt);
}

TEST(Bus, OutputsArePublishedWhenABusIsGiven) {
  struct RecordingBus final : Bus {
    std::vector<std::string> types;
    bool publish(Message m) override {
      types.push_back(m.type);
      return true;
    }
    Subscription subscribe(const std::string&, Handler, SubscribeOptions) override { return {}; }
    void end_of_stream(const std::string&) override {}
    void shutdown() override {}
    BusStats stats() const override { return {}; }
  } bus;
  EngineOptions o;
  o.bus = &bus;
  Harness h(aiml(R"(<category><pattern>HI</pattern><template>hello</template></category>)"), o);
  h.say("hi");
  EXPECT_EQ(bus.types, (std::vector<std::string>{"dialogue.utterance", "output.bml"}));
}

}  // namespace
}  // namespace dubravka::dialogue::testing
