// Scenario tests: scripts/dubrovnik.aiml driven by the event files in data/, one per situation of
// the thesis's interaction example (5.5). Each run is compared with its expected transcript
// (utterances and BML); the targeted tests below check the point of each situation directly, so a
// carelessly regenerated transcript cannot hide a regression.
// Set DUBRAVKA_UPDATE_EXPECTED=1 to rewrite the expected files after a deliberate change, and
// read the diff before committing it.
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "dubravka/dialogue/transcript.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

const std::string kData = std::string(DUBRAVKA_TEST_DATA) + "/data/";

std::shared_ptr<const Script> dubrovnik() {
  static auto load = load_script(std::string(DUBRAVKA_SCRIPTS_DIR) + "/dubrovnik.aiml");
  return load.script;
}

// As the kiosk runs it (kiosk/src/kiosk.cpp): a timer its template starts with a line runs from the end of
// that line (the events files' `finished`), not from the decision.
EngineOptions as_in_the_kiosk() {
  EngineOptions o;
  o.timers_after_speech = true;
  return o;
}

// Events run as the kiosk runs them; the engine and its clock stay for what a test does next.
struct KioskRun {
  VirtualClock clock;
  Engine engine{dubrovnik(), clock, as_in_the_kiosk()};
  std::vector<Output> outputs;
};

std::unique_ptr<KioskRun> run_in_the_kiosk(std::istream& events, const std::string& name, Duration tail) {
  auto k = std::make_unique<KioskRun>();
  auto run = run_events(k->engine, k->clock, events, name, TimePoint{}, tail);
  for (auto& d : run.problems) ADD_FAILURE() << d.to_string();
  k->outputs = std::move(run.outputs);
  return k;
}

std::unique_ptr<KioskRun> run_in_the_kiosk(const std::string& events, const std::string& name, Duration tail) {
  std::istringstream in(events);
  return run_in_the_kiosk(in, name, tail);
}

std::vector<Output> run_scenario(const std::string& name) {
  std::ifstream in(kData + name + ".events.jsonl");
  EXPECT_TRUE(in) << "missing " << name;
  auto k = run_in_the_kiosk(in, name, std::chrono::seconds(60));
  for (auto& w : k->engine.warnings()) ADD_FAILURE() << "run-time warning: " << w;
  return k->outputs;
}

std::string transcript(const std::vector<Output>& outputs) {
  std::string out;
  for (auto& o : outputs) out += format_output(o, TimePoint{}) + "\n    " + o.bml.xml + "\n";
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Dubrovnik, ScriptLoadsWithoutProblems) {
  auto load = load_script(std::string(DUBRAVKA_SCRIPTS_DIR) + "/dubrovnik.aiml");
  std::string problems;
  for (auto& p : load.problems) problems += p.to_string() + "\n";
  EXPECT_TRUE(load.problems.empty()) << problems;
  ASSERT_TRUE(load.usable());
  EXPECT_GT(category_count(*load.script), 100u);
}

class Scenario : public ::testing::TestWithParam<std::string> {};

TEST_P(Scenario, MatchesTheExpectedTranscript) {
  auto actual = transcript(run_scenario(GetParam()));
  auto path = kData + GetParam() + ".expected.txt";
  if (std::getenv("DUBRAVKA_UPDATE_EXPECTED")) {
    std::ofstream(path) << actual;
    GTEST_SKIP() << "rewrote " << path;
  }
  EXPECT_EQ(read_file(path), actual) << "expected transcript " << path;
}

TEST_P(Scenario, IsTheSameOnEveryRun) { EXPECT_EQ(transcript(run_scenario(GetParam())), transcript(run_scenario(GetParam()))); }

INSTANTIATE_TEST_SUITE_P(Dubrovnik, Scenario,
                         ::testing::Values("01_waiting_and_welcome", "02_second_visitor_interrupts",
                                           "03_request_recovery", "04_speech_collision", "05_decreased_attention",
                                           "06_one_visitor_leaves", "07_last_visitor_leaves", "08_observer_invited",
                                           "09_topic_questions", "10_interaction_example"));

// ---- the point of each situation --------------------------------------------------------------

bool says(const Output& o, const std::string& part) { return o.utterance.text.find(part) != std::string::npos; }
bool bml_has(const Output& o, const std::string& part) { return o.bml.xml.find(part) != std::string::npos; }

