// The tour script when a visitor's answer to her yes/no question is not understood: she asks that
// question again (not "could you repeat your question"), and a second miss starts the tour instead of
// "I don't know a response to your question" said to an answer.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

std::string reply(std::vector<Output> outs) { return outs.empty() ? "" : outs.back().utterance.text; }

TEST(UnheardAnswer, TheFirstTimeQuestionIsAskedAgainThenTheTourStarts) {
  Harness h(tour_script());
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished);
  EXPECT_EQ(reply(h.send(EventKind::Unrecognized, "left")), "Sorry, I did not catch that. Is this your first time in Dubrovnik?");
  h.send(EventKind::Finished);
  EXPECT_EQ(reply(h.send(EventKind::Unrecognized, "left")), "Never mind, let me simply show you around.");
  EXPECT_EQ(h.engine().state(), "Tour");
}

// Speech over her greeting: she does not ask twice. "Sorry, I did not catch that", then "As I was
// asking" from the sentence it cut off, which ends with the question.
TEST(UnheardAnswer, SpeechOverHerQuestionIsFollowedByTheRestOfIt) {
  Harness h(tour_script());
  h.send(EventKind::Arrive, "left");
  h.advance(4);
  EXPECT_EQ(reply(h.send(EventKind::Unrecognized, "left")), "Sorry, I did not catch that.");
  h.advance(2);
  const auto rest = reply(h.send(EventKind::Finished));
  EXPECT_EQ(rest.rfind("As I was asking: I am Dubravka", 0), 0u) << rest;
  EXPECT_NE(rest.find("Is this your first time in Dubrovnik?"), std::string::npos) << rest;
}

TEST(UnheardAnswer, AnAnswerHeardAfterTheRequestIsTaken) {
  Harness h(tour_script());
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished);
  h.send(EventKind::Unrecognized, "left");
  h.send(EventKind::Finished);
  EXPECT_NE(h.say("yes").find("in for a treat"), std::string::npos);
}

TEST(UnheardAnswer, WordsThatAnswerNothingGetTheQuestionAndTheTopics) {
  Harness h(tour_script());
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished);
  const auto said = h.say("a fuel sleep the means tell");
  EXPECT_NE(said.find("Is this your first time in Dubrovnik?"), std::string::npos) << said;
  EXPECT_NE(said.find("sights of the old town"), std::string::npos) << said;
}

TEST(UnheardAnswer, TheOfferIsAskedAgainInChoice) {
  Harness h(tour_script());
  reach_the_offer(h);
  ASSERT_EQ(h.engine().state(), "Choice");
  h.send(EventKind::Finished);  // the offer was said
  EXPECT_EQ(reply(h.send(EventKind::Unrecognized, "right")), "Sorry, I did not catch that. Would you like to hear something else?");
}

TEST(UnheardAnswer, InTheTourItIsStillTheQuestionThatIsAskedFor) {
  Harness h(tour_script());
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished);
  h.say("yes");
  h.send(EventKind::Finished);
  ASSERT_EQ(h.engine().state(), "Tour");
  EXPECT_EQ(reply(h.send(EventKind::Unrecognized, "left")).rfind("Sorry, I did not understand you. Could you repeat your question", 0), 0u);
}

}  // namespace
}  // namespace dubravka::dialogue::testing
