// The expectation kinds of expected.json, checked on hand-made message streams on a real LocalBus:
// each kind met and not met, and unknown kinds named with their file and entry.
#include <gtest/gtest.h>

#include <sstream>

#include "dubravka/kiosk/session_check.hpp"
#include "message_stream.hpp"

namespace dubravka::kiosk {
namespace {

using test::expect;
using test::kStart;

class SessionCheckTest : public ::testing::Test {
 protected:
  SessionCheckTest() : check_(bus_, kStart), stream_(bus_) {}
  // The verdict on one action (or situation) after the stream so far.
  CheckResult judge(const Expectation& e, bool action = true) {
    expected_.file = "/sessions/demo/expected.json";
    expected_.situations.clear();
    expected_.actions.clear();
    (action ? expected_.actions : expected_.situations).push_back(e);
    auto results = check_.check(expected_);
    EXPECT_EQ(results.size(), 1u);
    return results.at(0);
  }

  LocalBus bus_;
  SessionCheck check_;
  test::MessageStream stream_;
  SessionExpectations expected_;
};

TEST_F(SessionCheckTest, AnUtteranceCountsFromItsFirstAudioSample) {
  // The dialogue.utterance origin is the line's first audio sample (converse stamps it so).
  stream_.line(4.2, "left", "Hello and welcome to Dubrovnik!", "bml1");
  EXPECT_TRUE(judge(expect("utterance", 4.0, 5.0, {{"addressee", "left"}, {"text_contains", "welcome"}})).met);
  EXPECT_TRUE(judge(expect("utterance", 4.0, 5.0, {{"contains", "welcome"}})).met);  // the older field name
  const CheckResult early = judge(expect("utterance", 2.0, 4.0, {{"addressee", "left"}}));
  EXPECT_FALSE(early.met);
  EXPECT_EQ(early.detail, "such lines at 4.2 s (1 lines in all)");
  EXPECT_FALSE(judge(expect("utterance", 4.0, 5.0, {{"addressee", "right"}})).met);
  EXPECT_FALSE(judge(expect("utterance", 4.0, 5.0, {{"text_contains", "goodbye"}})).met);
}

TEST_F(SessionCheckTest, NoUtteranceFailsOnAnyLineStartingInTheWindow) {
  stream_.line(8.5, "both", "Goodbye! Thank you for visiting.", "bml4");
  EXPECT_TRUE(judge(expect("no_utterance", 2.0, 8.4)).met);
  EXPECT_TRUE(judge(expect("no_utterance", 8.6, 12.0)).met);
  const CheckResult r = judge(expect("no_utterance", 8.0, 9.0));
  EXPECT_FALSE(r.met);
  EXPECT_NE(r.detail.find("8.50 s to both: 'Goodbye!"), std::string::npos) << r.detail;
}

TEST_F(SessionCheckTest, GazeShareIsMeasuredFromThePoseStream) {
  // 10 poses a second over 0-10 s: on the left user (+29 degrees, her left) until 8 s, then on the right.
  for (int i = 0; i < 100; ++i) stream_.pose(i * 0.1, i < 80 ? 29.0 : -29.0);
  EXPECT_TRUE(judge(expect("gaze", 0.0, 10.0, {{"target", "left"}, {"min_share", 0.7}})).met);
  const CheckResult right = judge(expect("gaze", 0.0, 10.0, {{"target", "right"}, {"min_share", 0.7}}));
  EXPECT_FALSE(right.met);
  EXPECT_NE(right.detail.find("gaze on right 20 % < 70 % (left 80 %, right 20 %"), std::string::npos) << right.detail;
  EXPECT_TRUE(judge(expect("gaze", 8.0, 10.0, {{"target", "right"}})).met);  // min_share 0.7 by default
  // Straight ahead is on neither user.
  stream_.pose(10.0, 0.0);
  stream_.pose(10.4, 0.0);
  EXPECT_FALSE(judge(expect("gaze", 10.0, 10.5, {{"target", "left"}, {"min_share", 0.1}})).met);
  // Past the stream's end nothing is seen: not met, and said why.
  EXPECT_EQ(judge(expect("gaze", 20.0, 22.0, {{"target", "left"}})).detail, "no realizer.pose with gaze.yaw_deg in the window");
  EXPECT_NE(judge(expect("gaze", 0.0, 10.0, {{"target", "up"}})).detail.find("gaze needs \"target\""), std::string::npos);
  EXPECT_NE(judge(expect("gaze", 0.0, 10.0, {{"target", "left"}, {"min_share", 1.5}})).detail.find("\"min_share\" must be a number"),
            std::string::npos);
}

TEST_F(SessionCheckTest, LocomotionFromThePoseStreamsRootPosition) {
  // She stands at her place until 2 s, walks 0.6 m toward the left user by 4 s, and back by 8 s.
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.1;
    const double x = t < 2 ? 0 : t < 4 ? 0.3 * (t - 2) : t < 6 ? 0.6 : t < 8 ? 0.6 - 0.3 * (t - 6) : 0;
    stream_.pose(t, 0.0, {static_cast<float>(x), 0, static_cast<float>(x / 2)});
  }
  EXPECT_TRUE(judge(expect("locomotion", 1.5, 4.5, {{"toward", "left"}})).met);
  EXPECT_FALSE(judge(expect("locomotion", 1.5, 4.5, {{"toward", "right"}})).met);
  EXPECT_FALSE(judge(expect("locomotion", 1.5, 4.5, {{"toward", "home"}})).met);
  EXPECT_TRUE(judge(expect("locomotion", 5.5, 9.0, {{"toward", "home"}})).met);
  const CheckResult still = judge(expect("locomotion", 4.5, 5.8, {{"toward", "left"}}));
  EXPECT_FALSE(still.met);
  EXPECT_NE(still.detail.find("she came 0.00 m closer to left"), std::string::npos) << still.detail;
}

TEST_F(SessionCheckTest, LocomotionWithoutAPoseStreamFromTheRealizersFeedback) {
  stream_.bml(3.0, R"(<bml id="bml2" characterId="dubravka"><locomotion id="approach" target="user.right" manner="WALK"/></bml>)");
  stream_.sync(3.1, "bml2", "approach", "start");
  stream_.bml(9.0, R"(<bml id="bml5" characterId="dubravka"><locomotion id="return" target="city.gate" manner="WALK"/></bml>)");
  EXPECT_TRUE(judge(expect("locomotion", 3.0, 4.0, {{"toward", "right"}})).met);
  EXPECT_FALSE(judge(expect("locomotion", 3.0, 4.0, {{"toward", "left"}})).met);
  // Asked for, never started: not done.
  const CheckResult home = judge(expect("locomotion", 8.0, 12.0, {{"toward", "home"}}));
  EXPECT_FALSE(home.met);
  EXPECT_NE(home.detail.find("started at none"), std::string::npos) << home.detail;
}

TEST_F(SessionCheckTest, AnswerLatencyRunsFromTheEndOfTheVisitorsTurn) {
  // A question with a pause (two voice segments), answered 0.4 s after its end.
  stream_.speech(5.0, 6.0, "left", "how old are the walls");
  stream_.speech(6.3, 7.0, "left");
  stream_.line(7.4, "left", "The walls are about seven hundred years old.", "bml3");
  // A second question answered 1.5 s late.
  stream_.speech(12.0, 13.0, "right", "where is the cathedral");
  stream_.line(14.5, "right", "Near the Rector's Palace.", "bml4");
  EXPECT_TRUE(judge(expect("answer_latency", 4.5, 7.2, {{"max_s", 0.7}})).met);
  const CheckResult late = judge(expect("answer_latency", 11.5, 13.2, {{"max_s", 0.7}}));
  EXPECT_FALSE(late.met);
  EXPECT_EQ(late.detail, "1.50 s from the speech end at 13.00 s to the line at 14.50 s (at most 0.70 s wanted)");
  EXPECT_FALSE(judge(expect("answer_latency", 4.5, 13.2, {{"max_s", 0.7}})).met);  // the worst turn counts
  stream_.speech(20.0, 21.0, "left");
  EXPECT_EQ(judge(expect("answer_latency", 19.0, 22.0, {{"max_s", 0.7}})).detail, "no line after the visitor's speech ending at 21.00 s");
  EXPECT_EQ(judge(expect("answer_latency", 30.0, 32.0, {{"max_s", 0.7}})).detail, "no visitor speech ends in the window");
  EXPECT_EQ(judge(expect("answer_latency", 4.5, 7.2)).detail, "answer_latency needs \"max_s\"");
}

TEST_F(SessionCheckTest, AttentionSituation) {
  stream_.users(1.0, 1, "arrival", "left", "agent", "");
  stream_.users(4.0, 1, "attention", "left", "away", "");
  EXPECT_TRUE(judge(expect("attention", 3.5, 5.0, {{"area", "left"}, {"attention", "away"}}), false).met);
  EXPECT_FALSE(judge(expect("attention", 1.0, 3.0, {{"area", "left"}, {"attention", "away"}}), false).met);
  EXPECT_FALSE(judge(expect("attention", 3.5, 5.0, {{"area", "right"}, {"attention", "away"}}), false).met);
}

TEST_F(SessionCheckTest, UnknownKindsNameTheFileAndTheEntry) {
  const CheckResult action = judge(expect("wave", 1.0, 2.0, {}, 31));
  EXPECT_FALSE(action.met);
  EXPECT_EQ(action.detail,
            "unknown action 'wave' (/sessions/demo/expected.json line 31; known: utterance, no_utterance, gaze, locomotion, answer_latency)");
  std::ostringstream out;
  EXPECT_EQ(print_check({action}, out), 1);
  EXPECT_EQ(out.str().rfind("expected.json:31: wave 1-2 s: NOT MET (unknown action 'wave'", 0), 0u) << out.str();
  const CheckResult situation = judge(expect("dancing", 1.0, 2.0, {}, 12), false);
  EXPECT_NE(situation.detail.find("unknown situation 'dancing' (/sessions/demo/expected.json line 12;"), std::string::npos);
}

}  // namespace
}  // namespace dubravka::kiosk
