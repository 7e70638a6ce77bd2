// d:fallback="keep": a broad pattern that retrieval may override when it is confident, and that
// otherwise answers itself (never the catch-all). The tour's Choice state: "Yes, tell me about the
// walls" was answered "Gladly. I can tell you about ... the walls ..." (YES * took every yes).
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

std::string choice_script(const std::string& fallback) {
  return aiml(R"(<d:match threshold="0.6"/>
    <category d:id="clarify"><pattern>*</pattern><template>pardon?</template></category>
    <category d:id="choice.yes"><pattern>YES</pattern><d:example>yes go on</d:example><template>Gladly. Walls or cable car?</template></category>
    <category )" + fallback + R"(><pattern>YES *</pattern><template><srai>YES</srai></template></category>
    <category d:id="walls.length"><pattern>HOW LONG ARE THE WALLS</pattern><d:example>tell me about the walls</d:example><template>two kilometres</template></category>
    <category d:id="cable.price"><pattern>HOW MUCH IS THE CABLE CAR</pattern><template>27 euros</template></category>)");
}

TEST(YesWithAWish, AConfidentWishIsAnsweredAndAnythingElseIsStillAYes) {
  Harness keep(choice_script(R"(d:fallback="keep")"));
  EXPECT_EQ(keep.say("yes tell me about the walls"), "two kilometres");
  EXPECT_EQ(keep.say("yes go on"), "Gladly. Walls or cable car?");
  EXPECT_EQ(keep.say("yes daily by the sea"), "Gladly. Walls or cable car?") << "a doubtful wish: still a yes";
  EXPECT_EQ(keep.say("yes how much is the sea"), "Gladly. Walls or cable car?") << "placed elsewhere, unsure: still a yes";
  // The two older kinds: a plain pattern takes every yes; d:fallback="true" asks again when unsure.
  Harness plain(choice_script(""));
  EXPECT_EQ(plain.say("yes tell me about the walls"), "Gladly. Walls or cable car?");
  Harness asks(choice_script(R"(d:fallback="true")"));
  EXPECT_EQ(asks.say("yes how much is the sea"), "pardon?");
}

TEST(YesWithAWish, CheckRefusesAFallbackThatIsNotTrueFalseOrKeep) {
  const auto problems = problems_of(aiml(R"(<category d:fallback="sometimes"><pattern>YES *</pattern><template>ok</template></category>)"));
  EXPECT_NE(problems.find("bad.aiml:2:"), std::string::npos) << problems;
  EXPECT_NE(problems.find("d:fallback='sometimes' must be true, false or keep"), std::string::npos) << problems;
}

// The tour itself: after "Would you like to hear something else?", a yes that names a sight is
// answered with that sight; a plain yes or "no, let us go on" keep their answers.
TEST(YesWithAWish, TheToursOfferTakesAYesThatNamesASight) {
  auto offer = [](const std::string& answer) {
    Harness h(tour_script());
    reach_the_offer(h);
    EXPECT_EQ(h.engine().state(), "Choice");
    return h.say(answer, "right");
  };
  EXPECT_NE(offer("yes tell me about the walls").find("The city walls run all the way around"), std::string::npos);
  EXPECT_NE(offer("yes the cable car please").find("Mount Srđ"), std::string::npos);
  EXPECT_EQ(offer("yes go on").rfind("Gladly.", 0), 0u);
  EXPECT_EQ(offer("no let us go on"), "All right, then let us carry on.");
}

}  // namespace
}  // namespace dubravka::dialogue::testing
