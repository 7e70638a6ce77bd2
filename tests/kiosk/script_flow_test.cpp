// The tour script's flow (scripts/dubrovnik.aiml) run through `dubravka chat --events` as an author
// would: the first question with two visitors (a newcomer during the greeting, a visitor who leaves
// while she answers him, how long she waits for the second visitor's answer), a goodbye mid-stop, and a
// question she was asking that a clarification cut off.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace dubravka {
namespace {

const std::string kScript = std::string(DUBRAVKA_TEST_DATA) + "/../scripts/dubrovnik.aiml";

struct Line {
  double t = 0;
  std::string to, text;
};

// Her lines: "[12.000] FirstTime -> left (normal) bml3: text".
std::vector<Line> chat(const std::string& name, const std::string& events) {
  const auto file = std::filesystem::temp_directory_path() / ("dubravka-flow-" + name + "-" + std::to_string(::getpid()) + ".jsonl");
  std::ofstream(file) << events;
  const auto r = test::run_stdout("chat " + kScript + " --events " + file.string() + " --tail 15");
  std::filesystem::remove(file);
  EXPECT_EQ(r.status, 0) << r.output;
  std::vector<Line> lines;
  std::istringstream in(r.output);
  for (std::string l; std::getline(in, l);) {
    const auto arrow = l.find(" -> "), colon = l.find(": ");
    if (l.empty() || l[0] != '[' || arrow == std::string::npos || colon == std::string::npos) continue;
    Line line;
    line.t = std::stod(l.substr(1));
    line.to = l.substr(arrow + 4, l.find(' ', arrow + 4) - arrow - 4);
    line.text = l.substr(colon + 2);
    lines.push_back(line);
  }
  return lines;
}

std::string all(const std::vector<Line>& lines) {
  std::string out;
  for (const Line& l : lines) out += "[" + std::to_string(l.t) + "] " + l.to + ": " + l.text + "\n";
  return out;
}

// Thesis 5.5 step 2 during the greeting, once she has said who she is: the newcomer is greeted and both
// are asked; "As I was asking: Hello and welcome ..." would repeat the greeting the first visitor heard.
TEST(ScriptFlow, ASecondVisitorDuringTheGreetingIsWelcomedAndTheGreetingIsNotRepeated) {
  const auto lines = chat("greeting", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 5, "event": "arrive", "area": "right"}
{"t": 9, "event": "finished"}
{"t": 12, "event": "finished"}
)");
  ASSERT_GE(lines.size(), 2u) << all(lines);
  EXPECT_EQ(lines[1].to, "right") << all(lines);
  EXPECT_NE(lines[1].text.find("welcome"), std::string::npos) << all(lines);
  EXPECT_NE(lines[1].text.find("first time in Dubrovnik?"), std::string::npos) << all(lines);
  int greetings = 0;
  for (const Line& l : lines) {
    greetings += l.text.find("I am Dubravka") != std::string::npos;
    EXPECT_EQ(l.text.find("As I was asking"), std::string::npos) << all(lines);
  }
  EXPECT_EQ(greetings, 1) << all(lines);
}

// Two visitors who come in together (the second 0.8 s after the first, as in tour_two_visitors): the
// first greeting is cut off after a few words, so both get the whole greeting, introduction included,
// rather than "welcome to you too" to the second and no introduction for the first.
TEST(ScriptFlow, TwoVisitorsWhoComeInTogetherAreGreetedTogether) {
  const auto lines = chat("together", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 1.8, "event": "arrive", "area": "right"}
{"t": 14, "event": "finished"}
{"t": 16, "event": "speech", "area": "left", "text": "yes"}
)");
  ASSERT_GE(lines.size(), 3u) << all(lines);
  EXPECT_EQ(lines[1].to, "both") << all(lines);
  EXPECT_NE(lines[1].text.find("welcome to you both! I am Dubravka"), std::string::npos) << all(lines);
  EXPECT_NE(lines[1].text.find("first time in Dubrovnik?"), std::string::npos) << all(lines);
  EXPECT_EQ(lines[2].to, "right") << all(lines);  // the first answer given, the other is asked
  for (const Line& l : lines) EXPECT_EQ(l.text.find("As I was asking"), std::string::npos) << all(lines);
}

// The right visitor asks and walks off while she answers: after his goodbye the tour starts for the left
// one; the answer meant for him is not resumed to her.
TEST(ScriptFlow, AnAnswerForAVisitorWhoLeftIsNotResumedToTheOther) {
  const auto lines = chat("leaves", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 1.2, "event": "arrive", "area": "right"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "right", "text": "how long does it take to walk the walls"}
{"t": 11, "event": "leave", "area": "right"}
{"t": 15, "event": "finished"}
{"t": 19, "event": "finished"}
)");
  bool bye = false, tour = false;
  for (const Line& l : lines) {
    EXPECT_EQ(l.text.find("As I was"), std::string::npos) << all(lines);
    if (l.t > 11) {
      EXPECT_EQ(l.text.find("two hours"), std::string::npos) << all(lines);
    }
    bye |= l.to == "right" && l.text.find("Bye, bye") != std::string::npos && l.t >= 12.9 && l.t <= 13.1;
    tour |= l.to == "left" && l.text.find("Pile Gate") != std::string::npos && l.t >= 15;
  }
  EXPECT_TRUE(bye) << all(lines);
  EXPECT_TRUE(tour) << all(lines);
}

