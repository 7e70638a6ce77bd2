// Interruptions: what is cut off, what is resumed and how (thesis 5.3: an utterance resumes from
// the sentence where it stopped), and what is never said again.
#include <tuple>

#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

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
// A line queued behind the one she is saying (an offer whose timer ran out while she tells a stop) never began
// when a question cut both off: it is said after the resumed part, not lost while its template's
// effects stay (its state waits for an answer to a question nobody heard).
TEST(Interruptions, ALineQueuedBehindTheCutOffOneIsSaidAfterIt) {
  const std::string script = aiml(R"(
    <category><d:event on="arrive"/><template><d:timer name="offer" after="1s"/>The walls are almost two kilometres long. They are high.</template></category>
    <category><d:event on="timer" name="offer"/><template>Would you like to hear something else?</template></category>
    <category><pattern>HOW OLD *</pattern><template>Seven centuries.</template></category>
    <category><d:event on="finished"/><template d:if="Interrupted == true and InterruptedUnsaid == true"><d:resume/></template><template d:if="Interrupted == true">As I was saying: <d:resume/></template></category>)");
  for (bool front_said : {false, true}) {
    Harness h(script);
    auto story = h.send(EventKind::Arrive, "left");
    ASSERT_EQ(story.size(), 1u);
    auto offer = h.wait(1.0);
    ASSERT_EQ(offer.size(), 1u);
    EXPECT_EQ(offer[0].bml.priority, BmlPriority::Normal);
    h.engine().progress(story[0].utterance.bml_id, front_said ? 7 : 0, TimePoint{});
    h.advance(front_said ? 3.0 : 0.2);
    auto answer = h.send(EventKind::Speech, "left", "how old is it");
    ASSERT_EQ(answer.size(), 1u);
    EXPECT_EQ(answer[0].bml.priority, BmlPriority::Interrupt);
    auto after = h.send(EventKind::Finished, "", "", answer[0].utterance.bml_id);
    ASSERT_EQ(after.size(), 1u) << "front said: " << front_said;
    EXPECT_EQ(after[0].utterance.text, front_said ? "Would you like to hear something else?"
                                                  : "As I was saying: The walls are almost two kilometres long. They are high. "
                                                    "Would you like to hear something else?");
  }
}

}  // namespace
}  // namespace dubravka::dialogue::testing
