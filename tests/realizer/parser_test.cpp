#include "dubravka/realizer/bml_parser.hpp"

#include <gtest/gtest.h>

#include "dubravka/realizer/behaviour_model.hpp"

namespace dubravka::realizer {
namespace {

const std::string kNs = R"(xmlns="http://www.bml-initiative.org/bml/bml-1.0")";

bool has(const std::vector<Warning>& ws, std::string_view type, std::string_view part) {
  for (const Warning& w : ws)
    if (w.type == type && w.text.find(part) != std::string::npos) return true;
  return false;
}

TEST(Parser, EveryCoreBehaviourAndItsSyncPoints) {
  std::string xml = "<bml " + kNs + R"( xmlns:ext="http://www.bml-initiative.org/bml/coreextensions-1.0" id="b" characterId="ann" composition="append">
    <speech id="s"><text>Hello <sync id="m"/> there</text></speech>
    <gesture id="g" lexeme="BEAT" stroke="s:m"/>
    <pointing id="p" target="door"/>
    <head id="h" lexeme="NOD" repetition="2"/>
    <headDirectionShift id="hd" target="left"/>
    <gaze id="z" target="x" influence="NECK"/>
    <gazeShift id="zs" target="x"/>
    <face id="f" lexeme="SMILE"/>
    <faceLexeme id="fl" lexeme="FROWN"/>
    <faceShift id="fs" lexeme="SMILE"/>
    <ext:faceFacs id="ff" au="12"/>
    <posture id="po"><stance type="STANDING"/><pose part="LEGS" lexeme="LEGS_OPEN"/></posture>
    <postureShift id="ps"><stance type="SITTING"/></postureShift>
    <locomotion id="l" target="3;0;4"/>
    <wait id="w" end="2"/>
  </bml>)";
  ParseResult r = parse_bml(xml);
  ASSERT_EQ(r.blocks.size(), 1u);
  const BlockSpec& b = r.blocks[0];
  EXPECT_TRUE(b.warnings.empty()) << b.warnings[0].text;
  EXPECT_EQ(b.character, "ann");
  EXPECT_EQ(b.composition, "APPEND");
  ASSERT_EQ(b.behaviours.size(), 15u);
  EXPECT_EQ(b.behaviours[0].words, (std::vector<std::string>{"Hello", "there"}));
  ASSERT_EQ(b.behaviours[0].marks.size(), 1u);
  EXPECT_EQ(b.behaviours[0].marks[0].word_index, 1u);
  EXPECT_EQ(b.behaviours[1].syncs, (std::vector<std::pair<std::string, std::string>>{{"stroke", "s:m"}}));
  EXPECT_EQ(b.behaviours[10].type, BehaviourType::FaceFacs);
  EXPECT_EQ(b.behaviours[11].attribute("stance"), "STANDING");
  EXPECT_EQ(b.behaviours[11].attribute("pose:LEGS"), "LEGS_OPEN");
  EXPECT_EQ(b.behaviours[14].syncs[0].first, "end");
  EXPECT_EQ(default_sync_points(BehaviourType::Gesture).size(), 7u);
  EXPECT_EQ(default_sync_points(BehaviourType::FaceLexeme)[1], "attackPeak");
}

TEST(Parser, RequiredConstraintsAndDescriptions) {
  std::string xml = "<bml " + kNs + R"( id="b">
    <required><head id="h" lexeme="NOD"/><constraint><after ref="h:end"><sync ref="g:start"/></after></constraint></required>
    <gesture id="g" lexeme="BEAT"><description priority="1" type="application/x-murml"><x/></description></gesture>
    <constraint id="c"><synchronize><sync ref="h:stroke"/><sync ref="g:stroke"/></synchronize>
      <before ref="g:end"><sync ref="h:end"/></before></constraint>
  </bml>)";
  ParseResult r = parse_bml(xml);
  ASSERT_EQ(r.blocks.size(), 1u);
  const BlockSpec& b = r.blocks[0];
  EXPECT_TRUE(b.behaviours[0].required);
  EXPECT_FALSE(b.behaviours[1].required);
  EXPECT_EQ(b.behaviours[1].descriptions, std::vector<std::string>{"application/x-murml"});
  ASSERT_EQ(b.constraints.size(), 3u);
  EXPECT_EQ(b.constraints[0].kind, ConstraintKind::After);
  EXPECT_TRUE(b.constraints[0].required);
  EXPECT_EQ(b.constraints[1].kind, ConstraintKind::Synchronize);
  EXPECT_EQ(b.constraints[1].id, "c");
  EXPECT_EQ(b.constraints[2].kind, ConstraintKind::Before);
  EXPECT_EQ(b.constraints[2].ref, "g:end");
}

