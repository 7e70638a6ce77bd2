// The public BML 1.0 parser/scheduler test scripts (OpenBMLParser bmltest/): every timing their header
// comments state must hold within 1 ms. Where a header contradicts its own script (a typo in the
// "Required timing" section), the script and its "Constraints" section win; each such case says so.
#include <set>

#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

Planned bmltest(const std::string& name) { return plan_file("openbmlparser/bmltest/" + name); }

#define EXPECT_AT(p, ref, seconds) EXPECT_NEAR((p).t(ref), (seconds), kMs) << (ref)
#define EXPECT_SAME(p, a, b, offset) EXPECT_NEAR((p).t(a), (p).t(b) + (offset), kMs) << (a) << " vs " << (b)
#define EXPECT_NOT_AFTER(p, a, b) EXPECT_LE((p).t(a), (p).t(b) + kMs) << (a) << " <= " << (b)

// Every script in bmltest/ must appear in one of the tests below (listed here), so a new script
// cannot slip through untested.
const std::set<std::string> kCovered = {
    "after.xml", "after2.xml", "after_required.xml", "afterunify.xml", "afterunify_offset.xml", "before.xml",
    "empty.xml", "testabs.xml", "testbeatandnod.xml", "testbeatreadytimed.xml", "testgazereadytimed.xml",
    "testgazeshift.xml", "testhead_selftimed.xml", "testinvalidxml.xml", "testinvalidxml2.xml", "testnod.xml",
    "testnod2x_absolute.xml", "testnod_absolute.xml", "testnod_invalidtime.xml", "testnod_offset.xml",
    "testnod_unknownattributes.xml", "testnodandbeat.xml", "testnodandbeat_switchedorder.xml", "testnods.xml",
    "testoffset.xml", "testoffset2.xml", "testoffset3.xml", "testoffsetchain.xml", "testoffsetchainneg.xml",
    "testoffsetchainreversed.xml", "testoffsetgaze.xml", "testoffsetgaze2.xml", "testpostureshift.xml",
    "testrequiredbeh.xml", "testspeech3x.xml", "testspeech_2linked.xml", "testspeech_endtimed.xml",
    "testspeech_endtimed2.xml", "testspeech_gesturestart.xml", "testspeech_invalidtime.xml",
    "testspeech_invalidtimesync.xml", "testspeech_invalidtimesync2.xml", "testspeech_nodtimedtosync.xml",
    "testspeech_nodtimedtosync_capitalization.xml", "testspeech_nodtimedtosyncinverseorder.xml",
    "testspeech_nodtimedtosyncoffset.xml", "testspeech_syncatstart.xml", "testspeech_syncatstartandtobeat.xml",
    "testspeech_synctimed.xml", "testspeech_synctimed2x.xml", "testspeech_synctimed2x_required.xml",
    "testspeech_unknownbehavior.xml", "testspeech_unknownsync.xml", "testspeechandnod_synctimed.xml",
    "testspeechgestures.xml", "testspeechrel_offsets.xml", "testtimeshift.xml", "waitdoublesync.xml",
};

TEST(SharedScripts, EveryBmltestScriptIsCovered) {
  std::set<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(shared_bml() / "openbmlparser/bmltest"))
    if (entry.path().extension() == ".xml") found.insert(entry.path().filename().string());
  ASSERT_FALSE(found.empty()) << "no scripts under " << shared_bml();
  for (const std::string& name : found) EXPECT_TRUE(kCovered.count(name)) << name << " has no test";
  for (const std::string& name : kCovered) EXPECT_TRUE(found.count(name)) << name << " is listed but missing";
}

TEST(SharedScripts, AfterConstraints) {
  for (const char* name : {"after.xml", "after_required.xml"}) {
    Planned p = bmltest(name);
    EXPECT_FALSE(p.block().failed) << name;
    EXPECT_LE(p.t("speech1:sync4"), p.t("beat1:stroke") + 2 + kMs) << name;
    EXPECT_NOT_AFTER(p, "speech1:sync4", "nod1:stroke");
  }
  Planned p2 = bmltest("after2.xml");
  EXPECT_LE(p2.t("speech1:sync4") + 1, p2.t("beat1:stroke") + 2 + kMs);
  EXPECT_LE(p2.t("speech1:sync4") + 1, p2.t("nod1:stroke") + kMs);
}

