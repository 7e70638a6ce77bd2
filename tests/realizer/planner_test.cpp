#include "dubravka/realizer/planner.hpp"

#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

std::string bml(const std::string& body, const std::string& id = "b1") {
  return R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\">" + body + "</bml>";
}

TEST(Planner, ForwardAndBackwardReferences) {
  // h1 refers forward to h2, h3 backward to h2.
  Planned p = plan_text(bml(R"(<head id="h1" lexeme="NOD" start="h2:end+0.5"/>
                               <head id="h2" lexeme="NOD" start="2"/>
                               <head id="h3" lexeme="NOD" end="h2:start"/>)"));
  EXPECT_NEAR(p.t("h2:start"), 2, kMs);
  EXPECT_NEAR(p.t("h1:start"), p.t("h2:end") + 0.5, kMs);
  EXPECT_NEAR(p.t("h3:end"), 2, kMs);
}

TEST(Planner, CycleThroughDurationsIsDetected) {
  // a starts when b ends and b starts when a ends: impossible for anything that takes time.
  Planned p = plan_text(bml(R"(<head id="a" lexeme="NOD" start="b:end"/><head id="b" lexeme="NOD" start="a:end"/>)"));
  EXPECT_EQ(p.block().behaviours.size(), 1u);
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "dropped"));
}

TEST(Planner, ContradictoryOffsetsAreDetected) {
  Planned p = plan_text(bml(R"(<head id="a" lexeme="NOD" start="b:start+1"/><head id="b" lexeme="NOD" start="a:start+1"/>)"));
  EXPECT_EQ(p.block().behaviours.size(), 1u);
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "contradicting references or a cycle"));
}

TEST(Planner, RequiredBehaviourThatCannotBeScheduledFailsTheBlock) {
  Planned p = plan_text(bml(R"(<required><head id="h" lexeme="NOD" start="2" end="1"/></required><head id="ok" lexeme="NOD"/>)"));
  EXPECT_TRUE(p.block().failed);
  EXPECT_NE(p.block().failure.find("required behaviour h"), std::string::npos) << p.block().failure;
  EXPECT_TRUE(p.block().behaviours.empty());
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "fails"));
}

TEST(Planner, RequiredBehaviourWithMissingReferenceFailsTheBlock) {
  Planned p = plan_text(bml(R"(<required><head id="h" lexeme="NOD" start="ghost:end"/></required>)"));
  EXPECT_TRUE(p.block().failed);
  EXPECT_NE(p.block().failure.find("ghost"), std::string::npos);
}

TEST(Planner, ImpossibleBeforeBetweenFixedBehaviours) {
  std::string body = R"(<head id="a" lexeme="NOD" start="5"/><head id="b" lexeme="NOD" start="1"/>
                        <constraint><before ref="b:start"><sync ref="a:start"/></before></constraint>)";
  Planned loose = plan_text(bml(body));
  EXPECT_FALSE(loose.block().failed);
  EXPECT_TRUE(loose.has_warning("IMPOSSIBLE_TO_SCHEDULE", "constraint ignored"));
  EXPECT_NEAR(loose.t("a:start"), 5, kMs);
  Planned strict = plan_text(bml("<required>" + body.substr(body.find("<constraint>")) + "</required>" +
                                 body.substr(0, body.find("<constraint>"))));
  EXPECT_TRUE(strict.block().failed);
}