TEST(Parser, BlockWithoutIdIsReportedAndSkipped) {
  ParseResult r = parse_bml("<bml " + kNs + "><head id=\"h\" lexeme=\"NOD\"/></bml>", "x.xml");
  EXPECT_TRUE(r.blocks.empty());
  EXPECT_TRUE(has(r.warnings, "PARSING_FAILURE", "without an id"));
}

TEST(Parser, MalformedXmlGivesLineAndColumn) {
  ParseResult r = parse_bml("<bml id=\"b\">\n  <head id=\"h\" lexeme=\"NOD\">\n</bml>", "bad.xml");
  EXPECT_TRUE(r.malformed);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].pos.line, 3);
  EXPECT_NE(r.warnings[0].text.find("bad.xml:3:"), std::string::npos) << r.warnings[0].text;
}

TEST(Parser, UnknownAndCustomBehavioursAreReportedNotFatal) {
  std::string xml = "<bml " + kNs + R"( xmlns:x="urn:other" id="b" x:flag="1">
    <dance id="d"/>
    <x:juggle id="j"/>
    <head lexeme="NOD"/>
    <head id="h" lexeme="NOD"/>
    <head id="h" lexeme="SHAKE"/>
  </bml>)";
  ParseResult r = parse_bml(xml);
  ASSERT_EQ(r.blocks.size(), 1u);
  const BlockSpec& b = r.blocks[0];
  ASSERT_EQ(b.behaviours.size(), 1u);
  EXPECT_TRUE(has(b.warnings, "BEHAVIOR_TYPE_NOT_SUPPORTED", "<dance>"));
  EXPECT_TRUE(has(b.warnings, "CUSTOM_BEHAVIOUR_NOT_SUPPORTED", "x:juggle"));
  EXPECT_TRUE(has(b.warnings, "PARSING_FAILURE", "without an id"));
  EXPECT_TRUE(has(b.warnings, "PARSING_FAILURE", "second behaviour"));
  EXPECT_TRUE(has(b.warnings, "CUSTOM_ATTRIBUTE_NOT_SUPPORTED", "x:flag"));
}

TEST(Parser, CompositionsIncludingAppendAfter) {
  ParseResult r = parse_bml("<bml " + kNs + " id=\"b\" composition=\"APPEND-AFTER(bml1, Bml2)\"/>");
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks[0].composition, "APPEND-AFTER");
  EXPECT_EQ(r.blocks[0].append_after, (std::vector<std::string>{"bml1", "Bml2"}));
  ParseResult bad = parse_bml("<bml " + kNs + " id=\"b\" composition=\"SOMETIMES\"/>");
  EXPECT_EQ(bad.blocks[0].composition, "MERGE");
  EXPECT_TRUE(has(bad.blocks[0].warnings, "PARSING_FAILURE", "SOMETIMES"));
}

TEST(Parser, WrongRootIsReported) {
  ParseResult r = parse_bml("<html/>");
  EXPECT_TRUE(r.blocks.empty());
  EXPECT_TRUE(has(r.warnings, "PARSING_FAILURE", "root element"));
}

}  // namespace
}  // namespace dubravka::realizer
