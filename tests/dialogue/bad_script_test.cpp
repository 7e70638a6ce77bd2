// Bad scripts: every problem reported with its line and column, and the script refused.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

bool refused(const std::string& text) { return !parse_script(text, "bad.aiml").usable(); }

TEST(BadScript, UnclosedTagIsReportedWhereTheParserStopped) {
  std::string text = "<aiml>\n  <category>\n    <pattern>HI</pattern>\n    <template>hello\n  </category>\n</aiml>\n";
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:5:5: error: not well-formed XML"), std::string::npos) << problems;
  EXPECT_TRUE(refused(text));
}

TEST(BadScript, UnknownElementsInEveryPlace) {
  auto text = aiml(R"(<category><pattern>HI</pattern><template>a <blink>b</blink> c</template></category>
<d:stat name="X"/>
<category><pattern>YO</pattern><template><d:sing/></template></category>
<category><pattern>HEY</pattern><template><date/></template></category>)");
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:2:44: error: unknown element <blink> in a template"),
            std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:3:1: error: unknown element <d:stat> at the top"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:4:42: error: unknown element <d:sing> in the Dubravka namespace"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("bad.aiml:5:43: error: <date> is AIML 1.0.1 but this engine does not support it"),
            std::string::npos) << problems;
}

TEST(BadScript, BadConditions) {
  auto text = aiml(R"(<d:variable name="Count" type="int"/>
<category><pattern>A</pattern><template d:if="Count ==">x</template></category>
<category><pattern>B</pattern><template d:if="Nobody == 1">x</template></category>
<category><pattern>C</pattern><template d:if="Speaker > left">x</template></category>
<category><pattern>D</pattern><template d:if="Count == many">x</template></category>
<category><pattern>E</pattern><template d:if="Count == 1 or Count == 2">x</template></category>)");
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:3:31: error: bad condition: expected a value"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:4:31: error: undefined variable 'Nobody'"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:5:31: error: 'Speaker' is not an int"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:6:31: error: 'many' can never be a value of 'Count'"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:7:31: error: bad condition: expected 'and'"), std::string::npos) << problems;
}

TEST(BadScript, SraiLoopIsFoundBeforeRunning) {
  auto text = aiml(R"(<category><pattern>PING</pattern><template><srai>PONG</srai></template></category>
<category><pattern>PONG</pattern><template><srai>PING</srai></template></category>)");
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:3:44: error: srai loop"), std::string::npos) << problems;
  EXPECT_TRUE(refused(text));
}

TEST(BadScript, UndefinedVariablesUnknownStatesAndTypes) {
  auto text = aiml(R"(<d:variable name="Step" type="int" default="zero"/>
<d:variable name="Done" type="bool"/>
<category><pattern>A</pattern><template><d:set var="Missing" value="1"/><d:goto state="Nowhere"/></template></category>
<category><pattern>B</pattern><template><d:set var="Done" add="1"/><d:set var="UserNumber" value="3"/></template></category>)");
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:2:1: error: default 'zero' is not a valid int"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:4:41: error: undefined variable 'Missing'"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:4:73: error: no state named 'Nowhere'"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:5:41: error: add=... needs an int variable"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:5:68: error: 'UserNumber' is kept by the engine"), std::string::npos) << problems;
}

TEST(BadScript, WarningsForUnreachableStatesAndShadowedCategories) {
  auto text = aiml(R"(<d:state name="Start" initial="true">
<category><pattern>HI</pattern><template>one</template></category>
<category><pattern>HI</pattern><template>two</template></category>
<category><pattern>BYE</pattern><template>bye</template><template d:if="UserNumber == 1">never</template></category>
</d:state>
<d:state name="Island"><category><pattern>HI</pattern><template>x</template></category></d:state>)");
  auto load = parse_script(text, "warn.aiml");
  EXPECT_TRUE(load.usable()) << "warnings alone must not refuse the script";
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:4:1: warning: this category is never chosen: the one at line 3"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("bad.aiml:5:57: warning: this template is never chosen"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:7:1: warning: state 'Island' is unreachable"), std::string::npos) << problems;
}