TEST(DubrovnikSituations, WelcomeApproachesAsksAndStartsTheTourUnanswered) {
  auto outs = run_scenario("01_waiting_and_welcome");
  ASSERT_EQ(outs.size(), 4u);
  EXPECT_TRUE(says(outs[0], "Step a little closer"));
  EXPECT_EQ(outs[1].utterance.addressee, "left");
  EXPECT_TRUE(says(outs[1], "Is this your first time in Dubrovnik?"));
  EXPECT_TRUE(bml_has(outs[1], R"(<locomotion id="approach" target="near.user.left" manner="WALK"/>)")) << outs[1].bml.xml;
  EXPECT_TRUE(bml_has(outs[1], "WAVE"));
  EXPECT_EQ(outs[2].trigger, "timer answer");  // nobody answered within 20 s
  // As in the kiosk: from the end of her question (22 s), not from when it was decided (10 s).
  EXPECT_EQ(outs[2].time, TimePoint{} + std::chrono::seconds(42));
  EXPECT_TRUE(says(outs[3], "Pile Gate"));     // the first stop
}

TEST(DubrovnikSituations, SecondVisitorIsWelcomedThenTheStopIsToldAgain) {
  auto outs = run_scenario("02_second_visitor_interrupts");
  ASSERT_GE(outs.size(), 6u);
  EXPECT_TRUE(says(outs[2], "Pile Gate"));
  EXPECT_EQ(outs[3].utterance.addressee, "right");
  EXPECT_EQ(outs[3].bml.priority, BmlPriority::Interrupt);
  EXPECT_TRUE(says(outs[3], "the city walls"));
  // Cut 7 s in: its first sentence (4.9 s at her pace) was said, the rest is told again.
  EXPECT_TRUE(says(outs[4], "As I was saying: Around us run the city walls"));
  EXPECT_EQ(outs[4].utterance.addressee, "both");
  EXPECT_TRUE(says(outs[5], "Stradun"));  // then the tour goes on
}

TEST(DubrovnikSituations, TwoStageRecovery) {
  auto outs = run_scenario("03_request_recovery");
  std::vector<std::string> texts;
  for (auto& o : outs) texts.push_back(o.utterance.text);
  ASSERT_GE(texts.size(), 8u);
  EXPECT_TRUE(says(outs[3], "Could you repeat your question"));
  EXPECT_TRUE(says(outs[4], "between one and a half and two hours"));
  EXPECT_TRUE(says(outs[5], "As I was saying: Most of what you see"));  // from the sentence cut off
  EXPECT_TRUE(says(outs[6], "Could you repeat your question"));
  EXPECT_TRUE(says(outs[7], "I'm sorry. I don't know a response to your question."));
  for (int i : {3, 4, 6, 7}) EXPECT_EQ(outs[i].utterance.addressee, "left");
}

TEST(DubrovnikSituations, CollisionGivesTheTurnToOneVisitorThenTheOther) {
  auto outs = run_scenario("04_speech_collision");
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "one by one"); });
  ASSERT_NE(it, outs.end());
  EXPECT_EQ(it->utterance.addressee, "left");
  EXPECT_EQ(it->bml.priority, BmlPriority::Interrupt);
  EXPECT_TRUE(bml_has(*it, R"(<pointing id="point1" target="user.left")"));
  ASSERT_GE(outs.end() - it, 5);
  EXPECT_TRUE(says(it[1], "twenty-five metres high"));
  EXPECT_EQ(it[1].utterance.addressee, "left");
  EXPECT_TRUE(says(it[2], "And now you, please"));
  EXPECT_EQ(it[2].utterance.addressee, "right");
  EXPECT_TRUE(says(it[3], "thirty-five to forty euros"));
  EXPECT_EQ(it[3].utterance.addressee, "right");
  EXPECT_TRUE(says(it[4], "As I was saying: Most of what you see"));  // from the sentence cut off
}

// With two visitors she answers the one who said it was a first visit looking at him, and turns to the
// other for her question at its second sentence.
TEST(DubrovnikSituations, TheFirstAnswerIsTakenLookingAtItsSpeakerThenTheOtherIsAsked) {
  auto outs = run_scenario("04_speech_collision");
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "Wonderful, a first visit!"); });
  ASSERT_NE(it, outs.end());
  EXPECT_EQ(it->utterance.addressee, "right");
  EXPECT_TRUE(bml_has(*it, R"(<gazeShift id="gaze1" target="user.left" influence="HEAD" start="speech1:start"/>)")) << it->bml.xml;
  EXPECT_TRUE(bml_has(*it, R"(<gazeShift id="gaze2" target="user.right" influence="HEAD" start="speech1:w4"/>)")) << it->bml.xml;
}

