#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/speech/speech_engine.hpp"

namespace dubravka::realizer::speech {
namespace {

struct Run {
  double stroke = -1;        // gesture stroke, global seconds
  double word = -1;          // the word it is synchronised with, as spoken
  double speech_start = -1;
};

// A realizer on a virtual clock from time 0 with exact speech timing, as the player tests need.
struct ExactRealizer {
  static RealizerOptions from_zero() {
    RealizerOptions options;
    options.epoch = TimePoint{};
    return options;
  }
  VirtualClock clock{TimePoint{}};
  std::shared_ptr<SpeechCache> cache = std::make_shared<SpeechCache>();
  std::unique_ptr<SpeechTiming> timing = make_speech_timing(TimingMode::Exact, Voice{}, cache);
  Realizer realizer{clock, *timing, from_zero()};

  void run_to_end() {
    while (auto next = realizer.next_event_time()) {
      clock.set(*next);
      realizer.update();
    }
  }
};

// One block: speech with a mark before word `mark`, a beat gesture whose stroke is on the mark.
Run realize(const std::vector<std::string>& words, std::size_t mark, TimingMode mode) {
  std::string text;
  for (std::size_t i = 0; i < words.size(); ++i) text += (i == mark ? "<sync id=\"m\"/>" : "") + words[i] + " ";
  std::string bml = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\"><speech id=\"s1\"><text>" + text +
                    "</text></speech><gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"s1:m\"/></bml>";
  VirtualClock clock{TimePoint{}};
  auto cache = std::make_shared<SpeechCache>();
  Voice voice;
  std::unique_ptr<SpeechTiming> timing = make_speech_timing(mode, voice, cache);
  RealizerOptions options;
  options.epoch = TimePoint{};
  Realizer realizer(clock, *timing, options);
  SpeechPlayer player(realizer, {voice, mode, false}, cache);
  Run r;
  realizer.add_observer([&](const Feedback& f) {
    if (f.kind == "syncPointProgress" && f.id == "bml1:g1:stroke") r.stroke = f.global_time;
  });
  realizer.submit(bml);
  for (int guard = 0; guard < 1000; ++guard) {
    std::optional<TimePoint> next = realizer.next_event_time();
    if (!next) break;
    if (*next > clock.now()) clock.set(*next);
    realizer.update();
  }
  std::vector<SpokenSpeech> spoken = player.spoken();
  if (spoken.size() == 1) {
    r.speech_start = spoken[0].start;
    r.word = spoken[0].start + spoken[0].times.word_starts[mark];
  }
  return r;
}

std::vector<std::vector<std::string>> generated_sentences(std::size_t n) {
  static const std::vector<std::string> subjects = {"The guide", "Our city", "The old harbour", "Every visitor", "The bell tower",
                                                    "A small boat", "The museum", "This fortress", "The cathedral", "My friend"};
  static const std::vector<std::string> verbs = {"shows", "watches", "remembers", "protects", "describes", "opens", "faces", "welcomes"};
  static const std::vector<std::string> objects = {"the walls", "the islands", "the famous gate", "seven churches", "the market square",
                                                   "a quiet street", "the summer festival", "the stone bridge", "the republic's treasury"};
  static const std::vector<std::string> tails = {"every morning.", "near the sea.", "in the evening, with music.", "for many centuries.",
                                                 "when the sun goes down.", "again and again!", "before the tourists arrive?", "on Sundays."};
  std::mt19937 rng(5);
  auto pick = [&](const std::vector<std::string>& v) { return v[rng() % v.size()]; };
  std::vector<std::vector<std::string>> out;
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = pick(subjects) + " " + pick(verbs) + " " + pick(objects) + " " + pick(tails);
    if (rng() % 2) s += " " + pick(subjects) + " " + pick(verbs) + " " + pick(objects) + " " + pick(tails);
    std::vector<std::string> words;
    std::size_t from = 0;
    while (from < s.size()) {
      std::size_t sp = s.find(' ', from);
      words.push_back(s.substr(from, sp == std::string::npos ? std::string::npos : sp - from));
      if (sp == std::string::npos) break;
      from = sp + 1;
    }
    out.push_back(words);
  }
  return out;
}

double share_within(TimingMode mode, double tolerance, std::size_t n) {
  auto sentences = generated_sentences(n);
  std::mt19937 rng(11);
  std::size_t ok = 0;
  for (const auto& words : sentences) {
    std::size_t mark = 1 + rng() % (words.size() - 1);
    Run r = realize(words, mark, mode);
    EXPECT_GE(r.stroke, 0) << timing_mode_name(mode);
    ok += std::fabs(r.stroke - r.word) <= tolerance;
  }
  return static_cast<double>(ok) / static_cast<double>(n);
}

TEST(SpeechTimingModes, StrokesOnTheirWordsIn200GeneratedSentences) {
  double exact = share_within(TimingMode::Exact, 0.040, 200);
  double predicted = share_within(TimingMode::Predicted, 0.040, 200);
  double corrected = share_within(TimingMode::PredictedCorrected, 0.040, 200);
  std::printf("strokes within 40 ms of their word: exact %.1f %%, predicted %.1f %%, predicted+corrected %.1f %%\n", exact * 100,
              predicted * 100, corrected * 100);
  EXPECT_GE(exact, 0.99);
  EXPECT_GE(corrected, 0.99);
  EXPECT_LE(predicted, corrected);
  // The network alone: 85.5 % with the committed weights, 52 % with the ones trained on the old onsets.
  EXPECT_GE(predicted, 0.75);
}

TEST(SpeechTimingModes, PredictedPlansWithoutSynthesizing) {
  auto cache = std::make_shared<SpeechCache>();
  std::vector<std::string> warnings;
  auto timing = make_speech_timing(TimingMode::Predicted, Voice{}, cache, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  SpeechTimes t = timing->time({"Welcome", "to", "Dubrovnik,", "the", "pearl", "of", "the", "Adriatic."}, "");
  ASSERT_EQ(t.word_starts.size(), 8u);
  Synthesis real = Tts::instance().say("Welcome to Dubrovnik, the pearl of the Adriatic.");
  EXPECT_NEAR(t.word_starts[4], real.words[4].start, 0.15);
  EXPECT_NEAR(t.duration, real.duration(), 0.4);
}

TEST(SpeechPlayer, RecordedSpeechUsesTheFileAndItsMarks) {
  std::string wav = std::string(DUBRAVKA_SHARED_SPEECH) + "/librispeech/i_tell_you.wav";
  std::string bml = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\"><speech id=\"s1\"><file ref=\"" + wav +
                    "\"/><text>I tell you it is <sync id=\"p\"/>not poison she cried</text></speech></bml>";
  ExactRealizer rig;
  Realizer& realizer = rig.realizer;
  SpeechPlayer player(realizer, {Voice{}, TimingMode::Exact, true}, rig.cache);
  double mark = -1;
  realizer.add_observer([&](const Feedback& f) {
    if (f.id == "bml1:s1:p") mark = f.global_time;
  });
  realizer.submit(bml);
  rig.run_to_end();
  auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 1u);
  ASSERT_TRUE(spoken[0].recording);
  const AlignedWord& poison_not = spoken[0].recording->alignment.words[5];
  EXPECT_TRUE(poison_not.aligned);
  EXPECT_NEAR(mark, poison_not.start, 0.001);
  EXPECT_NEAR(player.timeline().duration(), spoken[0].recording->audio.duration(), 0.01);
  MouthFrame f = player.mouth(poison_not.start + 0.05);
  EXPECT_LT(f.visemes[kSil], 0.9f);
}

// Her voice went on to the end of a line whose block had been replaced (and under the line that
// replaced it): in the WAV, the kiosk's video and the loudspeaker, with the mouth moving.
TEST(SpeechPlayer, ALineCutOffByAnotherBlockIsSilencedThen) {
  ExactRealizer rig;
  Realizer& realizer = rig.realizer;
  SpeechPlayer player(realizer, {Voice{}, TimingMode::Exact, true}, rig.cache);
  realizer.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\"><speech id=\"s1\"><text>We are standing at "
                  "the Pile Gate, the western entrance to the old town. Around us run the city walls.</text></speech></bml>");
  rig.clock.set(TimePoint{} + std::chrono::seconds(1));
  realizer.update();
  realizer.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml2\" composition=\"REPLACE\"><speech id=\"s1\">"
                  "<text>Yes?</text></speech></bml>");
  rig.run_to_end();
  const auto spoken = player.spoken();
  ASSERT_EQ(spoken.size(), 2u);
  ASSERT_TRUE(spoken[0].cut);
  EXPECT_NEAR(*spoken[0].cut, 1.0, 1e-6);
  EXPECT_GT(spoken[0].duration(), 4.0);
  const double yes_end = spoken[1].start + spoken[1].duration();
  const AudioBuffer timeline = player.timeline();
  double energy = 0;
  std::size_t n = 0;
  for (auto i = static_cast<std::size_t>((yes_end + 0.05) * timeline.sample_rate); i < timeline.samples.size(); ++i, ++n)
    energy += double(timeline.samples[i]) * timeline.samples[i];
  EXPECT_GT(n, std::size_t(timeline.sample_rate));  // the first line would have gone on for seconds
  EXPECT_EQ(energy, 0.0) << "her cut-off line is still heard after the line that replaced it";
  EXPECT_EQ(player.mouth(yes_end + 0.5).visemes[kSil], 1.0f);
}

