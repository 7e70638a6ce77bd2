// The AU manager on dubravka.glb: intensity, attack/sustain/decay, repeated AUs, expressions, lip sync.
#include "motion_test_support.hpp"

namespace dubravka::realizer::motion::test {
namespace {

float morph(const Rig& r, const StandardPose& pose, const std::string& name) {
  CharacterPose out;
  r.to_character_pose(pose, 0, out);
  for (const MorphWeight& m : out.morphs)
    if (m.target == name) return m.weight;
  return 0;
}

TEST(Face, Au12AtIntensityCRaisesTheSmileMorphsAndDecaysOnSchedule) {
  Harness h("dubravka");
  h.submit(bml("<face id=\"f1\" type=\"facs\" au=\"12\" intensity=\"C\" start=\"0.5\"/>"));
  std::vector<Frame> frames = h.run(3.5, 0.01);
  double start = sync_time(frames, "f1", "start"), peak = sync_time(frames, "f1", "attackPeak");
  double relax = sync_time(frames, "f1", "relax"), end = sync_time(frames, "f1", "end");
  EXPECT_NEAR(start, 0.5, 1e-9);
  EXPECT_NEAR(peak - start, 0.4, 1e-6);    // RealActor defaults 400 / 1200 / 350 ms
  EXPECT_NEAR(relax - peak, 1.2, 1e-6);
  EXPECT_NEAR(end - relax, 0.35, 1e-6);
  const Rig& r = h.rig_ref();
  for (const std::string m : {"h_expressions.RsmileClose_h", "h_expressions.LsmileClose_h"}) {
    float full = 0.6f * r.channel_morph_weight(au_channel(12), m);  // C = 0.6
    ASSERT_GT(full, 0.1f);
    for (const Frame& f : frames) {
      float w = morph(r, f.pose, m);
      if (f.t < start || f.t >= end) {
        EXPECT_NEAR(w, 0, 1e-4) << f.t;
      } else if (f.t >= peak && f.t < relax) {
        EXPECT_NEAR(w, full, 1e-3) << f.t;
      } else if (f.t > relax && f.t < end) {
        EXPECT_NEAR(w, full * (1 - (f.t - relax) / (end - relax)), 0.02) << f.t;
      } else if (f.t > start + 0.02 && f.t < peak) {
        EXPECT_GT(w, 0);
        EXPECT_LT(w, full + 1e-4);
      }
    }
  }
}

TEST(Face, ARepeatedAuRisesAgainWithoutFallingToNeutral) {
  Harness h("dubravka");
  h.submit(bml("<face id=\"a\" type=\"facs\" au=\"1\" amount=\"0.8\" au_duration=\"300;300;800\"/>"
               "<face id=\"b\" type=\"facs\" au=\"1\" amount=\"0.8\" au_duration=\"300;300;300\" start=\"0.8\"/>"));
  std::vector<Frame> frames = h.run(2.2, 0.01);
  float lowest_between = 1, peak_second = 0, previous = -1, biggest_step = 0;
  for (const Frame& f : frames) {
    float v = f.pose.channels[au_channel(1)];
    if (f.t > 0.6 && f.t < 1.1) lowest_between = std::min(lowest_between, v);
    if (f.t > 1.1 && f.t < 1.4) peak_second = std::max(peak_second, v);
    if (previous >= 0) biggest_step = std::max(biggest_step, std::abs(v - previous));
    previous = v;
  }
  EXPECT_GT(lowest_between, 0.4f);   // the first was decaying, the second took over from there
  EXPECT_NEAR(peak_second, 0.8f, 1e-3);
  EXPECT_LT(biggest_step, 0.06f);    // no pops at 100 Hz
}

TEST(Face, EmotionsUseTable3AndTheImprovedPrototypes) {
  auto has = [](const std::vector<std::pair<int, float>>& aus, int au) {
    for (auto& [a, w] : aus)
      if (a == au) return true;
    return false;
  };
  auto joy = expression_aus("joy");
  EXPECT_TRUE(has(joy, 6) && has(joy, 12));
  auto surprise = expression_aus("surprised");
  EXPECT_TRUE(has(surprise, 1) && has(surprise, 2) && has(surprise, 5) && has(surprise, 26));
  auto anger = expression_aus("ANGER");
  EXPECT_TRUE(has(anger, 4) && has(anger, 7) && has(anger, 23));
  EXPECT_FALSE(has(anger, 27));  // the thesis's open mouth read as sadness or fear
  auto fear = expression_aus("fear");
  EXPECT_TRUE(has(fear, 20) && has(fear, 4) && has(fear, 5));  // what tells it from surprise
  auto disgust = expression_aus("disgust");
  EXPECT_TRUE(has(disgust, 9) && has(disgust, 10));
  EXPECT_TRUE(expression_aus("no such face").empty());
}

TEST(Face, RealActorExpressionDrivesItsAus) {
  Harness h("dubravka");
  h.submit("<act><bml id=\"bml1\"><ra:face xmlns:ra=\"extern\" id=\"ex\" category=\"expression\" type=\"joy\" intensity=\"0.8\"/></bml></act>");
  std::vector<Frame> frames = h.run(1.0, 0.05);
  float smile = 0;
  for (const Frame& f : frames) smile = std::max(smile, f.pose.channels[au_channel(12)]);
  EXPECT_NEAR(smile, 0.8f, 0.01f);
}

TEST(Face, ExternalChannelsSuchAsLipSyncReachTheMorphs) {
  Harness h("dubravka");
  h.engine().set_channel_source([](double t, ChannelSink& sink) {
    if (t >= 0.2) sink.set("viseme_aa", 0.7f);
    sink.set("not_a_channel", 1.0f);
  });
  Frame before = h.step(0.1), after = h.step(0.3);
  EXPECT_NEAR(morph(h.rig_ref(), before.pose, "h_expressions.AE_AA_h"), 0.0f, 1e-4);
  EXPECT_NEAR(morph(h.rig_ref(), after.pose, "h_expressions.AE_AA_h"), 0.7f, 1e-4);
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
