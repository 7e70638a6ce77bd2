// The recognition grammar follows the current state and the last question.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

TEST(Grammar, ListsExactlyWhatTheCurrentStateCanAnswer) {
  Harness h(aiml(R"(
    <d:state name="Ask" initial="true">
      <category><pattern>YES</pattern><template><d:goto state="Tour"/>ok</template></category>
      <category><pattern>NO</pattern><template>fine</template></category>
    </d:state>
    <d:state name="Tour">
      <category><pattern>HOW LONG ARE THE WALLS</pattern><template>long</template></category>
      <category><pattern>WHERE IS *</pattern><template>there</template></category>
    </d:state>
    <d:global><category><pattern>PARDON</pattern><template>I said...</template></category></d:global>)"));
  auto g = h.engine().grammar();
  EXPECT_EQ(g.keywords, (std::vector<std::string>{"no", "pardon", "yes"}));
  h.say("yes");
  g = h.engine().grammar();
  EXPECT_EQ(g.keywords, (std::vector<std::string>{"are", "how", "is", "long", "pardon", "the", "walls", "where"}));
  EXPECT_NE(g.jsgf.find("public <request> = how long are the walls | pardon | where is <word>+;"), std::string::npos) << g.jsgf;
  EXPECT_NE(g.jsgf.find("<word> = are | how | is"), std::string::npos) << g.jsgf;
}

TEST(Grammar, AnswersToAQuestionAppearOnlyAfterIt) {
  Harness h(aiml(R"(
    <category><pattern>ASK</pattern><template>Do you like it?</template></category>
    <category><pattern>YES</pattern><that>DO YOU LIKE IT</that><template>Great.</template></category>)"));
  EXPECT_EQ(h.engine().grammar().keywords, (std::vector<std::string>{"ask"}));
  h.say("ask");
  EXPECT_EQ(h.engine().grammar().keywords, (std::vector<std::string>{"ask", "yes"}));
}

}  // namespace
}  // namespace dubravka::dialogue::testing
