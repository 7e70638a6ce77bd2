// Hesitant speech (issue 18, hesit9): filler words, words said twice and self-repairs are taken out of
// what a visitor said before it is matched; what a pattern says itself, and content words, stay.
#include "dubravka/dialogue/evaluation.hpp"
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

// Patterns only, no examples: nothing but the words as cleaned can match them.
const std::string kTour = aiml(R"(
    <category><pattern>*</pattern><template>pardon?</template></category>
    <category><pattern>WHERE IS THE CATHEDRAL</pattern><template>behind the palace</template></category>
    <category><pattern>HOW MUCH IS A TICKET</pattern><template>forty euros</template></category>
    <category><pattern>WHAT TIME DOES THE MUSEUM OPEN</pattern><template>at nine</template></category>
    <category><pattern>WHERE IS THE RECTORS PALACE</pattern><template>on the square</template></category>
    <category><pattern>WHERE IS THE CABLE CAR</pattern><template>uphill</template></category>
    <category><pattern>BYE</pattern><template>goodbye</template></category>
    <category><pattern>BYE BYE</pattern><template>bye bye then</template></category>
    <category><pattern>NO</pattern><template>all right, no</template></category>
    <category><pattern>HOW DO I GET HOME</pattern><template>ask a taxi</template></category>
    <category><pattern>THAT IS WHAT I MEAN</pattern><template>I see</template></category>
    <category><pattern>MY NAME IS *</pattern><template>hello <star/></template></category>)");

TEST(Hesitation, FillersRepeatsAndSelfRepairsAreTakenOutBeforeMatching) {
  Harness h(kTour);
  EXPECT_EQ(h.say("Um... where is the... the cathedral?"), "behind the palace");
  EXPECT_EQ(h.say("uh how much is ... is a ticket"), "forty euros");
  EXPECT_EQ(h.say("what time does the, er, does the museum open"), "at nine") << "a two-word repeat";
  EXPECT_EQ(h.say("hmm where is where is the cathedral"), "behind the palace");
  EXPECT_EQ(h.say("where is the sponza, I mean the rector's palace"), "on the square");
  EXPECT_EQ(h.say("where is the cathedral, no, I mean the cable car"), "uphill");
  EXPECT_EQ(h.say("my name is, erm, Ana"), "hello ana") << "a wildcard holds the words without the filler";
}

TEST(Hesitation, WordsThatAreContentStay) {
  Harness h(kTour);
  EXPECT_EQ(h.say("um bye bye"), "bye bye then") << "a repeat that a pattern says is kept";
  EXPECT_EQ(h.say("uh no no no"), "all right, no") << "no no stays a no";
  EXPECT_EQ(h.say("hmm, how do I get home"), "ask a taxi") << "home is a word, hmm is not";
  EXPECT_EQ(h.say("uh that is what I mean"), "I see") << "I mean at the end is no repair";
}

// The tour's own script, typed: the hesitant questions of the dev corpus that it did not answer.
TEST(Hesitation, TheTourAnswersHesitantQuestions) {
  auto load = load_script(DUBRAVKA_SCRIPTS_DIR "/dubrovnik.aiml");
  ASSERT_TRUE(load.usable());
  for (auto [question, target] : {std::pair{"hm, when were the, the walls built", "walls.built"},
                                  {"where is the sponza, I mean the rector's palace", "rector.where"},
                                  {"the walls, I mean the fortress, where is it", "lovrijenac.where"}}) {
    auto j = ask(load.script, {question, target, "author", 0});
    EXPECT_EQ(j.verdict, Verdict::Appropriate) << question << " -> " << j.reply;
  }
}

}  // namespace
}  // namespace dubravka::dialogue::testing
