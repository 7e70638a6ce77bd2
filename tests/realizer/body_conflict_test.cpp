// A merging behaviour that needs a busy body part waits for it when it is free to move (nothing else
// in its block is synchronised with it) and the wait is short; otherwise it is dropped.
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

std::string bml(const std::string& id, const std::string& body) {
  return R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\">" + body + "</bml>";
}

TEST(BodyConflict, AFreeBehaviourWaitsForTheBodyPart) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<head id="nod" lexeme="NOD" start="0" end="1.5"/>)"));
  h.run_until(0.5);
  h.realizer().submit(bml("b2", R"(<head id="shake" lexeme="SHAKE"/><gesture id="g" lexeme="BEAT"/>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b2:shake retimed: the head is busy with b1:nod until 1.500 s"));
  EXPECT_NEAR(h.time_of("syncPointProgress", "b2:shake:start"), 1.5, kMs);
  EXPECT_NEAR(h.time_of("syncPointProgress", "b2:shake:end"), 1.5 + 0.8, kMs);  // its duration is kept
  EXPECT_NEAR(h.time_of("syncPointProgress", "b2:g:start"), 0.5, kMs);          // the arm was free
  EXPECT_NEAR(h.time_of("blockProgress", "b2:end"), 2.3, kMs);
}

TEST(BodyConflict, ABehaviourOthersAreSynchronisedWithIsNotMoved) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<head id="nod" lexeme="NOD" start="0" end="1.5"/>)"));
  h.run_until(0.5);
  h.realizer().submit(bml("b2", R"(<head id="shake" lexeme="SHAKE"/><gesture id="g" lexeme="BEAT" stroke="shake:stroke"/>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b2:shake dropped: the head is busy with b1:nod"));
  EXPECT_EQ(h.count("syncPointProgress", "b2:shake:start"), 0);
}

TEST(BodyConflict, AWaitLongerThanTheLimitDrops) {
  RealizerOptions options;
  options.max_retime = 0.5;
  Harness h(options);
  h.realizer().submit(bml("b1", R"(<head id="nod" lexeme="NOD" start="0" end="1.5"/>)"));
  h.run_until(0.5);
  h.realizer().submit(bml("b2", R"(<head id="shake" lexeme="SHAKE"/>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b2:shake dropped"));
}

TEST(BodyConflict, AMovedBehaviourIsCheckedAgainAtItsNewPlace) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<head id="nod" lexeme="NOD" start="0" end="1"/>)"));
  h.realizer().submit(bml("b2", R"(<head id="tilt" lexeme="TILT" start="1" end="1.8"/>)"));
  h.run_until(0.2);
  h.realizer().submit(bml("b3", R"(<head id="shake" lexeme="SHAKE"/>)"));
  h.run_to_end();
  EXPECT_NEAR(h.time_of("syncPointProgress", "b3:shake:start"), 1.8, kMs);
}

TEST(BodyConflict, SpeechIsNeverMoved) {
  Harness h;
  h.realizer().submit(bml("b1", R"(<speech id="s"><text>Hello there.</text></speech>)"));
  h.run_until(0.1);
  h.realizer().submit(bml("b2", R"(<speech id="s"><text>And welcome.</text></speech>)"));
  h.run_to_end();
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b2:s dropped"));
}

}  // namespace
}  // namespace dubravka::realizer::test