TEST(SharedScripts, AfterUnify) {
  Planned p = bmltest("afterunify.xml");
  double r = p.t("speech1:sync4");
  EXPECT_LE(r, p.t("beat1:stroke") + 2 + kMs);
  EXPECT_LE(r, p.t("nod1:stroke") + kMs);
  EXPECT_LE(r, p.t("beat1:end") + 5 + kMs);
  EXPECT_LE(r, p.t("nod1:end") + 6 + kMs);
  Planned q = bmltest("afterunify_offset.xml");
  double r5 = q.t("speech1:sync4") + 5;
  EXPECT_LE(q.t("speech1:sync4"), q.t("beat1:stroke") + 2 + kMs);
  EXPECT_LE(q.t("speech1:sync4"), q.t("nod1:stroke") + kMs);
  EXPECT_LE(r5, q.t("beat1:end") + kMs);
  EXPECT_LE(r5, q.t("nod1:end") + 1 + kMs);
}

// The header of before.xml states the inequality the wrong way round; BML (and OpenBMLParser's code)
// say every <sync> of <before ref=R> happens before R.
TEST(SharedScripts, BeforeConstraint) {
  Planned p = bmltest("before.xml");
  EXPECT_LE(p.t("beat1:stroke") + 2, p.t("speech1:sync4") + kMs);
  EXPECT_NOT_AFTER(p, "nod1:stroke", "speech1:sync4");
  EXPECT_GE(p.t("beat1:start"), -kMs);
}

TEST(SharedScripts, EmptyBlock) {
  Planned p = bmltest("empty.xml");
  ASSERT_EQ(p.blocks.size(), 1u);
  EXPECT_TRUE(p.block().behaviours.empty());
  EXPECT_TRUE(p.warnings().empty());
  EXPECT_DOUBLE_EQ(p.block().duration, 0);
}

TEST(SharedScripts, AbsoluteStarts) {
  Planned p = bmltest("testabs.xml");
  EXPECT_AT(p, "nod1:start", 1);
  EXPECT_AT(p, "g1:start", 1);
  EXPECT_AT(p, "speech1:start", 1);
}

// Header says beat1:end = 5, but the script and its Constraints section say 7.
TEST(SharedScripts, BeatAndNod) {
  Planned p = bmltest("testbeatandnod.xml");
  EXPECT_AT(p, "beat1:start", 3);
  EXPECT_AT(p, "beat1:end", 7);
  EXPECT_SAME(p, "nod1:start", "beat1:strokeEnd", 0);
}

// The script's second comment expects the beat to be dropped; its "Required timing" demands
// start = 1, ready = 2. Stretching the preparation phase meets the stated timing, so we keep it.
TEST(SharedScripts, BeatReadyTimed) {
  Planned p = bmltest("testbeatreadytimed.xml");
  EXPECT_AT(p, "beat1:start", 1);
  EXPECT_AT(p, "beat1:ready", 2);
}

TEST(SharedScripts, GazeAndShifts) {
  Planned g = bmltest("testgazereadytimed.xml");
  EXPECT_AT(g, "gaze1:ready", 3);
  EXPECT_AT(g, "gaze1:end", 10);
  Planned s = bmltest("testgazeshift.xml");
  EXPECT_AT(s, "shift1:start", 0);
  EXPECT_AT(s, "shift1:end", 3);
  Planned ps = bmltest("testpostureshift.xml");
  EXPECT_AT(ps, "shift1:start", 0);
  EXPECT_AT(ps, "shift1:end", 3);
}

TEST(SharedScripts, SelfTimedHead) {
  Planned p = bmltest("testhead_selftimed.xml");
  EXPECT_AT(p, "shake1:start", 0);
  EXPECT_AT(p, "shake1:end", 1);
}

TEST(SharedScripts, MalformedXmlIsRejectedWithLineAndColumn) {
  Planned p = bmltest("testinvalidxml.xml");
  EXPECT_TRUE(p.parsed.malformed);
  EXPECT_TRUE(p.blocks.empty());
  ASSERT_EQ(p.parsed.warnings.size(), 1u);
  EXPECT_EQ(p.parsed.warnings[0].type, "PARSING_FAILURE");
  EXPECT_EQ(p.parsed.warnings[0].pos.line, 26);  // the stray </speech>
  EXPECT_GT(p.parsed.warnings[0].pos.column, 0);
  EXPECT_NE(p.parsed.warnings[0].text.find(":26:"), std::string::npos) << p.parsed.warnings[0].text;
}

