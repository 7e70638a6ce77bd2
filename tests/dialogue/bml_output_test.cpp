// The BML blocks: composition from the priority, gaze at the addressee, rule gestures, author BML.
#include "test_support.hpp"

namespace dubravka::dialogue::testing {
namespace {

bool has(const std::string& xml, const std::string& part) { return xml.find(part) != std::string::npos; }

const std::string kScript = aiml(R"(
  <category><d:event on="arrive"/><template>Welcome to Dubrovnik!</template></category>
  <category><pattern>IS IT OLD</pattern><template>Yes, the walls were finished in the 15th century by Juraj Dalmatinac.</template></category>
  <category><pattern>TELL BOTH</pattern><template d:to="both">First sentence. Second one. Third one.</template></category>
  <category><pattern>POINT</pattern><template d:priority="merge">Look there.<d:bml><pointing id="point1" target="city.walls" start="speech1:start"/><gaze id="g" target="city.walls"/></d:bml></template></category>
  <category><pattern>NOD</pattern><template d:priority="merge"><d:bml><head id="nod1" lexeme="NOD"/></d:bml></template></category>)");

TEST(BmlOutput, GreetingWavesAndLooksAtTheNewcomer) {
  Harness h(kScript);
  auto outs = h.send(EventKind::Arrive, "right");
  ASSERT_EQ(outs.size(), 1u);
  auto& xml = outs[0].bml.xml;
  EXPECT_TRUE(has(xml, R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="bml1" characterId="dubravka" composition="APPEND">)")) << xml;
  EXPECT_TRUE(has(xml, R"(<speech id="speech1"><text>Welcome to <sync id="w2"/>Dubrovnik!</text></speech>)")) << xml;
  EXPECT_TRUE(has(xml, R"(<gazeShift id="gaze1" target="user.right" influence="HEAD" start="speech1:start"/>)")) << xml;
  EXPECT_TRUE(has(xml, R"(lexeme="WAVE")")) << xml;
  EXPECT_TRUE(has(xml, R"(<gesture id="beat1" lexeme="BEAT" start="speech1:w2"/>)")) << xml;
  EXPECT_FALSE(has(xml, "NOD")) << xml;
}

TEST(BmlOutput, AffirmationNodsAndStressedWordsGetBeats) {
  Harness h(kScript);
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Finished);
  auto outs = h.send(EventKind::Speech, "left", "is it old");
  auto& xml = outs.at(0).bml.xml;
  EXPECT_TRUE(has(xml, R"(<head id="nod1" lexeme="NOD" start="speech1:start"/>)")) << xml;
  // "15th", "Juraj", "Dalmatinac." are stressed; at most three beats per utterance.
  EXPECT_TRUE(has(xml, R"(start="speech1:w7")")) << xml;
  EXPECT_TRUE(has(xml, R"(id="beat3")")) << xml;
  EXPECT_FALSE(has(xml, R"(id="beat4")")) << xml;
  EXPECT_TRUE(has(xml, R"(target="user.left")")) << xml;
}

TEST(BmlOutput, SpeakingToBothAlternatesGazeBySentence) {
  Harness h(kScript);
  auto xml = h.send(EventKind::Speech, "left", "tell both").at(0).bml.xml;
  EXPECT_TRUE(has(xml, R"(<gazeShift id="gaze1" target="user.left" influence="HEAD" start="speech1:start"/>)")) << xml;
  EXPECT_TRUE(has(xml, R"(<gazeShift id="gaze2" target="user.right" influence="HEAD" start="speech1:w2"/>)")) << xml;
  EXPECT_TRUE(has(xml, R"(<gazeShift id="gaze3" target="user.left" influence="HEAD" start="speech1:w4"/>)")) << xml;
}

TEST(BmlOutput, AuthorBmlReplacesTheRules) {
  Harness h(kScript);
  auto outs = h.send(EventKind::Speech, "left", "point");
  auto& xml = outs.at(0).bml.xml;
  EXPECT_EQ(outs[0].bml.priority, BmlPriority::Merge);
  EXPECT_TRUE(has(xml, R"(composition="MERGE")")) << xml;
  EXPECT_TRUE(has(xml, R"(<pointing id="point1" target="city.walls" start="speech1:start"/>)")) << xml;
  EXPECT_FALSE(has(xml, "user.left")) << "the author's gaze replaces the rule's: " << xml;
}

// {speaker}, {addressee} and {sentenceN} in the author's BML; a template reached by srai brings its BML.
TEST(BmlOutput, AuthorMarksNameWhoSpokeWhoIsAddressedAndWhereASentenceStarts) {
  Harness h(aiml(R"(
  <category><pattern>YES</pattern><template d:to="other">Lovely! And you, my friend? Say it.<d:bml><gazeShift id="g1" target="{speaker}" start="{sentence1}"/><gazeShift id="g2" target="{addressee}" start="{sentence2}"/><head id="h" lexeme="NOD" start="{sentence9}"/><gaze id="g3" target="{sentencex}"/></d:bml></template></category>
  <category><pattern>YES *</pattern><template><srai>YES</srai></template></category>)"));
  h.send(EventKind::Arrive, "left");
  h.send(EventKind::Arrive, "right");
  for (const char* said : {"yes", "yes indeed"}) {
    const auto outs = h.send(EventKind::Speech, "left", said);
    ASSERT_EQ(outs.size(), 1u) << said;
    const auto& xml = outs[0].bml.xml;
    EXPECT_EQ(outs[0].utterance.addressee, "right");
    EXPECT_TRUE(has(xml, R"(<gazeShift id="g1" target="user.left" start="speech1:start"/>)")) << said << ": " << xml;
    EXPECT_TRUE(has(xml, R"(<gazeShift id="g2" target="user.right" start="speech1:w1"/>)")) << said << ": " << xml;
    EXPECT_TRUE(has(xml, R"(<head id="h" lexeme="NOD" start="speech1:w5"/>)")) << "past the last sentence: its start: " << xml;
    EXPECT_TRUE(has(xml, R"(target="{sentencex}")")) << "not a mark: left as written: " << xml;
  }
}

TEST(BmlOutput, NonverbalOnlyBlockHasNoSpeech) {
  Harness h(kScript);
  auto outs = h.send(EventKind::Speech, "left", "nod");
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0].utterance.text, "");
  EXPECT_FALSE(has(outs[0].bml.xml, "<speech")) << outs[0].bml.xml;
  EXPECT_TRUE(has(outs[0].bml.xml, R"(<head id="nod1" lexeme="NOD"/>)")) << outs[0].bml.xml;
}

TEST(BmlOutput, InterruptReplacesWhatIsBeingSaid) {
  Harness h(kScript);
  h.send(EventKind::Arrive, "left");
  auto outs = h.send(EventKind::Speech, "left", "is it old");
  EXPECT_TRUE(has(outs.at(0).bml.xml, R"(composition="REPLACE")")) << outs[0].bml.xml;
}

TEST(BmlOutput, TextIsEscaped) {
  Harness h(aiml(R"(<category><pattern>X</pattern><template>Fish &amp; chips &lt;here&gt;</template></category>)"));
  auto xml = h.send(EventKind::Speech, "left", "x").at(0).bml.xml;
  EXPECT_TRUE(has(xml, "Fish &amp; chips &lt;here&gt;")) << xml;
}

}  // namespace
}  // namespace dubravka::dialogue::testing