TEST(SpeechPlayer, UnreadableRecordingIsAWarningNotACrash) {
  std::string bml = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\"><speech id=\"s1\"><file ref=\"/nonexistent/x.wav\"/>"
                    "<text>nothing to hear</text></speech></bml>";
  ExactRealizer rig;
  Realizer& realizer = rig.realizer;
  SpeechPlayer player(realizer, {Voice{}, TimingMode::Exact, true}, rig.cache);
  realizer.submit(bml);
  rig.run_to_end();
  EXPECT_TRUE(player.spoken().empty());
  ASSERT_FALSE(player.warnings().empty());
  EXPECT_NE(player.warnings()[0].find("/nonexistent/x.wav"), std::string::npos) << player.warnings()[0];
  EXPECT_FLOAT_EQ(player.mouth(0.5).visemes[kSil], 1.0f);
}

// A kiosk that speaks for months with a recording gone warns at every line: the player keeps only the
// recent warnings and counts the others.
TEST(SpeechPlayer, KeepsOnlyTheRecentWarnings) {
  ExactRealizer rig;
  Realizer& realizer = rig.realizer;
  SpeechPlayer::Options player_options{Voice{}, TimingMode::Exact, false};
  player_options.keep_warnings = 5;
  SpeechPlayer player(realizer, player_options, rig.cache);
  for (int i = 1; i <= 12; ++i) {
    realizer.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b" + std::to_string(i) +
                    "\" composition=\"APPEND\"><speech id=\"s1\"><file ref=\"/nonexistent/" + std::to_string(i) +
                    ".wav\"/><text>nothing to hear</text></speech></bml>");
    rig.run_to_end();
  }
  const std::vector<std::string> warnings = player.warnings();
  ASSERT_EQ(warnings.size(), 6u);
  EXPECT_EQ(warnings[0], "7 earlier warnings not kept");
  EXPECT_NE(warnings[1].find("/nonexistent/8.wav"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[5].find("/nonexistent/12.wav"), std::string::npos) << warnings[5];
}

