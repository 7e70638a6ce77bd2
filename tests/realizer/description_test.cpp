// <description> alternatives: the highest-priority one the realizer can realise replaces the core
// behaviour (keeping its id and sync references); unknown types fall back to the core behaviour.
#include <gtest/gtest.h>

#include "dubravka/realizer/bml_parser.hpp"
#include "realizer_test_support.hpp"

namespace dubravka::realizer {
namespace {

const std::string kHead = R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ra="http://hrc.fer.hr/realactor" id="b">)";

const BehaviourSpec& only_behaviour(const ParseResult& r) {
  EXPECT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks.at(0).behaviours.size(), 1u);
  return r.blocks.at(0).behaviours.at(0);
}

TEST(Description, UnsupportedTypeFallsBackToTheCoreBehaviour) {
  auto r = parse_bml(kHead + R"(<gesture id="g" lexeme="BEAT" stroke="1">
      <description priority="2" type="application/x-murml"><murmlgesture/></description></gesture></bml>)");
  const auto& g = only_behaviour(r);
  EXPECT_EQ(g.type, BehaviourType::Gesture);
  EXPECT_EQ(g.attribute("lexeme"), "BEAT");
  EXPECT_EQ(g.description_used, "");
  EXPECT_EQ(g.descriptions, std::vector<std::string>{"application/x-murml"});
}

TEST(Description, RealActorAlternativeReplacesTheCoreBehaviourAndKeepsItsTiming) {
  auto r = parse_bml(kHead + R"(<face id="f" lexeme="SMILE" start="1" end="3">
      <description priority="1" type="application/x-murml"><murmlface/></description>
      <description priority="3" type="application/realactor+xml"><ra:face type="joy" intensity="D" end="4"/></description>
      <description priority="2" type="application/realactor+xml"><ra:face type="surprise"/></description>
    </face></bml>)");
  const auto& f = only_behaviour(r);
  EXPECT_EQ(f.id, "f");
  EXPECT_EQ(f.type, BehaviourType::FaceLexeme);
  EXPECT_EQ(f.attribute("lexeme"), "JOY");
  EXPECT_DOUBLE_EQ(f.number("amount", 0), 0.8);
  EXPECT_EQ(f.description_used, "application/realactor+xml");
  // The core element's start carries over; the description's own end wins over the core's.
  std::map<std::string, std::string> syncs(f.syncs.begin(), f.syncs.end());
  EXPECT_EQ(syncs["start"], "1");
  EXPECT_EQ(syncs["end"], "4");
}

TEST(Description, ADescriptionWhoseContentIsUnknownIsSkippedForTheNextOne) {
  auto r = parse_bml(kHead + R"(<gesture id="g" lexeme="BEAT">
      <description priority="9" type="application/realactor+xml"><ra:dance/></description>
      <description priority="1" type="application/bml+xml"><head lexeme="NOD" repetition="2"/></description>
    </gesture></bml>)");
  const auto& g = only_behaviour(r);
  EXPECT_EQ(g.type, BehaviourType::Head);
  EXPECT_EQ(g.attribute("lexeme"), "NOD");
  EXPECT_EQ(g.description_used, "application/bml+xml");
}

TEST(Description, TheChosenAlternativeIsWhatThePlannerTimes) {
  auto planned = test::plan_text(kHead + R"(<gesture id="g" lexeme="BEAT" start="0.5">
      <description priority="1" type="application/bml+xml"><head lexeme="NOD" repetition="3"/></description>
    </gesture></bml>)");
  const auto& block = planned.blocks.at(0);
  ASSERT_EQ(block.behaviours.size(), 1u);
  EXPECT_EQ(block.behaviours[0].type(), BehaviourType::Head);
  EXPECT_NEAR(block.behaviours[0].start(), 0.5, 1e-9);
  // A nod of 0.6 s plus 75 % for each of two extra repetitions (thesis 3.2.2).
  EXPECT_NEAR(block.behaviours[0].end() - block.behaviours[0].start(), 0.6 * (1 + 2 * 0.75), 1e-6);
}

}  // namespace
}  // namespace dubravka::realizer
