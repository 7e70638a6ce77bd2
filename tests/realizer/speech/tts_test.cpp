#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "dubravka/realizer/speech/tts.hpp"

namespace dubravka::realizer::speech {
namespace {

TEST(Tts, WordsPhonemesAndAudio) {
  Synthesis s = Tts::instance().say("Hello world, this is Dubravka. Welcome to Dubrovnik!");
  ASSERT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_EQ(s.sample_rate, 22050);
  ASSERT_EQ(s.words.size(), 8u);
  EXPECT_GT(s.duration(), 2.0);
  EXPECT_EQ(s.words[0].start, 0.0);
  for (std::size_t i = 0; i < s.words.size(); ++i) {
    EXPECT_TRUE(s.words[i].spoken) << s.words[i].text;
    EXPECT_LE(s.words[i].start, s.words[i].end);
    if (i) { EXPECT_GT(s.words[i].start, s.words[i - 1].start); }
  }
  // "world," ends where its pause starts, well before "this".
  EXPECT_LT(s.words[1].end + 0.05, s.words[2].start);
  EXPECT_EQ(s.sentence_starts.size(), 2u);
  ASSERT_FALSE(s.phonemes.empty());
  EXPECT_EQ(s.phonemes[0].name, "h");
  EXPECT_EQ(s.phonemes[0].word, 0);
}

// espeak says "on the" and "of the" as one word (one word event): "the" still gets its own onset, at its
// own first phoneme, between its neighbours. And a word espeak links to the previous one ("town are":
// the n moves into "are"; "the old": a glottal link) starts at its own first sound, after every phoneme
// of the word before.
TEST(Tts, MergedAndLinkedWordsStartAtTheirOwnFirstSound) {
  Synthesis s = Tts::instance().say("We stood on the hill. The old town are walls of the republic.");
  ASSERT_EQ(s.words.size(), 13u);
  for (std::size_t i : {3u, 11u}) {
    ASSERT_EQ(s.words[i].text, "the");
    EXPECT_TRUE(s.words[i].spoken);
    EXPECT_GT(s.words[i].start, s.words[i - 1].start + 0.05) << i;
    EXPECT_LT(s.words[i].start, s.words[i + 1].start - 0.05) << i;
    auto first = std::find_if(s.phonemes.begin(), s.phonemes.end(), [i](const SynthPhoneme& p) { return p.word == static_cast<int>(i); });
    ASSERT_NE(first, s.phonemes.end());
    EXPECT_EQ(first->name, "D");
    EXPECT_DOUBLE_EQ(first->start, s.words[i].start);
  }
  for (std::size_t i = 1; i < s.words.size(); ++i)
    for (const SynthPhoneme& p : s.phonemes)
      if (p.word == static_cast<int>(i - 1)) {
        EXPECT_LT(p.start, s.words[i].start) << s.words[i - 1].text << " / " << s.words[i].text << " " << p.name;
      }
}

TEST(Tts, MarksIncludingOneAfterASentenceEnd) {
  std::vector<std::string> words = {"Hello", "world.", "This", "is", "it."};
  std::vector<SpeechMark> marks = {{"m1", 1, {}}, {"m2", 2, {}}, {"m3", 3, {}}, {"m4", 5, {}}};
  Synthesis s = Tts::instance().say_words(words, marks);
  ASSERT_EQ(s.marks.size(), 4u);
  EXPECT_TRUE(s.mark("m1")->from_event);
  // espeak gives no event for a mark right after a sentence end; either way it is on the next word.
  EXPECT_DOUBLE_EQ(s.mark("m2")->time, s.words[2].start);
  EXPECT_DOUBLE_EQ(s.mark("m3")->time, s.words[3].start);
  EXPECT_GT(s.mark("m4")->time, s.words[4].start);  // at the end of the last word
  EXPECT_LE(s.mark("m4")->time, s.duration());
  // Tags count in espeak's text positions: the words are still mapped to the right tokens.
  Synthesis plain = Tts::instance().say_words(words, {});
  for (std::size_t i = 0; i < words.size(); ++i) EXPECT_NEAR(s.words[i].start, plain.words[i].start, 0.002) << words[i];
}

TEST(Tts, SsmlErrorIsAWarningAndTheTextIsStillSpoken) {
  Synthesis s = Tts::instance().say_ssml("<speak>Hello <mark name=\"a\"> world</speak");
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("SSML error at line 1"), std::string::npos) << s.warnings[0];
  EXPECT_GT(s.samples.size(), 0u);
  EXPECT_EQ(s.words.size(), 2u);
}

TEST(Tts, SsmlMarks) {
  Synthesis s = Tts::instance().say_ssml("<speak>Good <mark name=\"x\"/>morning, Dubrovnik.</speak>");
  ASSERT_TRUE(s.warnings.empty());
  ASSERT_EQ(s.words.size(), 3u);
  ASSERT_NE(s.mark("x"), nullptr);
  EXPECT_DOUBLE_EQ(s.mark("x")->time, s.words[1].start);
}

TEST(Tts, UnknownVoiceFallsBackWithAWarning) {
  Voice v;
  v.name = "no-such-voice";
  v.rate = 1000;
  Synthesis s = Tts::instance().say("Still speaking.", v);
  ASSERT_GE(s.warnings.size(), 2u);
  bool unknown = false;
  for (auto& w : s.warnings) unknown = unknown || w.find("unknown voice 'no-such-voice'") != std::string::npos;
  EXPECT_TRUE(unknown);
  EXPECT_GT(s.samples.size(), 0u);
  EXPECT_EQ(s.voice.name, "en+f3");
  EXPECT_EQ(s.voice.rate, 450);
}

TEST(Tts, CroatianWithLettersOutsideAscii) {
  Voice hr;
  hr.name = "hr";
  EXPECT_TRUE(Tts::instance().has_voice("hr"));
  Synthesis s = Tts::instance().say("Dobar dan, dobrodošli u Dubrovnik.", hr);
  ASSERT_TRUE(s.warnings.empty());
  ASSERT_EQ(s.words.size(), 5u);
  for (auto& w : s.words) EXPECT_TRUE(w.spoken) << w.text;
  EXPECT_GT(s.words[4].start, s.words[3].start);
}

TEST(Tts, RateChangesDurations) {
  Voice slow, fast;
  slow.rate = 120;
  fast.rate = 300;
  double a = Tts::instance().say("The walls of Dubrovnik are two kilometres long.", slow).duration();
  double b = Tts::instance().say("The walls of Dubrovnik are two kilometres long.", fast).duration();
  EXPECT_GT(a, 1.8 * b);
}

TEST(Tts, SafeFromSeveralThreads) {
  const std::string text = "Two threads speak at once, one after the other.";
  Synthesis reference = Tts::instance().say(text);
  std::vector<Synthesis> results(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] { results[i] = Tts::instance().say(text); });
  for (auto& t : threads) t.join();
  // espeak-ng varies a few samples from call to call; every result must be whole and the same speech.
  for (const Synthesis& r : results) {
    EXPECT_NEAR(static_cast<double>(r.samples.size()), static_cast<double>(reference.samples.size()), 0.01 * reference.samples.size());
    ASSERT_EQ(r.words.size(), reference.words.size());
    for (std::size_t i = 0; i < r.words.size(); ++i) EXPECT_NEAR(r.words[i].start, reference.words[i].start, 0.01);
  }
}

TEST(Tts, ChunksArriveAndCanStopSynthesis) {
  std::size_t chunks = 0;
  Synthesis s = Tts::instance().say("A rather long sentence that we stop after the first block of audio has come.", {},
                                    [&](const std::int16_t*, std::size_t) { return ++chunks < 2; });
  EXPECT_EQ(chunks, 2u);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.back().find("stopped"), std::string::npos);
}

}  // namespace
}  // namespace dubravka::realizer::speech
