// AIML matching: wildcard priority, stars, that and topic.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

TEST(Matching, UnderscoreBeatsExactWordBeatsStar) {
  Harness h(aiml(R"(
    <category><pattern>* WALLS</pattern><template>star</template></category>
    <category><pattern>HOW LONG ARE THE WALLS</pattern><template>exact</template></category>
    <category><pattern>_ WALLS</pattern><template>underscore</template></category>)"));
  EXPECT_EQ(h.say("how long are the walls"), "underscore");
}

TEST(Matching, ExactWordBeatsStarAtTheSamePosition) {
  Harness h(aiml(R"(
    <category><pattern>HOW *</pattern><template>star</template></category>
    <category><pattern>HOW LONG *</pattern><template>long</template></category>)"));
  EXPECT_EQ(h.say("How long are the walls?"), "long");
  EXPECT_EQ(h.say("how old is the city"), "star");
}

TEST(Matching, WildcardsNeedAtLeastOneWord) {
  Harness h(aiml(R"(
    <category><pattern>HELLO *</pattern><template>more</template></category>
    <category><pattern>HELLO</pattern><template>just hello</template></category>)"));
  EXPECT_EQ(h.say("hello"), "just hello");
  EXPECT_EQ(h.say("hello there"), "more");
}

TEST(Matching, StarsCaptureInOrder) {
  Harness h(aiml(R"(
    <category><pattern>FROM * TO *</pattern><template><star index="2"/> after <star/></template></category>)"));
  EXPECT_EQ(h.say("from Pile to Ploče"), "ploče after pile");
}

TEST(Matching, ThatSelectsTheAnswerToTheLastQuestion) {
  Harness h(aiml(R"(
    <category><pattern>ASK</pattern><template>Is this your first time here?</template></category>
    <category><pattern>YES</pattern><that>IS THIS YOUR FIRST TIME HERE</that><template>Welcome then!</template></category>
    <category><pattern>YES</pattern><template>Yes to what?</template></category>)"));
  EXPECT_EQ(h.say("yes"), "Yes to what?");
  h.say("ask");
  EXPECT_EQ(h.say("yes"), "Welcome then!");
  EXPECT_EQ(h.say("yes"), "Yes to what?");  // that is now "Welcome then"
}

TEST(Matching, ThatStarCapturesFromTheAgentsSentence) {
  Harness h(aiml(R"(
    <category><pattern>GO</pattern><template>Shall we see the cathedral?</template></category>
    <category><pattern>YES</pattern><that>SHALL WE SEE THE *</that><template>Off to the <thatstar/>.</template></category>)"));
  h.say("go");
  EXPECT_EQ(h.say("yes"), "Off to the cathedral.");
}

TEST(Matching, TopicCategoriesWinWhileTheirTopicIsSet) {
  Harness h(aiml(R"(
    <category><pattern>HOW OLD IS IT</pattern><template>Which place?</template></category>
    <category><pattern>TALK ABOUT *</pattern><template><think><set name="topic"><star/></set></think>Gladly.</template></category>
    <topic name="SPONZA"><category><pattern>HOW OLD IS IT</pattern><template>Built 1516 to 1522.</template></category></topic>)"));
  EXPECT_EQ(h.say("how old is it"), "Which place?");
  EXPECT_EQ(h.say("talk about sponza"), "Gladly.");
  EXPECT_EQ(h.say("how old is it"), "Built 1516 to 1522.");
}

TEST(Matching, TheSearchFollowsTheInputNotJustTheRanks) {
  // Depth first like the Graphmaster: after "HOW LONG *" the star stretches until WALK matches, so the
  // longer pattern wins although the other one has a fixed topic word further along the path.
  Harness h(aiml(R"(
    <category><pattern>HOW LONG * WALK *</pattern><template>walk time</template></category>
    <category><pattern>SET</pattern><template><think><set name="topic">WALLS</set></think>ok</template></category>
    <topic name="WALLS"><category><pattern>HOW LONG *</pattern><template>length</template></category></topic>)"));
  h.say("set");
  EXPECT_EQ(h.say("how long does it take to walk around the walls"), "walk time");
  EXPECT_EQ(h.say("how long are they"), "length");
}

TEST(Matching, ASkippedCategoryLetsTheSearchGoOn) {
  Harness h(aiml(R"(
    <category><pattern>_ WALLS</pattern><template d:if="UserNumber == 2">underscore</template></category>
    <category><pattern>THE WALLS</pattern><template>exact</template></category>)"));
  EXPECT_EQ(h.say("the walls"), "exact");
}

TEST(Matching, NoMatchGivesNoOutput) {
  Harness h(aiml(R"(<category><pattern>HELLO</pattern><template>hi</template></category>)"));
  EXPECT_TRUE(h.send(EventKind::Speech, "left", "goodbye").empty());
}

TEST(Matching, StateCategoriesComeBeforeGlobalOnes) {
  Harness h(aiml(R"(
    <d:state name="Tour" initial="true">
      <category><pattern>*</pattern><template>tour answer</template></category>
    </d:state>
    <d:global><category><pattern>PARDON</pattern><template>global answer</template></category></d:global>)"));
  // Even a "*" of the current state beats an exact GlobalState pattern: states isolate first.
  EXPECT_EQ(h.say("pardon"), "tour answer");
}

}  // namespace
}  // namespace dubravka::dialogue::testing