TEST(BadScript, StarBeyondThePatternAndMissingParts) {
  auto text = aiml(R"(<category><pattern>HI *</pattern><template><star index="2"/></template></category>
<category><template>no pattern</template></category>
<category><pattern>X</pattern></category>
<category><d:event on="explode"/><template>x</template></category>)");
  auto problems = problems_of(text);
  EXPECT_NE(problems.find("bad.aiml:2:44: error: <star index=\"2\"/> but the pattern has 1 wildcards"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("bad.aiml:3:1: error: the category has neither <pattern> nor <d:event>"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("bad.aiml:4:1: error: the category has no <template>"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bad.aiml:5:11: error: on='explode' must be"), std::string::npos) << problems;
}

TEST(BadScript, GarbageNeverCrashes) {
  for (std::string text : {"", "<", "<aiml", "<aiml/>", "<notaiml/>", "\xff\xfe<a>", "<aiml><category/></aiml>",
                           "<aiml><topic><category><pattern/><template/></category></topic></aiml>"}) {
    auto load = parse_script(text, "junk.aiml");
    if (text == "<aiml/>") {
      EXPECT_TRUE(load.usable());
    } else {
      EXPECT_FALSE(load.usable()) << text;
      EXPECT_FALSE(load.problems.empty()) << text;
    }
  }
}

TEST(BadScript, DeepNestingIsRefusedNotRecursedInto) {
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "<think>";
  for (int i = 0; i < 5000; ++i) deep += "</think>";
  auto problems = problems_of(aiml("<category><pattern>X</pattern><template>" + deep + "</template></category>"));
  EXPECT_NE(problems.find("error: template elements nested more than 64 deep"), std::string::npos) << problems;
  EXPECT_EQ(std::count(problems.begin(), problems.end(), '\n'), 1) << problems;
}

TEST(BadScript, ManyWildcardsStayFast) {
  // Exponential backtracking would take minutes here; the matcher remembers dead ends.
  std::string pattern;
  for (int i = 0; i < 12; ++i) pattern += "* ";
  Harness h(aiml("<category><pattern>" + pattern + "NEVER</pattern><template>no</template></category>"));
  std::string input;
  for (int i = 0; i < 60; ++i) input += "word ";
  EXPECT_EQ(h.say(input), "");
}

// The files in data/bad/ are also what `dubravka check` is tried on; each has its expected report.
class BadScriptFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScriptFile, ReportsEveryProblemWithItsPosition) {
  std::string dir = std::string(DUBRAVKA_TEST_DATA) + "/data/bad/";
  auto load = load_script(dir + GetParam() + ".aiml");
  std::string report;
  for (auto& p : load.problems) report += p.to_string().substr(dir.size()) + "\n";
  std::ifstream in(dir + GetParam() + ".expected.txt");
  std::stringstream expected;
  expected << in.rdbuf();
  EXPECT_EQ(expected.str(), report);
  EXPECT_EQ(load.usable(), GetParam() == "warnings_only");
}

INSTANTIATE_TEST_SUITE_P(Files, BadScriptFile,
                         ::testing::Values("unclosed_tag", "unknown_elements", "bad_conditions", "srai_loop",
                                           "warnings_only"));

TEST(BadScript, TheKioskGetsEveryErrorInOneException) {
  std::string dir = std::string(DUBRAVKA_TEST_DATA) + "/data/bad/";
  try {
    require_usable_script(dir + "bad_conditions.aiml");
    FAIL() << "a script with errors was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().size(), 4u);
    EXPECT_NE(std::string(e.what()).find("bad_conditions.aiml:8:5: 'Speaker' is not an int"), std::string::npos) << e.what();
  }
  EXPECT_NE(require_usable_script(dir + "warnings_only.aiml"), nullptr);
  EXPECT_THROW(require_usable_script(dir + "no_such_file.aiml"), InputError);
}

TEST(BadScript, EngineRefusesAnUnusableScript) {
  VirtualClock clock;
  EXPECT_THROW(Engine(nullptr, clock), std::invalid_argument);
}

}  // namespace
}  // namespace dubravka::dialogue::testing