// A kiosk speaks for months: the player keeps only its recent lines (each holds lip sync and audio),
// while the mouth still follows the line being spoken.
TEST(SpeechPlayer, KeepsOnlyTheRecentUtterances) {
  ExactRealizer rig;
  Realizer& realizer = rig.realizer;
  SpeechPlayer::Options po{Voice{}, TimingMode::Exact, false};
  po.keep_spoken = 3;
  SpeechPlayer player(realizer, po, rig.cache);
  const int lines = 8;
  for (int i = 1; i <= lines; ++i) {
    const std::string id = "bml" + std::to_string(i);
    realizer.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\" composition=\"APPEND\">"
                    "<speech id=\"s1\"><text>Line " + std::to_string(i) + " of the tour.</text></speech></bml>");
    while (auto next = realizer.next_event_time()) {
      if (*next > rig.clock.now()) rig.clock.set(*next);
      realizer.update();
    }
  }
  EXPECT_EQ(player.spoken_count(), static_cast<std::size_t>(lines));
  const auto kept = player.spoken();
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept.front().block, "bml6");
  EXPECT_EQ(kept.back().block, "bml8");
  const SpokenSpeech& last = kept.back();
  EXPECT_LT(player.mouth(last.start + 0.3 * last.duration()).visemes[kSil], 0.9f);  // the newest is still heard
}

}  // namespace
}  // namespace dubravka::realizer::speech