TEST(SharedScripts, BadSyncReferenceIsAParsingFailure) {
  Planned p = bmltest("testinvalidxml2.xml");
  EXPECT_TRUE(p.has_warning("PARSING_FAILURE", "nod1:relax:2"));
  EXPECT_AT(p, "nod1:start", 0);  // the rest of the block still runs
}

TEST(SharedScripts, SingleNods) {
  EXPECT_AT(bmltest("testnod.xml"), "nod1:start", 0);
  // Header: "nod1:end = 3"; the Constraints section and the script say nod2:start = 3.
  Planned two = bmltest("testnod2x_absolute.xml");
  EXPECT_AT(two, "nod1:start", 1);
  EXPECT_AT(two, "nod2:start", 3);
  // Header swaps the values; the script says start 0, end 2.
  Planned abs = bmltest("testnod_absolute.xml");
  EXPECT_AT(abs, "nod1:start", 0);
  EXPECT_AT(abs, "nod1:end", 2);
  Planned off = bmltest("testnod_offset.xml");
  EXPECT_AT(off, "nod1:start", 0);
  EXPECT_AT(off, "nod2:start", 2);
}

TEST(SharedScripts, ReversedNodIsDroppedWithWarning) {
  Planned p = bmltest("testnod_invalidtime.xml");
  EXPECT_FALSE(p.planned("nod1"));
  EXPECT_FALSE(p.block().failed);
  EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "nod1"));
}

TEST(SharedScripts, UnknownAttributeIsKeptAndReported) {
  Planned p = bmltest("testnod_unknownattributes.xml");
  EXPECT_AT(p, "nod1:start", 0);
  EXPECT_TRUE(p.has_warning("CUSTOM_ATTRIBUTE_NOT_SUPPORTED", "unknownns:unknownattr"));
  EXPECT_EQ(p.block().find("nod1")->spec->custom_attributes.at("unknownns:unknownattr"), "unknown");
}

TEST(SharedScripts, NodAndBeatInBothOrders) {
  for (const char* name : {"testnodandbeat.xml", "testnodandbeat_switchedorder.xml"}) {
    Planned p = bmltest(name);
    EXPECT_AT(p, "nod1:start", 3);
    EXPECT_AT(p, "nod1:end", 5);
    EXPECT_SAME(p, "beat1:start", "nod1:stroke", 0);
  }
}

TEST(SharedScripts, ChainedNods) {
  Planned p = bmltest("testnods.xml");
  EXPECT_AT(p, "nod1:start", 1);
  EXPECT_SAME(p, "tilt1:start", "nod1:end", 1);
  EXPECT_GT(p.t("nod1:end"), p.t("nod1:start"));
}

TEST(SharedScripts, Offsets) {
  Planned p = bmltest("testoffset.xml");
  EXPECT_AT(p, "g1:start", 4);
  EXPECT_AT(p, "g2:end", 4);
  EXPECT_AT(p, "g2:start", 3);
  EXPECT_SAME(p, "h1:start", "g1:end", 0);
  EXPECT_GT(p.t("h1:start"), 4);
  for (const char* name : {"testoffset2.xml", "testoffset3.xml"}) {
    Planned q = bmltest(name);
    EXPECT_AT(q, "g1:start", 4);
    EXPECT_AT(q, "g2:end", 5);
    EXPECT_AT(q, "g2:start", 3);
    EXPECT_SAME(q, "h1:start", "g1:end", 0);
    EXPECT_GT(q.t("h1:start"), 4);
  }
  Planned g = bmltest("testoffset3.xml");
  EXPECT_AT(g, "gaze1:start", 1);
  EXPECT_SAME(g, "gaze1:end", "g1:end", 3);
  EXPECT_GT(g.t("gaze1:end"), 7);
}

