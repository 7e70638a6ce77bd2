// States, events, timers, built-in variables, addressees and interruption bookkeeping.
#include <tuple>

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

const std::string kInterrupts = aiml(R"(
  <category><pattern>TELL</pattern><template>The walls are almost two kilometres long.</template></category>
  <category><d:event on="arrive"/><template>Welcome!</template></category>
  <category><d:event on="finished"/><template d:if="Interrupted == true">As I was saying: <d:resume/></template></category>)");

TEST(Interruptions, AnArrivalInterruptsAndTheStoryResumesAfterwards) {
  Harness h(kInterrupts);
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished, "", "", "bml1");
  auto story = h.send(EventKind::Speech, "left", "tell");
  ASSERT_EQ(story.size(), 1u);
  EXPECT_EQ(story[0].bml.priority, BmlPriority::Normal);  // nothing was being said
  auto welcome = h.send(EventKind::Arrive, "right");
  ASSERT_EQ(welcome.size(), 1u);
  EXPECT_EQ(welcome[0].bml.priority, BmlPriority::Interrupt);
  EXPECT_EQ(welcome[0].utterance.addressee, "right");
  EXPECT_EQ(h.engine().variable("Interrupted"), "true");
  // The replaced story block never finishes; only the welcome does.
  EXPECT_TRUE(h.send(EventKind::Finished, "", "", story[0].utterance.bml_id).empty());
  auto resumed = h.send(EventKind::Finished, "", "", welcome[0].utterance.bml_id);
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_EQ(resumed[0].utterance.text, "As I was saying: The walls are almost two kilometres long.");
  EXPECT_EQ(h.engine().variable("Interrupted"), "false");
}

TEST(Interruptions, AnAnswerCutOffByTheNextQuestionIsNotResumed) {
  // The next question is answered instead: saying the old answer again after it would be out of place.
  Harness h(kInterrupts);
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished, "", "", "bml1");
  auto story = h.send(EventKind::Speech, "left", "tell");
  ASSERT_EQ(story.size(), 1u);
  auto next = h.send(EventKind::Speech, "left", "tell");
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].bml.priority, BmlPriority::Interrupt);
  EXPECT_EQ(h.engine().variable("Interrupted"), "false");
  EXPECT_TRUE(h.send(EventKind::Finished, "", "", next[0].utterance.bml_id).empty());
}

TEST(Interruptions, ASentenceMostlySaidIsNotSaidAgain) {
  const std::string script = aiml(R"(
    <category><d:event on="arrive"/><template d:if="UserNumber == 1">Hello and welcome to Dubrovnik! I am Dubravka. Is this your first time here?</template><template>Welcome!</template></category>
    <category><d:event on="finished"/><template d:if="Interrupted == true">As I was asking: <d:resume/></template></category>)");
  // Cut off 1.2 s into its first sentence (five words, about 1.75 s at her pace): resumed from the next.
  // Cut off 0.3 s into it: that sentence again. Cut off well into its last one: nothing to resume.
  for (auto [reached, into, resumed] : {std::tuple{std::size_t{0}, 1.2, std::string("As I was asking: I am Dubravka. Is this your first time here?")},
                                        {std::size_t{0}, 0.3, std::string("As I was asking: Hello and welcome to Dubrovnik! I am Dubravka. Is this your first time here?")},
                                        {std::size_t{8}, 1.5, std::string()}}) {
    Harness h(script);
    auto greeting = h.send(EventKind::Arrive, "left");
    ASSERT_EQ(greeting.size(), 1u);
    h.advance(0.5);
    h.engine().progress(greeting[0].utterance.bml_id, reached, TimePoint{} + from_seconds(0.5));
    h.advance(into);
    auto welcome = h.send(EventKind::Arrive, "right");
    ASSERT_EQ(welcome.size(), 1u);
    EXPECT_EQ(welcome[0].bml.priority, BmlPriority::Interrupt);
    auto after = h.send(EventKind::Finished, "", "", welcome[0].utterance.bml_id);
    EXPECT_EQ(after.empty() ? std::string() : after[0].utterance.text, resumed) << "cut off " << into << " s into word " << reached;
  }
}

// A stop that waited behind a visitor's question and was replaced before its first sample is said
// as new afterwards, not as "As I was saying" (tour_two_visitors at 118.6 s said it of a stop never begun).
TEST(Interruptions, ALineCutOffBeforeItBeganIsSaidAsNew) {
  const std::string script = aiml(R"(
    <category><d:event on="arrive"/><template d:if="UserNumber == 1">The walls are almost two kilometres long. They are high.</template><template d:priority="interrupt">Welcome!</template></category>
    <category><d:event on="finished"/><template d:if="Interrupted == true and InterruptedUnsaid == true"><d:resume/></template><template d:if="Interrupted == true">As I was saying: <d:resume/></template></category>)");
  for (bool begun : {false, true}) {
    Harness h(script);
    auto story = h.send(EventKind::Arrive, "left");
    ASSERT_EQ(story.size(), 1u);
    h.engine().progress("another", 0, TimePoint{});  // the realizer reports when lines begin
    if (begun) h.engine().progress(story[0].utterance.bml_id, 0, TimePoint{});
    h.advance(0.2);
    auto welcome = h.send(EventKind::Arrive, "right");
    ASSERT_EQ(welcome.size(), 1u);
    EXPECT_EQ(h.engine().variable("InterruptedUnsaid"), begun ? "false" : "true");
    auto after = h.send(EventKind::Finished, "", "", welcome[0].utterance.bml_id);
    ASSERT_EQ(after.size(), 1u);
    EXPECT_EQ(after[0].utterance.text, std::string(begun ? "As I was saying: " : "") + "The walls are almost two kilometres long. They are high.");
  }
}

