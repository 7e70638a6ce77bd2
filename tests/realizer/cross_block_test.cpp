// References into another block (`bml1:speech1:w3`): resolved for blocks that merge in while the other
// one runs, refused with a reason otherwise.
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

std::string bml(const std::string& id, const std::string& body, const std::string& extra = "") {
  return R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\" " + extra + ">" + body + "</bml>";
}
const std::string kLongNod = R"(<head id="nod" lexeme="NOD" start="0" stroke="4" end="10"/>)";

TEST(CrossBlock, AMergedBlockSynchronisesWithAPointOfARunningBlock) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(1);
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT" stroke="b1:nod:stroke+0.5"/>)"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("syncPointProgress", "b2:g:stroke"), 4.5, kMs);
  EXPECT_FALSE(h.has_warning("NO_SUCH_TARGET"));
}

TEST(CrossBlock, SpeechWordsOfAnotherBlockCanBeReferred) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<speech id="s"><text>Welcome to <sync id="w"/>Dubrovnik, the pearl of the Adriatic.</text></speech>)"));
  const double word = h.time_of("syncPointProgress", "b1:s:w");  // not yet delivered
  EXPECT_LT(word, 0);
  h.realizer().submit(bml("b2", R"(<head id="n" lexeme="NOD" stroke="b1:s:w"/>)"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("syncPointProgress", "b2:n:stroke"), h.time_of("syncPointProgress", "b1:s:w"), kMs);
}

TEST(CrossBlock, AMissingBlockOrPointIsReportedAndIgnored) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT" stroke="nothere:nod:stroke"/>)"));
  h.realizer().submit(bml("b3", R"(<faceLexeme id="f" lexeme="SMILE" attackPeak="b1:nod:sway"/>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("NO_SUCH_TARGET", "no such block is scheduled"));
  EXPECT_TRUE(h.has_warning("NO_SUCH_TARGET", "has no sync point"));
  // Ignored references leave the behaviours placed by their own model, from their block's start.
  EXPECT_GE(h.time_of("syncPointProgress", "b2:g:stroke"), 0);
  EXPECT_GE(h.time_of("syncPointProgress", "b3:f:attackPeak"), 0);
}

TEST(CrossBlock, AnAppendedBlockCannotReferToAnotherBlock) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT" stroke="b1:nod:stroke"/>)", R"(composition="APPEND")"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("NO_SUCH_TARGET", "appended or preplanned"));
}

TEST(CrossBlock, APointAlreadyPastDropsTheBehaviourUnlessRequiredFailsTheBlock) {
  Harness h;
  h.realizer().submit(bml("b1", kLongNod));
  h.run_until(5);
  h.realizer().submit(bml("b2", R"(<gesture id="g" lexeme="BEAT" stroke="b1:nod:stroke"/>)"));
  h.realizer().submit(bml("b3", R"(<required><gesture id="g" lexeme="BEAT" stroke="b1:nod:stroke"/></required>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b2"));
  EXPECT_LT(h.time_of("syncPointProgress", "b2:g:stroke"), 0);
  EXPECT_LT(h.time_of("blockProgress", "b3:start"), 0);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b3 fails"));
}

}  // namespace
}  // namespace dubravka::realizer::test