// speech_collision: "one by one ... You can be the first one" ended, and at once (before the first
// visitor had asked anything) she turned to the other: "And now you, please".
TEST(DubrovnikSituations, AfterACollisionTheSecondVisitorIsAskedOnlyOnceTheFirstWasAnswered) {
  auto run = run_in_the_kiosk(R"({"t":0,"event":"arrive","area":"left"}
{"t":1,"event":"arrive","area":"right"}
{"t":12,"event":"finished"}
{"t":14,"event":"speech","area":"left","text":"yes"}
{"t":17,"event":"speech","area":"right","text":"no, I have been here before"}
{"t":20,"event":"finished"}
{"t":25,"event":"unrecognized","area":"right"}
{"t":30,"event":"collision"}
{"t":34,"event":"finished"}
{"t":36,"event":"speech","area":"left","text":"How high are the walls?"}
{"t":40,"event":"finished"}
)", "collision", std::chrono::seconds(5));
  auto& outs = run->outputs;
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "one by one"); });
  ASSERT_NE(it, outs.end());
  ASSERT_GE(outs.end() - it, 3);
  // The request to repeat that the collision cut off is over: no "let us go on" while she waits.
  EXPECT_TRUE(says(it[1], "twenty-five metres high")) << it[1].utterance.text;
  EXPECT_TRUE(says(it[2], "And now you, please")) << it[2].utterance.text;
  EXPECT_EQ(it[2].time, TimePoint{} + std::chrono::seconds(40));
}

// speech_collision: "And now you, please. What was your question?" ended, and at once, before that
// visitor could ask, she went on with the stop ("As I was saying", cut off by his question 1 s later).
// She waits for the question she asked for; with no question, the other's turn or the tour goes on.
std::vector<Output> after_a_collision(const std::string& then) {
  auto run = run_in_the_kiosk(R"({"t":0,"event":"arrive","area":"left"}
{"t":1,"event":"arrive","area":"right"}
{"t":12,"event":"finished"}
{"t":14,"event":"speech","area":"left","text":"yes"}
{"t":17,"event":"finished"}
{"t":18,"event":"speech","area":"right","text":"no"}
{"t":22,"event":"finished"}
{"t":30,"event":"collision"}
{"t":34,"event":"finished"}
)" + then, "turns", std::chrono::seconds(8));
  return std::move(run->outputs);
}

std::string said_from(const std::vector<Output>& outs, double from_s) {
  std::string out;
  for (const Output& o : outs)
    if (o.time >= TimePoint{} + from_seconds(from_s))
      out += std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(o.time - TimePoint{}).count()) + " " +
             o.utterance.addressee + ": " + o.utterance.text.substr(0, 24) + "\n";
  return out;
}

TEST(DubrovnikSituations, SheWaitsForTheQuestionSheAskedFor) {
  auto outs = after_a_collision(R"({"t":36,"event":"speech","area":"left","text":"How high are the walls?"}
{"t":40,"event":"finished"}
{"t":43,"event":"finished"}
{"t":46.5,"event":"speech","area":"right","text":"when were the walls built"}
{"t":51,"event":"finished"}
)");
  const auto said = said_from(outs, 36);
  EXPECT_EQ(said, "36000 left: On the land side the wal\n"
                  "40000 right: And now you, please. Wha\n"
                  "46500 right: The first walls were bui\n"
                  "51000 both: As I was saying: Most of\n") << said;
}

TEST(DubrovnikSituations, WithNoQuestionTheOtherGetsTheTurnThenTheTourGoesOn) {
  auto outs = after_a_collision(R"({"t":43,"event":"finished"}
{"t":51,"event":"finished"}
)");
  const auto said = said_from(outs, 34);
  // 6 s after "You can be the first one" ended, 5 s after "Then you" ended.
  EXPECT_EQ(said, "40000 right: Then you, please. What w\n"
                  "48000 both: Well then, let us go on.\n"
                  "51000 both: As I was saying: Most of\n") << said;
}

// A collision while she asks whether it is a first visit, and then nobody speaks: "Never mind" and the
// tour. Before, the first stop waited for ever for the first visitor's turn.
TEST(DubrovnikSituations, ACollisionBeforeTheTourDoesNotHoldTheTourForEver) {
  auto run = run_in_the_kiosk(R"({"t":0,"event":"arrive","area":"left"}
{"t":1,"event":"arrive","area":"right"}
{"t":5,"event":"collision"}
{"t":9,"event":"finished"}
{"t":32,"event":"finished"}
)", "collision first", std::chrono::seconds(2));
  const auto said = said_from(run->outputs, 9);
  EXPECT_EQ(said, "29000 both: Never mind, let me simpl\n"
                  "32000 both: We are standing at the P\n") << said;
}