// The left visitor answers at once; the right one says nothing: she asks him, and waits 10 s, not the
// 20 s of the first question, before "Never mind" starts the tour.
TEST(ScriptFlow, TheWaitForTheSecondVisitorsAnswerIsShorter) {
  const auto lines = chat("wait", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 1.2, "event": "arrive", "area": "right"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
)");
  const Line* asked = nullptr;
  const Line* gave_up = nullptr;
  for (const Line& l : lines) {
    if (!asked && l.text.find("And you") != std::string::npos) asked = &l;
    if (!gave_up && l.text.find("Never mind") != std::string::npos) gave_up = &l;
  }
  ASSERT_TRUE(asked) << all(lines);
  EXPECT_EQ(asked->to, "right") << all(lines);
  ASSERT_TRUE(gave_up) << all(lines);
  EXPECT_NEAR(gave_up->t - asked->t, 10.0, 0.01) << all(lines);
}

// The only visitor says he has to go in the middle of a stop: after her goodbye she does not go on with
// the stop to him ("As I was saying" to someone leaving); once he has gone she walks back to the gate.
TEST(ScriptFlow, TheOnlyVisitorWhoSaysGoodbyeIsNotToldTheRestOfTheStop) {
  const auto lines = chat("bye", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
{"t": 20, "event": "speech", "area": "left", "text": "i have to go"}
{"t": 22, "event": "finished"}
{"t": 25, "event": "leave", "area": "left"}
)");
  bool stop = false, goodbye = false;
  for (const Line& l : lines) {
    stop |= l.t == 13 && l.text.find("Pile Gate") != std::string::npos;
    goodbye |= l.t == 20 && l.text.find("Goodbye") != std::string::npos;
    EXPECT_EQ(l.text.find("As I was saying"), std::string::npos) << all(lines);
  }
  EXPECT_TRUE(stop) << all(lines);
  EXPECT_TRUE(goodbye) << all(lines);
}

// "Would you like to hear something else?" cut off by a clarification in Choice is a question to
// the visitors: after the wait for a repeat it is asked again ("As I was asking"), not told on as a
// story ("As I was saying: Seems you are not interested ...", tour_two_visitors at 130 s).
TEST(ScriptFlow, AQuestionCutOffByAClarificationIsAskedAgain) {
  const auto lines = chat("question", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
{"t": 15, "event": "attention", "area": "left", "value": "away"}
{"t": 30, "event": "finished"}
{"t": 31, "event": "unrecognized", "area": "left"}
{"t": 35, "event": "finished"}
)");
  const Line* asked = nullptr;
  for (const Line& l : lines) {
    EXPECT_EQ(l.text.find("As I was saying"), std::string::npos) << all(lines);
    if (l.t > 31 && l.text.find("Would you like to hear something else?") != std::string::npos) asked = &l;
  }
  ASSERT_TRUE(asked) << all(lines);
  EXPECT_EQ(asked->text.rfind("As I was asking: ", 0), 0u) << all(lines);
}

// Thesis 5.3.1: on a look away she finishes the planned utterance, then asks. A visitor who looked
// back before the stop ended is not asked whether she is interested: the tour goes on (tour_two_visitors,
// where "not interested" came 11 s after a 2 s glance at the other visitor, over her question).
TEST(ScriptFlow, ALookAwayEndedBeforeTheStopEndsIsNotAskedAbout) {
  const auto lines = chat("glance", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
{"t": 15, "event": "attention", "area": "left", "value": "away"}
{"t": 17, "event": "attention", "area": "left", "value": "toward"}
{"t": 30, "event": "finished"}
)");
  bool next_stop = false;
  for (const Line& l : lines) {
    EXPECT_EQ(l.text.find("not interested"), std::string::npos) << all(lines);
    next_stop |= l.t == 30 && l.text.find("Stradun") != std::string::npos;
  }
  EXPECT_TRUE(next_stop) << all(lines);
}

// Still away when the stop ends: asked then, after the stop, not while it is told.
TEST(ScriptFlow, ALookAwayThatLastsIsAskedAboutWhenTheStopEnds) {
  const auto lines = chat("away", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
{"t": 15, "event": "attention", "area": "left", "value": "away"}
{"t": 30, "event": "finished"}
)");
  const Line* asked = nullptr;
  for (const Line& l : lines)
    if (l.text.find("not interested") != std::string::npos) asked = &l;
  ASSERT_TRUE(asked) << all(lines);
  EXPECT_EQ(asked->t, 30) << all(lines);
}

// A topic's "where is it?" (WHERE * while the walls are the topic) does not take a question that names
// another sight: hesitant_where's "where is that sponza palace" got the walls' entrance.
TEST(ScriptFlow, ATopicsWhereGivesWayToASightNamedInTheQuestion) {
  const auto lines = chat("where", R"({"t": 1, "event": "arrive", "area": "left"}
{"t": 9, "event": "finished"}
{"t": 10, "event": "speech", "area": "left", "text": "yes"}
{"t": 13, "event": "finished"}
{"t": 15, "event": "speech", "area": "left", "text": "where is that sponza palace"}
{"t": 20, "event": "finished"}
{"t": 22, "event": "speech", "area": "left", "text": "where is it"}
)");
  bool sponza = false, still = false;
  for (const Line& l : lines) {
    sponza |= l.t == 15 && l.text.find("Sponza Palace is on") != std::string::npos;
    still |= l.t == 22 && l.text.find("Sponza Palace is on") != std::string::npos;  // the topic is Sponza now
  }
  EXPECT_TRUE(sponza) << all(lines);
  EXPECT_TRUE(still) << all(lines);
}

}  // namespace
}  // namespace dubravka