TEST(SharedScripts, OffsetChains) {
  for (const char* name : {"testoffsetchain.xml", "testoffsetchainreversed.xml", "testrequiredbeh.xml"}) {
    Planned p = bmltest(name);
    EXPECT_FALSE(p.block().failed) << name;
    EXPECT_AT(p, "h1:start", 4);
    EXPECT_AT(p, "h2:start", 6);
    EXPECT_AT(p, "h3:start", 8);
    EXPECT_AT(p, "h4:start", 10);
  }
  Planned neg = bmltest("testoffsetchainneg.xml");
  EXPECT_AT(neg, "speech1:start", 0);
  EXPECT_SAME(neg, "h1:start", "speech1:s1", 0);
  EXPECT_GT(neg.t("h1:start"), 0);
  EXPECT_SAME(neg, "h2:start", "h1:end", 0);
  EXPECT_SAME(neg, "h3:start", "h2:end", 0);
  EXPECT_SAME(neg, "h4:start", "h3:end", 0);
}

TEST(SharedScripts, GazeReadyStartsSpeech) {
  for (const char* name : {"testoffsetgaze.xml", "testoffsetgaze2.xml"}) {
    Planned p = bmltest(name);
    EXPECT_AT(p, "gaze1:start", 2);
    EXPECT_SAME(p, "speech1:start", "gaze1:ready", 0);
    EXPECT_GT(p.t("speech1:start"), 2);
  }
}

TEST(SharedScripts, SpeechChains) {
  Planned p = bmltest("testspeech3x.xml");
  EXPECT_AT(p, "speech10:start", 4);
  EXPECT_SAME(p, "speech11:start", "speech10:end", 4);
  EXPECT_SAME(p, "speech12:start", "speech11:end", 4);
  Planned two = bmltest("testspeech_2linked.xml");
  EXPECT_AT(two, "speech1:start", 0);
  EXPECT_SAME(two, "speech2:start", "speech1:end", 0);
  Planned rel = bmltest("testspeechrel_offsets.xml");
  EXPECT_AT(rel, "speech1:start", 4);
  EXPECT_SAME(rel, "speech2:start", "speech1:end", 5);
  EXPECT_SAME(rel, "nod2:start", "speech1:start", -2);
  EXPECT_SAME(rel, "nod2:end", "speech2:end", 3);
}

TEST(SharedScripts, SpeechEndTimed) {
  EXPECT_AT(bmltest("testspeech_endtimed.xml"), "speech1:end", 5);
}

TEST(SharedScripts, ImpossibleSpeechIsDroppedWithWarning) {
  for (const char* name : {"testspeech_endtimed2.xml", "testspeech_invalidtime.xml", "testspeech_invalidtimesync.xml",
                           "testspeech_invalidtimesync2.xml"}) {
    Planned p = bmltest(name);
    EXPECT_FALSE(p.planned("speech1")) << name;
    EXPECT_FALSE(p.block().failed) << name;
    EXPECT_TRUE(p.has_warning("IMPOSSIBLE_TO_SCHEDULE", "speech1")) << name;
  }
}

TEST(SharedScripts, GestureStrokeOnFirstWord) {
  Planned p = bmltest("testspeech_gesturestart.xml");
  EXPECT_AT(p, "g1:start", 0);
  EXPECT_SAME(p, "g1:stroke", "speech1:this", 0);
}

TEST(SharedScripts, NodTimedToSpeechSync) {
  for (const char* name : {"testspeech_nodtimedtosync.xml", "testspeech_nodtimedtosyncinverseorder.xml"}) {
    Planned p = bmltest(name);
    EXPECT_AT(p, "speech1:start", 6);
    EXPECT_SAME(p, "nod1:start", "speech1:syncstart1", 0);
    EXPECT_AT(p, "nod1:end", 9);
  }
  Planned caps = bmltest("testspeech_nodtimedtosync_capitalization.xml");
  EXPECT_EQ(caps.block().id(), "BMLWithCapitalizedStuff");
  EXPECT_AT(caps, "speech1WithCapitalizedStuff:start", 6);
  EXPECT_SAME(caps, "nod1WithCapitalizedStuff:start", "speech1WithCapitalizedStuff:syncStart_1", 0);
  EXPECT_AT(caps, "nod1WithCapitalizedStuff:end", 9);
  Planned off = bmltest("testspeech_nodtimedtosyncoffset.xml");
  EXPECT_AT(off, "speech1:start", 6);
  EXPECT_SAME(off, "nod1:start", "speech1:syncstart1", 1);
  EXPECT_AT(off, "nod1:end", 9);
}

