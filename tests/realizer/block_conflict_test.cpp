// Body-part conflicts inside one block (BML 1.0): two behaviours of the same kind that need one body part
// at once give exactly one warning naming both, and the later one gives way: merged (gaze, head,
// gesture, face: both keep their timing) or dropped (speech, locomotion, posture) unless it is <required>.
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

std::string bml(const std::string& body) {
  return R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b1">)" + body + "</bml>";
}

std::vector<Feedback> warnings(const Harness& h) { return h.of_kind("warningFeedback"); }

struct Conflict {
  bool merged;
  const char* part;
  const char* earlier;  // id
  const char* later;    // id
  const char* body;
};

void PrintTo(const Conflict& c, std::ostream* os) {
  *os << c.part << ": " << c.earlier << " then " << c.later << (c.merged ? " (merged)" : " (dropped)");
}

class BlockConflict : public ::testing::TestWithParam<Conflict> {};

TEST_P(BlockConflict, OneWarningNamingBothAndTheLaterOneGivesWay) {
  const Conflict& c = GetParam();
  Harness h;
  h.realizer().submit(bml(c.body));
  h.run_to_end();
  const std::vector<Feedback> w = warnings(h);
  ASSERT_EQ(w.size(), 1u) << c.part;
  const std::string& text = w[0].xml;
  const std::string later = std::string("b1:") + c.later, earlier = std::string("b1:") + c.earlier;
  EXPECT_NE(text.find("IMPOSSIBLE_TO_SCHEDULE"), std::string::npos) << text;
  EXPECT_NE(text.find(later + (c.merged ? " merged with " : " dropped: ")), std::string::npos) << text;
  EXPECT_NE(text.find(earlier), std::string::npos) << text;
  EXPECT_NE(text.find(c.part), std::string::npos) << text;
  // Merged: both run as written; dropped: the later one never starts.
  EXPECT_EQ(h.count("syncPointProgress", later + ":start"), c.merged ? 1 : 0) << c.part;
  EXPECT_EQ(h.count("syncPointProgress", later + ":end"), c.merged ? 1 : 0) << c.part;
  EXPECT_EQ(h.count("syncPointProgress", earlier + ":end"), 1) << c.part;
  EXPECT_EQ(h.count("blockProgress", "b1:end"), 1);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBodyPart, BlockConflict,
    ::testing::Values(
        Conflict{true, "eyes", "g1", "g2", R"(<gaze id="g1" target="user.left"/><gaze id="g2" target="user.right" start="0.3"/>)"},
        Conflict{true, "eyes", "g1", "g2", R"(<gazeShift id="g1" target="user.left" influence="NECK"/><gaze id="g2" target="user.right" start="0.1"/>)"},
        Conflict{true, "head", "h1", "h2", R"(<head id="h1" lexeme="NOD"/><head id="h2" lexeme="SHAKE" start="0.3"/>)"},
        Conflict{true, "face:SMILE", "f1", "f2", R"(<faceLexeme id="f1" lexeme="SMILE"/><faceLexeme id="f2" lexeme="smile" amount="0.9" start="0.5"/>)"},
        Conflict{true, "face:au12", "f1", "f2", R"(<faceFacs xmlns="http://www.bml-initiative.org/bml/coreextensions-1.0" id="f1" au="12"/>)"
                                           R"(<faceFacs xmlns="http://www.bml-initiative.org/bml/coreextensions-1.0" id="f2" au="12" start="0.5"/>)"},
        Conflict{true, "right_arm", "a1", "a2", R"(<gesture id="a1" lexeme="BEAT"/><gesture id="a2" lexeme="WAVE" start="0.3"/>)"},
        Conflict{true, "left_arm", "a1", "a2", R"(<gesture id="a1" lexeme="BEAT" mode="LEFT_HAND"/><pointing id="a2" target="user.left" mode="LEFT_HAND" start="0.3"/>)"},
        Conflict{true, "left_arm", "a1", "a2", R"(<gesture id="a1" lexeme="CUP" mode="BOTH_HANDS"/><gesture id="a2" lexeme="BEAT" mode="LEFT_HAND" start="0.3"/>)"},
        Conflict{false, "legs", "l1", "l2", R"(<locomotion id="l1" target="2;0;0"/><locomotion id="l2" target="0;0;1" start="0.5"/>)"},
        Conflict{false, "torso", "p1", "p2", R"(<posture id="p1"><stance type="STANDING"/></posture><postureShift id="p2" start="0.5"><stance type="SITTING"/></postureShift>)"},
        Conflict{false, "legs", "p1", "l2", R"(<posture id="p1"><stance type="STANDING"/></posture><locomotion id="l2" target="1;0;0" start="0.5"/>)"},
        Conflict{false, "voice", "s1", "s2", R"(<speech id="s1"><text>The walls of Dubrovnik are almost two kilometres long.</text></speech>)"
                                       R"(<speech id="s2" start="0.5"><text>Welcome.</text></speech>)"}),
    [](const ::testing::TestParamInfo<Conflict>& info) { return "Case" + std::to_string(info.index); });

TEST(BlockConflictRule, AtTheSameStartTheOneWrittenLaterGivesWay) {
  Harness h;
  h.realizer().submit(bml(R"(<gaze id="first" target="user.left"/><gaze id="second" target="user.right"/>)"));
  h.run_to_end();
  ASSERT_EQ(warnings(h).size(), 1u);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:second merged with b1:first (0.000 .. 1.130 s), which has the eyes"));
  Harness walk;
  walk.realizer().submit(bml(R"(<locomotion id="first" target="1;0;0"/><locomotion id="second" target="2;0;0"/>)"));
  walk.run_to_end();
  ASSERT_EQ(warnings(walk).size(), 1u);
  EXPECT_TRUE(walk.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:second dropped: b1:first (0.000 .. 1.333 s) has the legs in the same block"));
  EXPECT_EQ(walk.count("syncPointProgress", "b1:first:end"), 1);
}

TEST(BlockConflictRule, TheLaterOneIsTheOneThatStartsLaterWhereverItIsWritten) {
  Harness h;
  h.realizer().submit(bml(R"(<speech id="late" start="0.3"><text>Later.</text></speech><speech id="early"><text>Welcome to the old town of Dubrovnik.</text></speech>)"));
  h.run_to_end();
  ASSERT_EQ(warnings(h).size(), 1u);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:late dropped: b1:early"));
  EXPECT_EQ(h.count("syncPointProgress", "b1:early:end"), 1);
}

TEST(BlockConflictRule, ARequiredLaterBehaviourTakesThePart) {
  Harness h;
  h.realizer().submit(bml(R"(<locomotion id="l1" target="3;0;0"/><required><locomotion id="l2" target="0;0;2" start="0.3"/></required>)"));
  h.run_to_end();
  ASSERT_EQ(warnings(h).size(), 1u);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:l1 dropped: required b1:l2 needs the legs"));
  EXPECT_EQ(h.count("syncPointProgress", "b1:l1:start"), 0);
  EXPECT_EQ(h.count("syncPointProgress", "b1:l2:end"), 1);
}

TEST(BlockConflictRule, TwoRequiredBehavioursOnOnePartFailTheBlock) {
  Harness h;
  h.realizer().submit(bml(R"(<required><speech id="s1"><text>Welcome to the old town.</text></speech><speech id="s2" start="0.2"><text>Hello.</text></speech></required>)"));
  h.run_to_end();
  ASSERT_EQ(warnings(h).size(), 1u);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "block b1 fails: required s1"));
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "and s2"));
  EXPECT_EQ(h.count("syncPointProgress", "b1:s1:start"), 0);
}

