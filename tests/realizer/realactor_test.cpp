// The RealActor dialect of the thesis (section 3.2.1 and the reference manual's script examples).
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

// Thesis 3.2.1: the beat strikes on "doing" and the nod's stroke falls on the gesture's start.
TEST(RealActor, TrustMeIKnowWhatImDoing) {
  Planned p = plan_text(R"(<?BML version="1.0"?>
<act>
<bml id="bml2">
  <gesture id="g1" stroke="s1:tm" type="beat" hand="right" handlocation="outward:center;near"/>
  <speech id="s1"><text> Trust me, I know what I'm <sync id="tm"/> doing. </text></speech>
  <head id="h1" stroke="g1:start" action="rotation" rotation="nod" amount="1"/>
</bml>
</act>)");
  ASSERT_EQ(p.blocks.size(), 1u);
  EXPECT_NEAR(p.t("g1:stroke"), p.t("s1:tm"), kMs);
  EXPECT_NEAR(p.t("h1:stroke"), p.t("g1:start"), kMs);
  EXPECT_LT(p.t("h1:start"), p.t("g1:start"));  // the nod starts before the gesture
  EXPECT_GE(p.t("h1:start"), -kMs);
  const PlannedBehaviour* g = p.block().find("g1");
  EXPECT_EQ(g->spec->attribute("lexeme"), "BEAT");
  EXPECT_EQ(g->spec->attribute("mode"), "RIGHT_HAND");
  EXPECT_EQ(p.block().find("h1")->spec->attribute("lexeme"), "NOD");
}

// Appendix example 1: two blocks inside <ra:animation>, locomotion, audio-file speech with measured
// sync times, bm:face in the "extern" namespace, and an <emit>.
TEST(RealActor, ReferenceManualExampleOne) {
  Planned p = plan_text(R"(<?BML version="1.0"?>
<act>
<ra:animation xmlns:bm="extern">
<bml id="bml5">
    <locomotion id="l1" type="target" manner="walk" target="0.7;0.0;4.8" facing="front"/>
    <head id="h2" action="rotation" rotation="nod" amount="0.1"/>
    <speech id="s1"><text>Hello, my name is <sync id="tm"/> Dubravka. </text></speech>
    <gesture id="g1" stroke="s1:tm" type="beat" hand="both" handshape="cup" movementdirection="forward"/>
    <head id="h1" start="s1:tm" action="rotation" rotation="nod" amount="1"/>
    <face id="f2" start="s1:end" type="blink" amount="0"/>
    <emit id="emitter1" start="g1:end">
        <event id="event1">
            Optional information.
        </event>
    </emit>
</bml>
<bml id="bml8">
    <head id="h1" start="ex2:start" action="orientation" orientation="down" amount="1"/>
    <speech id="s1">
      <file ref="Intro.wav">
        <text> Bok, moje ime je Dubravka. Ja cu biti vas turisticki <sync id="tm" time="2.3"/> vodici po Dubrovniku. </text>
      </file>
    </speech>
    <face id="f3" start="s1:start" type="eyebrow" direction="y" amount="0.7"/>
    <bm:face start="s1:tm" category="expression" id="ex2" type="joy" intensity="0.8"/>
</bml>
</ra:animation>
</act>)");
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_FALSE(p.block(0).failed);
  EXPECT_NEAR(p.t("l1:end", 0) - p.t("l1:start", 0), std::sqrt(0.7 * 0.7 + 4.8 * 4.8) / 1.2 + 0.5, kMs);
  EXPECT_NEAR(p.t("g1:stroke", 0), p.t("s1:tm", 0), kMs);
  EXPECT_NEAR(p.t("h1:start", 0), p.t("s1:tm", 0), kMs);
  EXPECT_NEAR(p.t("f2:start", 0), p.t("s1:end", 0), kMs);
  EXPECT_NEAR(p.t("emitter1:start", 0), p.t("g1:end", 0), kMs);
  EXPECT_EQ(p.block(0).find("g1")->spec->attribute("mode"), "BOTH_HANDS");
  EXPECT_EQ(p.block(0).find("f2")->type(), BehaviourType::FaceLexeme);
  EXPECT_EQ(p.block(0).find("emitter1")->spec->event_id, "event1");
  EXPECT_EQ(p.block(0).find("emitter1")->spec->event_text, "Optional information.");
  // Block 2: the measured sync time of the recording is used as is.
  EXPECT_NEAR(p.t("s1:tm", 1) - p.t("s1:start", 1), 2.3, kMs);
  EXPECT_EQ(p.block(1).find("s1")->spec->audio_file, "Intro.wav");
  EXPECT_EQ(p.block(1).find("ex2")->type(), BehaviourType::FaceLexeme);
  EXPECT_EQ(p.block(1).find("ex2")->spec->attribute("lexeme"), "JOY");
  EXPECT_NEAR(p.t("ex2:start", 1), p.t("s1:tm", 1), kMs);
  EXPECT_NEAR(p.t("h1:start", 1), p.t("ex2:start", 1), kMs);
  EXPECT_EQ(p.block(1).find("h1")->type(), BehaviourType::HeadDirectionShift);
  EXPECT_NEAR(p.t("f3:start", 1), p.t("s1:start", 1), kMs);
}

// Appendix example 2: FACS action units with au_duration (attack;sustain;decay ms, or overall ms).
TEST(RealActor, ReferenceManualExampleTwoActionUnits) {
  Planned p = plan_text(R"(<?BML version="1.0"?>
<act>
<bml id="bml5">
  <face id="f2" type="facs" au="1" amount="0.5" au_duration="400;600;400"/>
  <face id="f3" type="facs" au="6" amount="0.7" au_duration="200;2200;500"/>
  <face id="f4" start="f2:end" type="facs" au="12" amount="0.6" au_duration="1000"/>
  <face id="f5" type="facs" au="1" intensity="E" start="5"/>
</bml>
</act>)");
  EXPECT_NEAR(p.t("f2:attackPeak"), 0.4, kMs);
  EXPECT_NEAR(p.t("f2:relax"), 1.0, kMs);
  EXPECT_NEAR(p.t("f2:end"), 1.4, kMs);
  EXPECT_NEAR(p.t("f3:end"), 2.9, kMs);
  EXPECT_NEAR(p.t("f4:start"), 1.4, kMs);
  EXPECT_NEAR(p.t("f4:end") - p.t("f4:start"), 1.0, kMs);
  EXPECT_NEAR(p.t("f5:end") - p.t("f5:start"), 0.4 + 1.2 + 0.35, kMs);  // defaults
  EXPECT_EQ(p.block().find("f2")->type(), BehaviourType::FaceFacs);
  EXPECT_EQ(p.block().find("f5")->spec->attribute("amount"), "1.000000");
}

TEST(RealActor, AppendixScriptsInTheThesisTextPlan) {
  // The thesis text itself holds the scripts; the first one must plan without warnings about timing.
  std::string text = read_text(std::filesystem::path(DUBRAVKA_SHARED_SEED) / "000_ba4ffb92658742c4.txt");
  std::size_t from = text.find("<act>\n<bml id=\"bml2\">");
  ASSERT_NE(from, std::string::npos);
  std::size_t to = text.find("</act>", from);
  Planned p = plan_text(text.substr(from, to + 6 - from));
  ASSERT_EQ(p.blocks.size(), 1u);
  EXPECT_EQ(p.block().behaviours.size(), 3u);
  EXPECT_FALSE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE"));
  EXPECT_NEAR(p.t("g1:stroke"), p.t("s1:tm"), kMs);
}

}  // namespace
}  // namespace dubravka::realizer::test