TEST(Planner, AfterMovesAFloatingBehaviourLater) {
  Planned p = plan_text(bml(R"(<head id="a" lexeme="NOD" start="3"/><gesture id="g" lexeme="BEAT"/>
                               <constraint><after ref="a:end"><sync ref="g:start"/></after></constraint>)"));
  EXPECT_NEAR(p.t("g:start"), p.t("a:end"), kMs);
}

TEST(Planner, NodRepetitionsGrowBy75Percent) {
  Planned p = plan_text(bml(R"(<head id="n1" lexeme="NOD"/><head id="n2" lexeme="NOD" repetition="2"/>
                               <head id="n3" lexeme="NOD" repetition="3"/>)"));
  double one = p.t("n1:end") - p.t("n1:start");
  EXPECT_NEAR(one, 0.6, kMs);
  EXPECT_NEAR(p.t("n2:end") - p.t("n2:start"), one * 1.75, kMs);
  EXPECT_NEAR(p.t("n3:end") - p.t("n3:start"), one * 2.5, kMs);
}

TEST(Planner, IndexedStrokeReference) {
  Planned p = plan_text(bml(R"(<head id="n" lexeme="NOD" repetition="3"/><gesture id="g" lexeme="BEAT" stroke="n:stroke:2"/>)"));
  // Strokes repeat every 0.75 nod lengths after the first.
  EXPECT_NEAR(p.t("g:stroke"), p.t("n:stroke") + 0.75 * 0.6, kMs);
  EXPECT_EQ(p.block().find("n")->find("stroke:2")->reported, false);
}

TEST(Planner, FaceUsesAttackSustainDecay) {
  Planned p = plan_text(bml(R"(<faceLexeme id="f" lexeme="SMILE"/>)"));
  EXPECT_NEAR(p.t("f:attackPeak"), 0.4, kMs);
  EXPECT_NEAR(p.t("f:relax"), 1.6, kMs);
  EXPECT_NEAR(p.t("f:end"), 1.95, kMs);
}

TEST(Planner, GazeTakesLongerForLargerTurns) {
  Planned p = plan_text(bml(R"(<gaze id="small" target="a" influence="NECK"/>
                               <gaze id="big" target="a" influence="NECK" offsetAngle="60"/>)"));
  EXPECT_GT(p.t("big:ready"), p.t("small:ready") + 0.1);
}

TEST(Planner, LocomotionDurationFromDistance) {
  // One walk at a time: two in one block would be a conflict (the later one dropped).
  Planned walk = plan_text(bml(R"(<locomotion id="l" target="3;0;4"/>)"));
  Planned run = plan_text(bml(R"(<locomotion id="r" target="3;0;4" manner="RUN"/>)"));
  EXPECT_NEAR(walk.t("l:end"), 5 / 1.2 + 0.5, kMs);
  EXPECT_NEAR(run.t("r:end"), 5 / 3.0 + 0.5, kMs);
}

// A provider with fixed word times stands in for a TTS engine (issue 5 plugs espeak-ng in here).
class FixedTiming final : public SpeechTiming {
 public:
  SpeechTimes time(const std::vector<std::string>& words, const std::string&) const override {
    SpeechTimes t;
    for (std::size_t i = 0; i < words.size(); ++i) t.word_starts.push_back(0.5 * static_cast<double>(i));
    t.duration = 0.5 * static_cast<double>(words.size());
    return t;
  }
};

TEST(Planner, SpeechTimesComeFromTheProvider) {
  FixedTiming timing;
  ParseResult r = parse_bml(bml(R"(<speech id="s"><text>one two <sync id="m"/>three four</text></speech>
                                   <gesture id="g" lexeme="BEAT" stroke="s:m"/>)"));
  PlannedBlock b = plan_block(std::move(r.blocks.at(0)), timing);
  EXPECT_NEAR(b.find("s")->find("m")->time - b.find("s")->start(), 1.0, kMs);
  EXPECT_NEAR(b.find("s")->end() - b.find("s")->start(), 2.0, kMs);
  EXPECT_NEAR(b.find("g")->find("stroke")->time, b.find("s")->find("m")->time, kMs);
  EXPECT_GE(b.find("g")->start(), -kMs);
}

TEST(Planner, EstimatorIsDeterministicAndCountsSyllables) {
  EXPECT_EQ(EstimatedSpeechTiming::syllables("Dubrovnik"), 3);
  EXPECT_EQ(EstimatedSpeechTiming::syllables("a"), 1);
  EXPECT_EQ(EstimatedSpeechTiming::syllables("--"), 0);
  EstimatedSpeechTiming slow(SpeechRate{2.0, 0.1, 0, 0});
  SpeechTimes t = slow.time({"Dubrovnik", "is", "old."}, "");
  EXPECT_NEAR(t.word_starts[1], 1.5, 1e-9);
  EXPECT_NEAR(t.duration, 1.5 + 0.5 + 0.5, 1e-9);
}

TEST(Planner, SyncPointsOfEveryPlannedBehaviourAreInOrder) {
  Planned p = plan_file("openbmlparser/bmltest/testoffset3.xml");
  for (const PlannedBehaviour& b : p.block().behaviours) {
    double last = -1;
    for (const PlannedSync& s : b.syncs) {
      if (!s.reported) continue;
      EXPECT_GE(s.time, last - 1e-9) << b.id() << ":" << s.name;
      last = s.time;
    }
  }
}

TEST(Planner, CopiedPlanPointsAtItsOwnSpecs) {
  Planned p = plan_text(bml(R"(<head id="h" lexeme="NOD"/>)"));
  PlannedBlock copy = p.block();
  EXPECT_EQ(copy.behaviours[0].spec, &copy.source.behaviours[0]);
  EXPECT_EQ(copy.behaviours[0].id(), "h");
}

}  // namespace
}  // namespace dubravka::realizer::test

namespace dubravka::realizer::test {
namespace {

TEST(Planner, AbsurdlyDistantTimesAreRefused) {
  Planned p = plan_text(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b"><head id="h" lexeme="NOD" start="1e300"/></bml>)");
  EXPECT_FALSE(p.planned("h"));
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "beyond any sensible plan"));
}

}  // namespace
}  // namespace dubravka::realizer::test