// A required behaviour that is merged keeps its timing like any merged one.
TEST(BlockConflictRule, RequiredGazesAreMerged) {
  Harness h;
  h.realizer().submit(bml(R"(<required><gaze id="g1" target="user.left"/><gaze id="g2" target="user.right" start="0.3"/></required>)"));
  h.run_to_end();
  ASSERT_EQ(warnings(h).size(), 1u);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:g2 merged with b1:g1"));
  EXPECT_EQ(h.count("syncPointProgress", "b1:g1:end"), 1);
  EXPECT_EQ(h.count("syncPointProgress", "b1:g2:end"), 1);
}

// What the motion engine layers, and behaviours one after the other, are no conflict.
TEST(BlockConflictRule, DifferentPartsKindsOrTimesDoNotConflict) {
  for (const char* body : {
           R"(<gesture id="a1" lexeme="BEAT" mode="LEFT_HAND"/><gesture id="a2" lexeme="BEAT" mode="RIGHT_HAND"/>)",
           R"(<faceFacs xmlns="http://www.bml-initiative.org/bml/coreextensions-1.0" id="f1" au="1"/>)"
           R"(<faceFacs xmlns="http://www.bml-initiative.org/bml/coreextensions-1.0" id="f2" au="2"/>)",
           R"(<gaze id="g1" target="user.left" influence="HEAD"/><head id="h1" lexeme="NOD"/>)",
           R"(<gaze id="g1" target="user.left"/><gaze id="g2" target="user.right" start="g1:end"/>)",
           R"(<speech id="s1"><text>Welcome to Dubrovnik.</text></speech><speech id="s2" start="s1:end"><text>Follow me.</text></speech>)",
       }) {
    Harness h;
    h.realizer().submit(bml(body));
    h.run_to_end();
    EXPECT_TRUE(warnings(h).empty()) << body << "\n" << (warnings(h).empty() ? "" : warnings(h)[0].xml);
    EXPECT_EQ(h.count("blockProgress", "b1:end"), 1) << body;
  }
}

// `bml plan` and every other user of the planner see the same resolution.
TEST(BlockConflictRule, ThePlanLeavesTheDroppedBehaviourOut) {
  Planned p = plan_text(bml(R"(<locomotion id="l1" target="2;0;0"/><locomotion id="l2" target="1;0;0" start="0.3"/>)"));
  ASSERT_EQ(p.blocks.size(), 1u);
  ASSERT_EQ(p.blocks[0].behaviours.size(), 1u);
  EXPECT_EQ(p.blocks[0].behaviours[0].id(), "l1");
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "b1:l2 dropped"));
  EXPECT_NEAR(p.blocks[0].duration, p.t("l1:end"), 1e-9);
}

}  // namespace
}  // namespace dubravka::realizer::test