// d:resumable="false": "could you repeat?" cut off by a newcomer's welcome is not asked again as
// "As I was saying: Sorry, ..." (speech_collision said "As I was saying: Never mind, ..." three times);
// the story that request had itself cut off still is.
const std::string kNotResumable = aiml(R"(
  <category><d:event on="arrive"/><template d:if="UserNumber == 1">The walls are almost two kilometres long.</template><template>Welcome!</template></category>
  <category><d:event on="unrecognized"/><template d:resumable="false">Sorry, could you repeat that?</template></category>
  <category><d:event on="finished"/><template d:if="Interrupted == true">As I was saying: <d:resume/></template></category>)");

TEST(Interruptions, ALineMarkedNotResumableIsNotSaidAgainAfterAnInterruption) {
  Harness h(kNotResumable);
  auto story = h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished, "", "", story.at(0).utterance.bml_id);
  auto sorry = h.send(EventKind::Unrecognized, "left");
  ASSERT_EQ(sorry.size(), 1u);
  EXPECT_EQ(sorry[0].bml.priority, BmlPriority::Normal);  // nothing was being said
  auto welcome = h.send(EventKind::Arrive, "right");
  ASSERT_EQ(welcome.size(), 1u);
  EXPECT_EQ(welcome[0].bml.priority, BmlPriority::Interrupt);
  EXPECT_EQ(h.engine().variable("Interrupted"), "false");
  auto after = h.send(EventKind::Finished, "", "", welcome[0].utterance.bml_id);
  EXPECT_TRUE(after.empty()) << after.at(0).utterance.text;
}

TEST(Interruptions, WhatANotResumableLineCutOffIsStillResumed) {
  Harness h(kNotResumable);
  auto story = h.send(EventKind::Arrive, "left");
  ASSERT_EQ(story.size(), 1u);
  auto sorry = h.send(EventKind::Unrecognized, "left");  // cuts the story off at its start
  ASSERT_EQ(sorry.size(), 1u);
  EXPECT_EQ(h.engine().variable("Interrupted"), "true");
  auto welcome = h.send(EventKind::Arrive, "right");  // cuts the request off
  ASSERT_EQ(welcome.size(), 1u);
  auto after = h.send(EventKind::Finished, "", "", welcome[0].utterance.bml_id);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].utterance.text, "As I was saying: The walls are almost two kilometres long.");
  // A restarted dialogue keeps the mark of a line being said.
  h.send(EventKind::Finished, "", "", after[0].utterance.bml_id);
  auto again = h.send(EventKind::Unrecognized, "left");
  ASSERT_EQ(again.size(), 1u);
  Harness restarted(kNotResumable);
  restarted.engine().restore(h.engine().save());
  restarted.send(EventKind::Leave, "right");
  auto hello = restarted.send(EventKind::Arrive, "right");
  ASSERT_EQ(hello.size(), 1u);
  EXPECT_EQ(restarted.engine().variable("Interrupted"), "false");
}

TEST(Interruptions, CheckRefusesAResumableMarkThatIsNotTrueOrFalse) {
  const auto problems = problems_of(aiml(R"(<category><pattern>HI</pattern><template d:resumable="no">Hello.</template></category>)"));
  EXPECT_NE(problems.find("bad.aiml:2:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("d:resumable='no' must be true or false"), std::string::npos) << problems;
  EXPECT_EQ(problems_of(aiml(R"(<category><pattern>HI</pattern><template d:resumable="false">Hello.</template></category>)")), "");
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

TEST(Interruptions, ATemplateWithoutWordsCutsNothingOff) {
  Harness h(aiml(R"(
    <d:variable name="Seen" type="int"/>
    <category><pattern>TELL</pattern><template>A long story.</template></category>
    <category><d:event on="leave"/><template><d:set var="Seen" add="1"/></template></category>
    <category><d:event on="finished"/><template d:if="Interrupted == true">Again: <d:resume/></template></category>)"));
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Arrive, "right");
  h.say("tell");
  EXPECT_TRUE(h.send(EventKind::Leave, "right").empty());
  EXPECT_EQ(h.engine().variable("Interrupted"), "false");
  EXPECT_TRUE(h.send(EventKind::Finished).empty());  // the story was not cut off, so nothing is resumed
}

// A line that ends with a question is asked again when resumed, not told on: InterruptedQuestion
// lets the script say "As I was asking" for it and "As I was saying" for narration.
TEST(Interruptions, AQuestionCutOffIsKnownAsOne) {
  Harness h(aiml(R"(
    <category><d:event on="arrive"/><template>Welcome. Would you like a tour?</template></category>
    <category><d:event on="observer"/><template>A long story. It goes on.</template></category>
    <category><pattern>WAIT</pattern><template>Yes?</template></category>
    <category><d:event on="finished"/>
      <template d:if="InterruptedQuestion == true">As I was asking: <d:resume/></template>
      <template d:if="Interrupted == true">As I was saying: <d:resume/></template>
    </category>)"));
  h.send(EventKind::Arrive, "left");
  h.say("wait");
  EXPECT_EQ(h.engine().variable("InterruptedQuestion"), "true");
  auto again = h.send(EventKind::Finished);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].utterance.text, "As I was asking: Welcome. Would you like a tour?");
  EXPECT_EQ(h.engine().variable("InterruptedQuestion"), "false");
  h.send(EventKind::Finished);
  h.send(EventKind::Observer);
  h.say("wait");
  EXPECT_EQ(h.engine().variable("Interrupted"), "true");
  EXPECT_EQ(h.engine().variable("InterruptedQuestion"), "false");
  again = h.send(EventKind::Finished);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].utterance.text, "As I was saying: A long story. It goes on.");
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