// speech_collision: "And now you, please. What was your question?" cut off in its second sentence by
// that visitor's question. Once he is answered, the invitation he took is not said again ("As I was
// saying: What was your question?" at 71 s): the line is d:resumable="false". The tour goes on instead.
// Both visitors answered first, so the collision cuts the first stop.
TEST(DubrovnikSituations, AnInvitationToAskThatTheVisitorTookIsNotResumed) {
  auto run = run_in_the_kiosk(R"({"t":0,"event":"arrive","area":"left"}
{"t":5,"event":"arrive","area":"right"}
{"t":16,"event":"finished"}
{"t":18,"event":"speech","area":"left","text":"no"}
{"t":22,"event":"finished"}
{"t":23,"event":"speech","area":"right","text":"yes"}
{"t":27,"event":"finished"}
{"t":30,"event":"collision"}
{"t":34,"event":"finished"}
{"t":35,"event":"speech","area":"left","text":"How high are the walls?"}
{"t":40,"event":"finished"}
)", "invitation", std::chrono::seconds(1));
  auto it = std::find_if(run->outputs.begin(), run->outputs.end(), [](const Output& o) { return says(o, "And now you, please"); });
  ASSERT_NE(it, run->outputs.end()) << transcript(run->outputs);
  const std::string invitation = it->utterance.bml_id;
  run->engine.progress(invitation, 4, TimePoint{} + from_seconds(41.2));  // "What was your question?" begun
  run->clock.advance(from_seconds(0.3));
  InputEvent question;
  question.kind = EventKind::Speech;
  question.area = "right";
  question.text = "when were the walls built";
  question.time = run->clock.now();
  auto answer = run->engine.handle(question);
  ASSERT_EQ(answer.size(), 1u);
  EXPECT_EQ(answer[0].bml.priority, BmlPriority::Interrupt);
  run->clock.advance(from_seconds(6));
  InputEvent finished;
  finished.kind = EventKind::Finished;
  finished.value = answer[0].utterance.bml_id;
  finished.time = run->clock.now();
  auto after = run->engine.handle(finished);
  for (const Output& o : after) EXPECT_FALSE(says(o, "What was your question")) << o.utterance.text;
  ASSERT_FALSE(after.empty());
  // The stop the collision cut off goes on from its cut sentence.
  EXPECT_TRUE(says(after[0], "As I was saying: Around us run the city walls")) << after[0].utterance.text;
}

// tour_two_visitors: "Never mind, let me simply show you around" cut off at once by speech that was
// not understood; "could you repeat?" got no repeat, and she then stood silent for 40 s (nothing was
// left to resume and no line was ending to take the tour on).
TEST(DubrovnikSituations, NoRepeatAfterAnInterruptedNeverMindTakesTheTourOn) {
  // The answer timer runs 20 s from the end of her question (12 s): "Never mind" at 32 s.
  auto run = run_in_the_kiosk(R"({"t":0,"event":"arrive","area":"left"}
{"t":12,"event":"finished"}
{"t":32.5,"event":"unrecognized","area":"left"}
{"t":36,"event":"finished"}
{"t":49,"event":"finished"}
)", "no repeat", std::chrono::seconds(5));
  std::vector<std::string> said;
  for (const Output& o : run->outputs) said.push_back(o.utterance.text.substr(0, 30));
  ASSERT_EQ(said.size(), 5u) << ::testing::PrintToString(said);
  EXPECT_TRUE(says(run->outputs[1], "Never mind"));
  EXPECT_TRUE(says(run->outputs[2], "Could you repeat"));
  EXPECT_TRUE(says(run->outputs[3], "go on with the tour"));
  EXPECT_EQ(run->outputs[1].time, TimePoint{} + std::chrono::seconds(32));
  EXPECT_EQ(run->outputs[3].time, TimePoint{} + std::chrono::seconds(46));  // 10 s after "could you repeat" ended
  EXPECT_TRUE(says(run->outputs[4], "We are standing at the Pile Gate"));
}

TEST(DubrovnikSituations, LowAttentionWaitsForTheSentenceThenOffersSomethingElse) {
  auto outs = run_scenario("05_decreased_attention");
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "not interested"); });
  ASSERT_NE(it, outs.end());
  EXPECT_EQ(it->bml.priority, BmlPriority::Normal);  // heard when the stop ends (they were still away), then said
  EXPECT_EQ(it->time, TimePoint{} + std::chrono::seconds(45));
  EXPECT_TRUE(says(*it, "Would you like to hear something else?"));
  ASSERT_NE(it + 1, outs.end());
  EXPECT_TRUE(says(it[1], "founded in the seventh century"));
  EXPECT_EQ(it[1].utterance.addressee, "right");
  EXPECT_EQ(std::count_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "not interested"); }), 1);
}

