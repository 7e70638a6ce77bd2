// Robust matching (issue 18) for words the script does not hold: a typing slip of a known word, or a
// WordNet relative (Debian wordnet-base), stands in for it; WordNet's absence is said by file name.
#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "retrieval_lexicon.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

const std::string kSights = R"(<d:match threshold="0.5"/>
    <category d:id="clarify"><pattern>*</pattern><template>pardon?</template></category>
    <category d:id="cathedral.where"><pattern>WHERE IS THE CHURCH</pattern><template>behind the palace</template></category>
    <category d:id="fountain.where"><pattern>WHERE IS THE FOUNTAIN</pattern><template>at the gate</template></category>
    <category d:id="cathedral.built"><pattern>WHEN WAS THE CHURCH BUILT</pattern><template>in 1713</template></category>
    <category d:id="fountain.built"><pattern>WHEN WAS THE FOUNTAIN BUILT</pattern><template>in 1438</template></category>)";

TEST(RetrievalStandIn, ATypingSlipOfAKnownWordOfFiveLettersIsThatWord) {
  Harness h(aiml(kSights));
  EXPECT_EQ(h.say("when was the fountian built"), "in 1438") << "two letters swapped";
  EXPECT_EQ(h.say("where is the fontain"), "at the gate") << "one letter dropped";
}

TEST(RetrievalStandIn, AWordNetRelativeStandsInForAWordTheScriptLacks) {
  Harness h(aiml(kSights));
  EXPECT_EQ(h.say("where is the basilica"), "behind the palace") << "a basilica is a kind of church";
  EXPECT_EQ(h.say("where is the zzyzx"), "pardon?") << "a word WordNet does not know either";
}

TEST(RetrievalStandIn, TheLexiconFollowsTheWordsPartOfSpeech) {
  const Lexicon& wordnet = Lexicon::wordnet();
  auto has = [](const std::vector<std::string>& words, const std::string& w) {
    return std::find(words.begin(), words.end(), w) != words.end();
  };
  EXPECT_TRUE(has(wordnet.related("basilica"), "church"));
  EXPECT_TRUE(has(wordnet.related("taller"), "height")) << "an adjective's attribute";
  EXPECT_TRUE(has(wordnet.related("founded"), "establish"));
  EXPECT_FALSE(has(wordnet.related("founded"), "pay")) << "'founded' is a verb, not the noun 'found' (wages)";
}

TEST(RetrievalStandIn, MissingWordNetDataIsNamed) {
  const auto nowhere = std::filesystem::temp_directory_path() / "dubravka_no_wordnet";
  std::filesystem::create_directories(nowhere);
  try {
    Lexicon lexicon(nowhere);
    ADD_FAILURE() << "no error without the data";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((nowhere / "data.noun").string()), std::string::npos) << what;
    EXPECT_NE(what.find("wordnet-base"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace dubravka::dialogue::testing