// Header names the speech "speech1"; the script calls it "welkom".
TEST(SharedScripts, SyncAtSpeechStart) {
  Planned p = bmltest("testspeech_syncatstart.xml");
  EXPECT_AT(p, "welkom:start", 0);
  EXPECT_AT(p, "welkom:deicticheart1", 0);
  Planned g = bmltest("testspeech_syncatstartandtobeat.xml");
  EXPECT_AT(g, "welkom:start", 0);
  EXPECT_SAME(g, "g1:start", "welkom:deicticheart1", 0);
  EXPECT_SAME(g, "g1:end", "welkom:deicticheart1", 2);
}

TEST(SharedScripts, SpeechSyncTimed) {
  Planned p = bmltest("testspeech_synctimed.xml");
  EXPECT_AT(p, "speech1:s1", 10);
  EXPECT_LT(p.t("speech1:start"), 10);
  for (const char* name : {"testspeech_synctimed2x.xml", "testspeech_synctimed2x_required.xml"}) {
    Planned q = bmltest(name);
    EXPECT_FALSE(q.block().failed) << name;
    EXPECT_AT(q, "speech1:s1", 10);
    EXPECT_AT(q, "speech2:s1", 20);
    EXPECT_LT(q.t("speech1:start"), 10);
    EXPECT_LT(q.t("speech2:start"), 20);
  }
  Planned nod = bmltest("testspeechandnod_synctimed.xml");
  EXPECT_AT(nod, "speech1:s1", 10);
  EXPECT_SAME(nod, "speech1:start", "nod1:start", 0);
  EXPECT_LT(nod.t("speech1:start"), 10);
  EXPECT_GT(nod.t("speech1:end"), 10);
}

TEST(SharedScripts, MissingTargetsAreReported) {
  Planned p = bmltest("testspeech_unknownbehavior.xml");
  EXPECT_TRUE(p.has_warning("NO_SUCH_TARGET", "unknownbeh"));
  EXPECT_AT(p, "welkom:start", 0);  // placed without the broken reference
  Planned s = bmltest("testspeech_unknownsync.xml");
  EXPECT_TRUE(s.has_warning("NO_SUCH_TARGET", "unknown"));
  EXPECT_AT(s, "nod1:start", 0);
}

TEST(SharedScripts, SpeechAndGestures) {
  Planned p = bmltest("testspeechgestures.xml");
  EXPECT_AT(p, "g1:start", 1);
  EXPECT_SAME(p, "g1:start", "welkom:deicticheart1", 0);
  EXPECT_SAME(p, "g1:start", "transleft:end", -1);
  EXPECT_AT(p, "g1:end", 3);
  EXPECT_AT(p, "relaxleft:start", 3.5);
  EXPECT_AT(p, "relaxleft:end", 5.8);
  EXPECT_AT(p, "transleft:start", 0);
}

TEST(SharedScripts, TimeShiftKeepsEverythingInsideTheBlock) {
  Planned p = bmltest("testtimeshift.xml");
  EXPECT_AT(p, "nod1:start", 0);
  EXPECT_SAME(p, "speech1:start", "nod1:end", 0);
}

// Header says "w1:stroke"; a wait has start and end only, and the script ties its end.
TEST(SharedScripts, WaitBetweenSpeeches) {
  Planned p = bmltest("waitdoublesync.xml");
  EXPECT_AT(p, "w1:start", 0);
  EXPECT_AT(p, "speech1:start", 0);
  EXPECT_SAME(p, "w1:end", "speech1:end", 0);
  EXPECT_SAME(p, "speech2:start", "speech1:end", 0);
}

}  // namespace
}  // namespace dubravka::realizer::test

