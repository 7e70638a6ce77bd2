#include <gtest/gtest.h>

#include <numeric>

#include "dubravka/realizer/speech/lipsync.hpp"

namespace dubravka::realizer::speech {
namespace {

TEST(Visemes, EspeakAndArpabet) {
  EXPECT_EQ(viseme_of_espeak("p").first, kPP);
  EXPECT_EQ(viseme_of_espeak("m").first, kPP);
  EXPECT_EQ(viseme_of_espeak("tS").first, kCH);
  EXPECT_EQ(viseme_of_espeak("t").first, kDD);
  EXPECT_EQ(viseme_of_espeak("_:").first, kSil);
  VisemePair ai = viseme_of_espeak("aI");
  EXPECT_EQ(ai.first, kaa);
  EXPECT_EQ(ai.second, kI);
  EXPECT_EQ(viseme_of_espeak("u:").first, kU);
  EXPECT_EQ(viseme_of_arpabet("B").first, kPP);
  EXPECT_EQ(viseme_of_arpabet("AY").second, kI);
  EXPECT_EQ(viseme_of_arpabet("SIL").first, kSil);
}

TEST(LipSync, BilabialsCloseTheLipsAndTheJaw) {
  Synthesis s = Tts::instance().say("Bob bought a map, maybe.");
  LipSync lips = LipSync::from_synthesis(s);
  int checked = 0;
  for (const SynthPhoneme& p : s.phonemes) {
    if (viseme_of_espeak(p.name).first != kPP) continue;
    MouthFrame f = lips.at(0.5 * (p.start + p.end));
    EXPECT_FLOAT_EQ(f.visemes[kPP], 1.0f) << p.name << " at " << p.start;
    EXPECT_FLOAT_EQ(f.jaw, 0.0f);
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(LipSync, VisemesMatchThePhonemes) {
  Synthesis s = Tts::instance().say("Welcome to the old town of Dubrovnik, with its beautiful walls.");
  LipSync lips = LipSync::from_synthesis(s);
  int total = 0, matched = 0;
  float loud = 0;
  for (const SynthPhoneme& p : s.phonemes) {
    VisemePair v = viseme_of_espeak(p.name);
    if (v.first == kSil || p.end - p.start < 0.06) continue;
    double t = v.second >= 0 ? p.start + 0.25 * (p.end - p.start) : 0.5 * (p.start + p.end);
    MouthFrame f = lips.at(t);
    float sum = std::accumulate(f.visemes.begin(), f.visemes.end(), 0.0f);
    EXPECT_NEAR(sum, 1.0f, 1e-4);
    ++total;
    matched += f.dominant() == v.first;
    loud = std::max(loud, f.jaw);
  }
  ASSERT_GT(total, 10);
  EXPECT_GE(matched, total * 9 / 10);
  EXPECT_GT(loud, 0.5f);
  MouthFrame after = lips.at(s.duration() + 1);
  EXPECT_FLOAT_EQ(after.visemes[kSil], 1.0f);
}

TEST(LipSync, NeighboursBlendAndShortPhonemesDoNotFlap) {
  std::vector<TimedPhone> phones = {{"AA", 0.0, 0.2}, {"T", 0.2, 0.21}, {"AA", 0.21, 0.4}, {"UW", 0.4, 0.6}};
  LipSync lips = LipSync::from_phones(phones, {}, 16000);
  MouthFrame mid_t = lips.at(0.205);
  EXPECT_LE(mid_t.visemes[kDD], 0.3f);  // a 10 ms /t/ barely moves the lips
  EXPECT_GT(mid_t.visemes[kaa], 0.5f);  // the vowels around it hold the mouth open
  MouthFrame edge = lips.at(0.4);       // the boundary of AA and UW: both shapes present
  EXPECT_GT(edge.visemes[kaa], 0.2f);
  EXPECT_GT(edge.visemes[kU], 0.2f);
  EXPECT_EQ(lips.at(0.5).dominant(), kU);
  EXPECT_FLOAT_EQ(lips.at(0.5).weight("viseme_U"), lips.at(0.5).visemes[kU]);
}

}  // namespace
}  // namespace dubravka::realizer::speech