TEST(DubrovnikSituations, OneLeavesAndGetsAGoodbyeTwoSecondsLater) {
  auto outs = run_scenario("06_one_visitor_leaves");
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "Bye, bye"); });
  ASSERT_NE(it, outs.end());
  EXPECT_EQ(it->time, TimePoint{} + std::chrono::seconds(57));
  EXPECT_EQ(it->utterance.addressee, "right");
  EXPECT_EQ(it->bml.priority, BmlPriority::Interrupt);
  ASSERT_NE(it + 1, outs.end());
  EXPECT_TRUE(says(it[1], "As I was saying: For centuries the city was called Ragusa"));
  EXPECT_EQ(it[1].utterance.addressee, "left");
}

TEST(DubrovnikSituations, LastOneLeavesAndTheAgentReturnsToWait) {
  auto outs = run_scenario("07_last_visitor_leaves");
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "Thank you for visiting"); });
  ASSERT_NE(it, outs.end());
  ASSERT_GE(outs.end() - it, 4);
  // Goodbye was said already: leaving only walks her back to the gate, alongside the goodbye.
  EXPECT_EQ(it[1].utterance.text, "");
  EXPECT_EQ(it[1].bml.priority, BmlPriority::Merge);
  EXPECT_TRUE(bml_has(it[1], R"(<locomotion id="return" target="city.gate" manner="WALK"/>)")) << it[1].bml.xml;
  EXPECT_EQ(it[2].utterance.state, "Waiting");
  EXPECT_TRUE(says(it[2], "Is this your first time in Dubrovnik?"));
  EXPECT_EQ(it[2].utterance.addressee, "left");
  EXPECT_EQ(it[3].trigger, "timer answer");
}

TEST(DubrovnikSituations, LastOneLeavesWithoutAWordAndGetsAGoodbye) {
  auto outs = run_scenario("10_interaction_example");
  ASSERT_FALSE(outs.empty());
  auto& last = outs.back();
  EXPECT_TRUE(says(last, "Goodbye, and enjoy Dubrovnik!"));
  EXPECT_TRUE(bml_has(last, R"(<locomotion id="return" target="city.gate" manner="WALK" start="speech1:end"/>)"));
  EXPECT_EQ(last.bml.priority, BmlPriority::Interrupt);
}

TEST(DubrovnikSituations, ObserverIsInvitedOnceToTheFreePlace) {
  auto outs = run_scenario("08_observer_invited");
  EXPECT_EQ(std::count_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "free place"); }), 1);
  auto it = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "free place"); });
  ASSERT_NE(it, outs.end());
  EXPECT_EQ(it->utterance.addressee, "right");  // the free area
  // At once, breaking into the tour stop (resumed after): queued behind a stop it came 20 s late, once
  // the observer had given up or stepped in unasked (tests/recorded_sessions/observer_invited).
  EXPECT_EQ(it->bml.priority, BmlPriority::Interrupt);
  auto welcome = std::find_if(outs.begin(), outs.end(), [](const Output& o) { return says(o, "Please join us"); });
  ASSERT_NE(welcome, outs.end());
  EXPECT_EQ(welcome->utterance.addressee, "right");
}

TEST(DubrovnikSituations, TopicQuestionsUseTheLastTopic) {
  auto outs = run_scenario("09_topic_questions");
  auto answer_to = [&](double t) -> std::string {
    for (auto& o : outs) {
      if (o.time == TimePoint{} + from_seconds(t)) return o.utterance.text;
    }
    return "(no answer)";
  };
  EXPECT_NE(answer_to(41).find("three hundred metres long"), std::string::npos) << answer_to(41);  // topic Stradun
  EXPECT_NE(answer_to(46).find("lower station"), std::string::npos) << answer_to(46);
  EXPECT_NE(answer_to(50).find("twenty-seven euros"), std::string::npos) << answer_to(50);  // topic: cable car
  EXPECT_NE(answer_to(54).find("1713"), std::string::npos) << answer_to(54);
  EXPECT_NE(answer_to(58).find("behind the Rector's Palace"), std::string::npos) << answer_to(58);  // the cathedral
  EXPECT_NE(answer_to(62).find("I said: The cathedral stands"), std::string::npos) << answer_to(62);
  EXPECT_NE(answer_to(66).find("repeat your question"), std::string::npos) << answer_to(66);
  EXPECT_NE(answer_to(69.5).find("My name is Dubravka"), std::string::npos) << answer_to(69.5);
}

}  // namespace
}  // namespace dubravka::dialogue::testing
