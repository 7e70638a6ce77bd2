// Template elements: srai and its depth limit, set/get, think, condition forms, random, d:if.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

TEST(Template, SraiReducesSynonyms) {
  Harness h(aiml(R"(
    <category><pattern>HI</pattern><template><srai>HELLO</srai></template></category>
    <category><pattern>HELLO</pattern><template>Hello, traveller!</template></category>)"));
  EXPECT_EQ(h.say("hi"), "Hello, traveller!");
}

TEST(Template, SrPassesTheStarOn) {
  Harness h(aiml(R"(
    <category><pattern>PLEASE *</pattern><template><sr/></template></category>
    <category><pattern>TELL ME A STORY</pattern><template>Once upon a time.</template></category>)"));
  EXPECT_EQ(h.say("please tell me a story"), "Once upon a time.");
}

TEST(Template, SraiRecursionStopsAtTheDepthLimit) {
  // The loop goes through a star, so the checks cannot see it; the run-time limit must stop it.
  EngineOptions options;
  options.srai_depth_limit = 5;
  Harness h(aiml(R"(
    <category><pattern>LOOP *</pattern><template>x<srai>LOOP <star/></srai></template></category>)"), options);
  EXPECT_EQ(h.say("loop again"), "xxxxxx");  // the first template plus five nested levels
  ASSERT_EQ(h.engine().warnings().size(), 1u);
  EXPECT_NE(h.engine().warnings()[0].find("deeper than 5"), std::string::npos);
}

TEST(Template, SetReturnsTheValueAndThinkHidesIt) {
  Harness h(aiml(R"(
    <category><pattern>MY NAME IS *</pattern><template>Nice to meet you, <set name="name"><star/></set>.</template></category>
    <category><pattern>CALL ME *</pattern><template><think><set name="name"><star/></set></think>Done.</template></category>
    <category><pattern>WHO AM I</pattern><template>You are <get name="name"/>.</template></category>)"));
  EXPECT_EQ(h.say("my name is ana"), "Nice to meet you, ana.");
  EXPECT_EQ(h.say("call me ivo"), "Done.");
  EXPECT_EQ(h.say("who am i"), "You are ivo.");
}

TEST(Template, ThreeConditionForms) {
  Harness h(aiml(R"(
    <d:variable name="mood" default="happy"/>
    <category><pattern>SET *</pattern><template><think><set name="mood"><star/></set></think>ok</template></category>
    <category><pattern>BLOCK</pattern><template>a<condition name="mood" value="happy">b</condition>c</template></category>
    <category><pattern>SINGLE</pattern><template><condition name="mood"><li value="happy">smile</li><li value="SAD *">tears</li><li>shrug</li></condition></template></category>
    <category><pattern>MULTI</pattern><template><condition><li name="mood" value="tired">sleep</li><li name="UserNumber" value="0">alone</li><li>other</li></condition></template></category>)"));
  EXPECT_EQ(h.say("block"), "abc");
  EXPECT_EQ(h.say("single"), "smile");
  EXPECT_EQ(h.say("multi"), "alone");
  h.say("set sad and blue");
  EXPECT_EQ(h.say("block"), "ac");
  EXPECT_EQ(h.say("single"), "tears");
  h.say("set tired");
  EXPECT_EQ(h.say("single"), "shrug");
  EXPECT_EQ(h.say("multi"), "sleep");
}

TEST(Template, FirstTemplateWhoseConditionsAllHoldIsChosen) {
  Harness h(aiml(R"(
    <d:variable name="Visits" type="int" default="0"/>
    <d:variable name="Rain" type="bool" default="false"/>
    <category><pattern>BUMP</pattern><template><d:set var="Visits" add="1"/>ok</template></category>
    <category><pattern>RAIN</pattern><template><d:set var="Rain" value="true"/>ok</template></category>
    <category><pattern>HOW</pattern>
      <template d:if="Visits >= 2 and Rain == true">both</template>
      <template d:if="Visits >= 2">many</template>
      <template d:if="Rain == true">wet</template>
      <template>plain</template>
    </category>)"));
  EXPECT_EQ(h.say("how"), "plain");
  h.say("rain");
  EXPECT_EQ(h.say("how"), "wet");
  h.say("bump");
  h.say("bump");
  EXPECT_EQ(h.say("how"), "both");
  EXPECT_EQ(h.engine().variable("Visits"), "2");
}

TEST(Template, NoValidTemplateFallsThroughToTheNextMatch) {
  Harness h(aiml(R"(
    <category><pattern>HELLO</pattern><template d:if="UserNumber == 2">hello both</template></category>
    <category><pattern>*</pattern><template>anything</template></category>)"));
  EXPECT_EQ(h.say("hello"), "anything");
}

TEST(Template, RandomIsTheSameForTheSameSeed) {
  std::string script = aiml(R"(
    <category><pattern>PICK</pattern><template><random><li>a</li><li>b</li><li>c</li><li>d</li></random></template></category>)");
  auto run = [&](std::uint32_t seed) {
    EngineOptions o;
    o.seed = seed;
    Harness h(script, o);
    std::string out;
    for (int i = 0; i < 12; ++i) out += h.say("pick");
    return out;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
  auto picks = run(7);
  EXPECT_NE(picks.find_first_not_of(picks[0]), std::string::npos) << "random never varied: " << picks;
}

TEST(Template, ResetOnSpeechVariablesReturnToTheirDefault) {
  Harness h(aiml(R"(
    <d:variable name="Misses" type="int" default="0" reset="speech"/>
    <category><d:event on="unrecognized"/>
      <template d:if="Misses == 0"><d:set var="Misses" add="1"/>Pardon?</template>
      <template><d:set var="Misses" value="0"/>I do not know.</template>
    </category>
    <category><pattern>*</pattern><template>heard</template></category>)"));
  EXPECT_EQ(h.send(EventKind::Unrecognized, "left").at(0).utterance.text, "Pardon?");
  EXPECT_EQ(h.say("anything"), "heard");
  EXPECT_EQ(h.send(EventKind::Unrecognized, "left").at(0).utterance.text, "Pardon?");  // reset by the speech
  EXPECT_EQ(h.send(EventKind::Unrecognized, "left").at(0).utterance.text, "I do not know.");
}

TEST(Template, ResetOnSpeechSparesTemplatesThatSetTheVariable) {
  // Two misunderstood questions in a row: the fallback counts them itself, so no reset in between.
  Harness h(aiml(R"(
    <d:variable name="Misses" type="int" default="0" reset="speech"/>
    <category><pattern>HELLO</pattern><template>hi</template></category>
    <category><pattern>*</pattern>
      <template d:if="Misses == 0"><d:set var="Misses" add="1"/>Could you repeat that?</template>
      <template><d:set var="Misses" value="0"/>Sorry, I do not know.</template>
    </category>)"));
  EXPECT_EQ(h.say("blah"), "Could you repeat that?");
  EXPECT_EQ(h.say("blah blah"), "Sorry, I do not know.");
  EXPECT_EQ(h.say("blah"), "Could you repeat that?");
  EXPECT_EQ(h.say("hello"), "hi");
  EXPECT_EQ(h.engine().variable("Misses"), "0");
}

TEST(Template, RepeatSaysTheLastUtteranceAgain) {
  Harness h(aiml(R"(
    <category><pattern>FACT</pattern><template>Sponza was built from 1516 to 1522.</template></category>
    <category><pattern>PARDON</pattern><template>I said: <d:repeat/></template></category>)"));
  h.say("fact");
  EXPECT_EQ(h.say("pardon"), "I said: Sponza was built from 1516 to 1522.");
}

TEST(Template, BotPropertiesAndCase) {
  Harness h(aiml(R"(
    <d:bot name="name" value="Dubravka"/>
    <category><pattern>WHAT IS YOUR NAME</pattern><template>I am <bot name="name"/>, <uppercase>hi</uppercase> <lowercase>THERE</lowercase>.</template></category>
    <category><pattern>ARE YOU <bot name="name"/></pattern><template>Yes.</template></category>)"));
  EXPECT_EQ(h.say("what is your name"), "I am Dubravka, HI there.");
  EXPECT_EQ(h.say("are you dubravka"), "Yes.");
}

TEST(Template, ABadValueForATypedVariableIsRefusedAtRunTime) {
  Harness h(aiml(R"(
    <d:variable name="Count" type="int" default="3"/>
    <category><pattern>COUNT *</pattern><template><d:set var="Count"><star/></d:set><get name="Count"/></template></category>)"));
  EXPECT_EQ(h.say("count 5"), "5");
  EXPECT_EQ(h.say("count many"), "5");
  EXPECT_EQ(h.engine().warnings().size(), 1u);
}

}  // namespace
}  // namespace dubravka::dialogue::testing
