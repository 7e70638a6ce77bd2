// The learned classifier beside BM25 (typed9, issue 18): <d:match classifier="W"> gives it a share
// W of the retrieval's confidence; it learns which words tell the categories apart.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

std::string walls(const std::string& classifier) {
  return aiml(R"(<d:match threshold="0.5" classifier=")" + classifier + R"("/>
    <category d:id="clarify"><pattern>*</pattern><template>pardon?</template></category>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><d:example>what is the length of the walls</d:example>
      <d:example>are the walls long</d:example><d:example>how many metres are the walls</d:example><template>two kilometres</template></category>
    <category d:id="walls.ticket"><pattern>HOW MUCH IS THE WALLS TICKET</pattern><d:example>what does a ticket for the walls cost</d:example>
      <d:example>ticket price for the walls</d:example><d:example>do I pay to go on the walls</d:example><template>forty euros</template></category>
    <category d:id="walls.hours"><pattern>WHEN DO THE WALLS OPEN</pattern><d:example>what time do the walls open</d:example>
      <d:example>are the walls open now</d:example><d:example>until when are the walls open</d:example><template>at eight</template></category>)");
}

// "ticket" names one category and "metres" another: word overlap alone is unsure, the classifier
// has learnt that "ticket" decides.
TEST(LearnedClassifier, AWordThatDecidesOutweighsOneThatIsShared) {
  Harness bm25(walls("0"));
  EXPECT_EQ(bm25.say("ticket walls metres"), "pardon?");
  Harness learned(walls("1"));
  EXPECT_EQ(learned.say("ticket walls metres"), "forty euros");
  EXPECT_EQ(learned.say("how long are the walls"), "two kilometres") << "a pattern still matches as written";
  EXPECT_EQ(learned.say("where is a good pizza place"), "pardon?") << "no word known: nothing guessed";
}

TEST(LearnedClassifier, ABadWeightIsAnErrorWithItsLine) {
  auto problems = problems_of(aiml(R"(
    <d:match threshold="0.5" classifier="much"/>)"));
  EXPECT_NE(problems.find("bad.aiml:3:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("<d:match classifier> needs a number from 0 to 1"), std::string::npos) << problems;
}

}  // namespace
}  // namespace dubravka::dialogue::testing
