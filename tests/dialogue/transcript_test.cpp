// The chat line syntax and the events-file runner.
#include <sstream>

#include "dubravka/dialogue/transcript.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

TEST(ChatLine, SpeechAndCommands) {
  auto speech = std::get<InputEvent>(parse_chat_line("left: how long are the walls", TimePoint{}));
  EXPECT_EQ(speech.kind, EventKind::Speech);
  EXPECT_EQ(speech.area, "left");
  EXPECT_EQ(speech.text, "how long are the walls");
  auto arrive = std::get<InputEvent>(parse_chat_line(":arrive right", TimePoint{}));
  EXPECT_EQ(arrive.kind, EventKind::Arrive);
  EXPECT_EQ(arrive.area, "right");
  auto away = std::get<InputEvent>(parse_chat_line(":attention left away", TimePoint{}));
  EXPECT_EQ(away.kind, EventKind::Attention);
  EXPECT_EQ(away.value, "away");
  EXPECT_EQ(std::get<ChatCommand>(parse_chat_line(":wait 2.5", TimePoint{})).seconds, 2.5);
}

TEST(ChatLine, MistakesGetAHint) {
  for (const char* bad : {"how long", "middle: hi", "left:", ":arrive", ":attention left sideways", ":dance",
                          ":wait soon"}) {
    EXPECT_THROW(parse_chat_line(bad, TimePoint{}), std::invalid_argument) << bad;
  }
}

TEST(EventsFile, RunsInTimeOrderAndReportsBadLines) {
  VirtualClock clock;
  Engine engine(must_load(aiml(R"(
    <category><d:event on="arrive"/><template>Hello!<d:timer name="t" after="5s"/></template></category>
    <category><d:event on="timer" name="t"/><template>Five seconds.</template></category>)")), clock);
  std::istringstream in(
      "{\"t\":1,\"event\":\"arrive\",\"area\":\"left\"}\n"
      "# a comment\n"
      "{\"t\":2,\"event\":\"arrive\"}\n"
      "not json\n"
      "{\"t\":0.5,\"event\":\"observer\"}\n");
  auto run = run_events(engine, clock, in, "e.jsonl", TimePoint{}, std::chrono::seconds(10));
  ASSERT_EQ(run.outputs.size(), 2u);
  EXPECT_EQ(format_output(run.outputs[0], TimePoint{}), "[1.000] GlobalState -> left (normal) bml1: Hello!");
  EXPECT_EQ(format_output(run.outputs[1], TimePoint{}), "[6.000] GlobalState -> left (normal) bml2: Five seconds.");
  ASSERT_EQ(run.problems.size(), 3u);
  EXPECT_EQ(run.problems[0].line, 3);
  EXPECT_EQ(run.problems[1].line, 4);
  EXPECT_EQ(run.problems[2].to_string(), "e.jsonl:5: events must be in time order");
}

}  // namespace
}  // namespace dubravka::dialogue::testing