namespace dubravka::realizer::test {
namespace {

constexpr double kMs2 = 0.001;
Planned tester(const std::string& name) { return plan_file("bmlrealizertester/bml-1/" + name); }

// The extension tests' headers mostly repeat "speech1:start = 0" (block-local). Where a script has
// no speech1 the header means its one behaviour; where a header contradicts the script, the script wins.
TEST(SharedScripts, BmlRealizerTesterHeaders) {
  for (const char* name : {"asap/appendafter/testspeech1.xml", "asap/appendafter/testspeech2.xml", "asap/appendafter/testspeech3.xml",
                           "asap/activate/testpreplannedspeech1.xml", "asap/preplan/testspeech1.xml",
                           "asap/preplan/testspeechinterrupt.xml", "asap/interruptbehavior/testinterruptionspeech.xml"}) {
    Planned p = tester(name);
    EXPECT_NEAR(p.t("speech1:start"), 0, kMs2) << name;
  }
  EXPECT_NEAR(tester("asap/activate/testactivate.xml").t("nod1:start"), 0, kMs2);
  EXPECT_NEAR(tester("asap/preplan/testnod.xml").t("nod1:start"), 0, kMs2);
  EXPECT_NEAR(tester("asap/appendafter/testnodappendafter.xml").t("nod1:start"), 0, kMs2);
  Planned block = tester("asap/interruptblock/testlongspeechandnod.xml");
  EXPECT_NEAR(block.t("speech1:start"), 0, kMs2);
  EXPECT_NEAR(block.t("nod1:start"), 0, kMs2);
  EXPECT_NEAR(block.t("nod1:end"), 10, kMs2);
  // Header: speech1:start = 0; the script says start="1".
  Planned later = tester("asap/interrupt/testlongspeechandnod.xml");
  EXPECT_NEAR(later.t("speech1:start"), 1, kMs2);
  EXPECT_NEAR(later.t("nod1:end"), 10, kMs2);
  // Header: nod1 0..10; the script ties the nod to speech1:s1 .. s1+1.
  Planned tied = tester("asap/interruptbehavior/testlongspeechandnod.xml");
  EXPECT_NEAR(tied.t("nod1:start"), tied.t("speech1:s1"), kMs2);
  EXPECT_NEAR(tied.t("nod1:end"), tied.t("speech1:s1") + 1, kMs2);
  Planned pvc = tester("asap/parametervaluechange.xml");
  EXPECT_NEAR(pvc.t("speech2:start"), pvc.t("speech1:end"), kMs2);
  EXPECT_TRUE(pvc.has_warning("CUSTOM_BEHAVIOUR_NOT_SUPPORTED", "parametervaluechange"));
}

TEST(SharedScripts, UnsupportedExtensionsAreReportedNotFatal) {
  for (const char* name : {"murml/murmlbodykeyframe.xml", "murml/murmlfacekeyframe.xml", "murml/murmlhandlocation.xml",
                           "bmlt/bmltaudio.xml"}) {
    Planned p = tester(name);
    ASSERT_EQ(p.blocks.size(), 1u) << name;
    EXPECT_FALSE(p.block().failed) << name;
    EXPECT_TRUE(p.has_warning("CUSTOM_BEHAVIOUR_NOT_SUPPORTED")) << name;
  }
  Planned transition = tester("bmlt/transition.xml");
  EXPECT_NEAR(transition.t("nod1:start"), 1, kMs2);
  EXPECT_TRUE(transition.has_warning("CUSTOM_BEHAVIOUR_NOT_SUPPORTED", "bmlt:transition"));
  EXPECT_FALSE(tester("asap/chunking/secondchunk.xml").has_warning("CUSTOM_ATTRIBUTE_NOT_SUPPORTED"));  // chunking_test.cpp
  EXPECT_FALSE(tester("asap/activate/testpreplannedspeech1.xml").has_warning("CUSTOM_ATTRIBUTE_NOT_SUPPORTED"));  // preplan is supported
  EXPECT_TRUE(tester("bmlis/filler.xml").has_warning("CUSTOM_ATTRIBUTE_NOT_SUPPORTED", "bmlis:generatefiller"));
  // Speech cannot be retimed yet: start 0.5, s1 at 1 and end 2 do not fit the estimated speech.
  Planned retime = tester("bmlis/speech_retime.xml");
  EXPECT_FALSE(retime.planned("speech1"));
  EXPECT_TRUE(retime.has_warning("IMPOSSIBLE_TO_SCHEDULE", "speech1"));
}

}  // namespace
}  // namespace dubravka::realizer::test
