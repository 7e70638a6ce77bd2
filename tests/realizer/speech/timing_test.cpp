#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <unordered_set>

#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/speech/corpus.hpp"
#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {
namespace {
namespace fs = std::filesystem;

TEST(Words, CoreAndPunctuation) {
  EXPECT_EQ(core_word("\"Hello,"), "hello");
  EXPECT_EQ(core_word("Dobrodošli!"), "dobrodošli");
  EXPECT_EQ(core_word("ČAŠA"), "čaša");
  EXPECT_EQ(core_word("--"), "");
  EXPECT_EQ(punctuation_class("word"), 0);
  EXPECT_EQ(punctuation_class("word,"), 1);
  EXPECT_EQ(punctuation_class("word."), 2);
  EXPECT_EQ(punctuation_class("word?\""), 3);
  EXPECT_EQ(punctuation_class("word!"), 4);
}

TEST(Corpus, CleanSentencesAndADisjointSplit) {
  auto s = sentences_of("Hello there, my friend. %s is not a word here! Short one. This one has <b>markup</b> inside it today?");
  ASSERT_GE(s.size(), 2u);
  EXPECT_EQ(s[0], "Hello there, my friend.");
  for (const std::string& x : s) EXPECT_EQ(x.find('<'), std::string::npos) << x;
  Corpus c = split_corpus({"a b c d.", "a b c d.", "e f g h.", "i j k l.", "m n o p."});
  EXPECT_EQ(c.train.size() + c.eval.size(), 4u);  // de-duplicated
  for (const std::string& e : c.eval)
    for (const std::string& t : c.train) EXPECT_NE(e, t);
}

TEST(Corpus, ReadsMessageCatalogues) {
  fs::path dir = kCroatianCatalogues;
  std::string error;
  EXPECT_TRUE(read_mo("/etc/hostname", &error).empty());
  EXPECT_FALSE(error.empty());
  if (!fs::exists(dir / "coreutils.mo")) GTEST_SKIP() << "no Croatian catalogues";
  auto msgs = read_mo(dir / "coreutils.mo", &error);
  EXPECT_GT(msgs.size(), 100u);
}

std::vector<Utterance> tiny_data() {
  std::vector<std::string> sentences = {
      "The old town is surrounded by walls.", "We walk along the walls in the morning.", "Dubrovnik is a city on the sea.",
      "The cathedral stands near the harbour, close to the palace.", "Tourists come here every summer.",
      "Have you seen the fortress?", "It was built long ago.", "The view from the hill is wonderful!",
      "Boats leave the harbour for the islands.", "Ask me about the history of the republic."};
  return measure_all(sentences, Voice{});
}

TEST(TimingNetwork, TrainsSavesAndLoads) {
  std::vector<Utterance> data = tiny_data();
  ASSERT_EQ(data.size(), 10u);
  TimingNetwork net;
  net.voice = "en+f3";
  TrainOptions o;
  o.epochs = 200;  // a step per 32 words: about two steps per epoch on these ten sentences
  o.hidden1 = 16;
  o.hidden2 = 8;
  net.train(data, o);
  ASSERT_TRUE(net.trained());
  EXPECT_LT(net.mean_error(data), 0.04);  // it learns the durations it saw
  fs::path f = fs::temp_directory_path() / ("dubravka_net_" + std::to_string(::getpid()) + ".net");
  std::string error;
  ASSERT_TRUE(net.save(f, &error)) << error;
  TimingNetwork back;
  ASSERT_TRUE(back.load(f, &error)) << error;
  EXPECT_EQ(back.voice, "en+f3");
  for (const Utterance& u : data)
    for (std::size_t i = 0; i < u.words.size(); ++i) EXPECT_NEAR(back.duration(u.words, i), net.duration(u.words, i), 0.002);
  TimingEval e = evaluate(net, data, 0.5, 175);
  EXPECT_GT(e.handled, 5u);
  // A damaged file is refused with a message.
  std::ofstream(f, std::ios::binary | std::ios::trunc) << "DBVTNET6garbage";
  EXPECT_FALSE(back.load(f, &error));
  EXPECT_NE(error.find("damaged"), std::string::npos) << error;
  // Weights of an earlier version (v5: trained on onsets measured in one process) are refused with what to do.
  std::ofstream(f, std::ios::binary | std::ios::trunc) << "DBVTNET5garbage";
  EXPECT_FALSE(back.load(f, &error));
  EXPECT_NE(error.find("train-timing"), std::string::npos) << error;
  fs::remove(f);
}

// v7 networks keep espeak-ng's measured lengths in their file; v6 files are still read, without them.
TEST(TimingNetwork, MeasuresEspeakLengthsAndKeepsThemWithTheWeights) {
  std::vector<Utterance> data = tiny_data();
  std::vector<std::string> texts;
  for (const Utterance& u : data) {
    std::string t;
    for (const std::string& w : u.words) t += (t.empty() ? "" : " ") + w;
    texts.push_back(t);
  }
  TimingNetwork::Lengths lengths = TimingNetwork::measure_lengths(texts, "en+f3");
  ASSERT_GE(lengths.vowels.size(), 5u);
  for (auto [code, len] : lengths.vowels) EXPECT_TRUE(len > 0.02f && len < 0.3f) << code << " " << len;
  EXPECT_GT(lengths.pause('.'), lengths.pause(','));  // espeak-ng: about 300 against 150 ms at 175 wpm
  EXPECT_GT(lengths.pause(','), 0.05f);
  EXPECT_EQ(lengths.pause('x'), 0.0f);
  // The vowel of "sea" is espeak-ng's long one: longer than the short one of "sit".
  auto vowel_of = [](const std::string& word) {
    for (const auto& p : TimingNetwork::parse_phonemes(Tts::instance().phonemes({word}, "en+f3")[0]))
      if (p.vowel) return p.code;
    return 0u;
  };
  const float sea = lengths.vowel(vowel_of("sea")), it = lengths.vowel(vowel_of("it"));
  ASSERT_GT(sea, 0.0f);
  ASSERT_GT(it, 0.0f);
  EXPECT_GT(sea, it);

  fs::path f = fs::temp_directory_path() / ("dubravka_net7_" + std::to_string(::getpid()) + ".net");
  std::string error;
  for (int version : {7, 6}) {
    TimingNetwork net;
    net.voice = "en+f3";
    net.lengths = lengths;
    TrainOptions o;
    o.epochs = 20, o.hidden1 = 16, o.hidden2 = 8, o.version = version;
    net.train(data, o);
    ASSERT_TRUE(net.save(f, &error)) << error;
    TimingNetwork back;
    ASSERT_TRUE(back.load(f, &error)) << error;
    EXPECT_EQ(back.version(), version);
    EXPECT_EQ(back.lengths.vowels.size(), version == 7 ? lengths.vowels.size() : 0u);
    for (const Utterance& u : data)
      for (std::size_t i = 0; i < u.words.size(); ++i) EXPECT_NEAR(back.duration(u.words, i), net.duration(u.words, i), 0.002);
  }
  fs::remove(f);
}

// v8 files keep what v6 files cannot: several networks averaged (TrainOptions::members) and a clause's
// last word without its identity inputs. The committed v6 weights still load and save byte for byte.
TEST(TimingNetwork, KeepsMembersAndTheClauseFinalSettingInItsFile) {
  std::vector<Utterance> data = tiny_data();
  fs::path f = fs::temp_directory_path() / ("dubravka_net8_" + std::to_string(::getpid()) + ".net");
  std::string error;
  TimingNetwork net, single;
  net.voice = single.voice = "en+f3";
  TrainOptions o;
  o.epochs = 20, o.hidden1 = 16, o.hidden2 = 8, o.identity_on_final = false, o.members = 2;
  net.train(data, o);
  o.members = 1;
  single.train(data, o);  // the first member alone (same seed)
  ASSERT_TRUE(net.save(f, &error)) << error;
  TimingNetwork back;
  ASSERT_TRUE(back.load(f, &error)) << error;
  EXPECT_EQ(back.version(), 8);
  EXPECT_EQ(single.version(), 8);  // the setting alone needs v8 too
  double apart = 0;
  for (const Utterance& u : data) {
    std::vector<double> a = back.durations(u.words, 175), b = net.durations(u.words, 175), c = single.durations(u.words, 175);
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      EXPECT_NEAR(a[i], b[i], 0.002) << u.words[i];
      apart = std::max(apart, std::fabs(b[i] - c[i]));
    }
  }
  EXPECT_GT(apart, 0.005);  // two networks averaged are not the first one alone

  fs::path committed = timing_weights_path("en+f3");
  if (!fs::exists(committed)) GTEST_SKIP() << "no committed weights";
  TimingNetwork v6;
  ASSERT_TRUE(v6.load(committed, &error)) << error;
  EXPECT_EQ(v6.version(), 6);
  ASSERT_TRUE(v6.save(f, &error)) << error;
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_TRUE(bytes(f) == bytes(committed));
  fs::remove(f);
}

// The v7 inputs are on a clause's last word only, from its last vowel's measured length and its mark.
TEST(TimingNetwork, ClauseFinalWordsReadTheirVowelsLength) {
  std::vector<std::string> words = {"We", "walk", "by", "the", "sea,", "then", "we", "sit."};
  TimingNetwork reader;
  reader.voice = "en+f3";
  std::vector<std::string> ph = reader.phonemize(words);
  TimingNetwork::Lengths lengths;
  for (const std::string& p : ph)
    for (const auto& q : TimingNetwork::parse_phonemes(p))
      if (q.vowel) lengths.vowels.emplace_back(q.code, 0.1f);
  std::sort(lengths.vowels.begin(), lengths.vowels.end());
  lengths.vowels.erase(std::unique(lengths.vowels.begin(), lengths.vowels.end()), lengths.vowels.end());
  lengths.pauses = {0.15f, 0.22f, 0.22f, 0.3f, 0.3f, 0.34f};
  auto v6 = TimingNetwork::utterance_features(words, ph), v7 = TimingNetwork::utterance_features(words, ph, &lengths);
  ASSERT_EQ(v7.size(), words.size());
  for (std::size_t i = 0; i < words.size(); ++i) {
    for (int k = 0; k < TimingNetwork::kDenseV6; ++k) EXPECT_EQ(v6[i].dense[k], v7[i].dense[k]) << i << " " << k;
    for (int k = TimingNetwork::kDenseV6; k < TimingNetwork::kDense; ++k) EXPECT_EQ(v6[i].dense[k], 0.0f);
    const bool final = i == 4 || i == 7;
    EXPECT_EQ(v7[i].dense[60], final ? 1.0f : 0.0f) << words[i];       // 100 ms: the vowel's length in tenths of a second
    EXPECT_EQ(v7[i].dense[61], i == 4 ? 1.0f : 0.0f) << words[i];      // before a comma
    EXPECT_EQ(v7[i].dense[62], i == 7 ? 1.0f : 0.0f) << words[i];      // before a full stop
    EXPECT_NEAR(v7[i].dense[64], i == 4 ? 0.5f : i == 7 ? 1.0f : 0.0f, 1e-6) << words[i];  // the pause, in 300 ms
    EXPECT_GT(v7[i].dense[67], 0.0f) << words[i];
  }
}

// TrainOptions::identity_on_final = false (train-timing --validate --no-final-identity): a clause's last
// word loses its identity inputs (the word, with its punctuation, its neighbours, its phoneme string) and
// keeps the rest; every other word's inputs are unchanged.
TEST(TimingNetwork, ClauseFinalWordsWithoutIdentityInputs) {
  std::vector<std::string> words = {"We", "walk", "by", "the", "sea,", "then", "we", "sit."};
  TimingNetwork reader;
  reader.voice = "en+f3";
  std::vector<std::string> ph = reader.phonemize(words);
  auto with = TimingNetwork::utterance_features(words, ph), without = TimingNetwork::utterance_features(words, ph, nullptr, false);
  ASSERT_EQ(without.size(), words.size());
  for (std::size_t i = 0; i < words.size(); ++i) {
    const bool final = i == 4 || i == 7;
    std::multiset<std::uint16_t> a(with[i].sparse.begin(), with[i].sparse.begin() + with[i].n_sparse),
        b(without[i].sparse.begin(), without[i].sparse.begin() + without[i].n_sparse);
    EXPECT_EQ(with[i].dense, without[i].dense) << words[i];
    if (!final) {
      EXPECT_EQ(a, b) << words[i];
      continue;
    }
    EXPECT_TRUE(std::includes(a.begin(), a.end(), b.begin(), b.end())) << words[i];  // only inputs taken away
    EXPECT_GE(a.size(), b.size() + 5) << words[i];  // the word, with its punctuation, 2 phoneme strings, a neighbour
    EXPECT_GE(b.size(), 10u) << words[i];            // its letters, phonemes and rhyme stay
  }
}

// train-timing --validate: every tenth joined utterance and exactly its sentences.
TEST(TimingNetwork, ValidationTakesJoinedUtterancesWithTheirSentences) {
  std::vector<std::string> sentences;
  for (int i = 0; i < 60; ++i) sentences.push_back("Sentence number " + std::to_string(i) + " is here.");
  sentences.insert(sentences.begin() + 7, "A sentence far too long to be joined with any other one at all.");
  std::vector<std::string> joined = joined_utterances(sentences, 10);
  ASSERT_GE(joined.size(), 20u);
  std::unordered_set<std::string> v = validation_texts(sentences, joined);
  std::size_t utterances = 0, own = 0;
  for (std::size_t j = 0; j < joined.size(); ++j) {
    EXPECT_EQ(v.count(joined[j]), j % 10 == 9 ? 1u : 0u) << j;
    utterances += v.count(joined[j]);
  }
  for (const std::string& s : sentences) {
    if (!v.count(s)) continue;
    ++own;
    bool in_validation = false, in_training = false;
    for (std::size_t j = 0; j < joined.size(); ++j)
      if ((" " + joined[j] + " ").find(" " + s + " ") != std::string::npos) (j % 10 == 9 ? in_validation : in_training) = true;
    EXPECT_TRUE(in_validation && !in_training) << s;
  }
  EXPECT_EQ(utterances, 2u);
  EXPECT_EQ(own, 4u);  // two sentences of ten words joined in each
}

// The network's phoneme input is espeak-ng's own reading: numbers as the words it says, stress marks.
TEST(TimingNetwork, ReadsEspeakPhonemes) {
  std::vector<std::string> ph = Tts::instance().phonemes({"1516", "the", "Palace,", "--"}, "en+f3");
  ASSERT_EQ(ph.size(), 4u);
  auto number = TimingNetwork::parse_phonemes(ph[0]);
  ASSERT_FALSE(number.empty()) << ph[0];
  EXPECT_EQ(number.back().word, 3) << ph[0];  // one thousand five-hundred sixteen: four words
  int stressed = 0, vowels = 0;
  for (const auto& p : number) stressed += p.stress == 2, vowels += p.vowel;
  EXPECT_GE(stressed, 3) << ph[0];
  EXPECT_GE(vowels, 8) << ph[0];
  auto the = TimingNetwork::parse_phonemes(ph[1]);
  ASSERT_EQ(the.size(), 2u) << ph[1];
  EXPECT_FALSE(the[0].vowel);
  EXPECT_TRUE(the[1].vowel);
  EXPECT_EQ(TimingNetwork::parse_phonemes(ph[2]).size(), 5u) << ph[2];  // p a l I s
  EXPECT_TRUE(ph[3].empty()) << ph[3];
  // The sentences of an utterance: not after a title's full stop or an initial.
  std::vector<std::string> w = {"Mr.", "Smith", "met", "J.", "Doe.", "Then", "he", "left!", "Why?"};
  EXPECT_EQ(TimingNetwork::sentence_starts(w), (std::vector<std::size_t>{0, 5, 8, 9}));
}

// The phonemes as espeak-ng reads the whole text: a word's stress in its clause, and the pause it makes
// before "and" inside a long clause (a dictionary flag no word alone shows), cut back into the tokens.
TEST(TimingNetwork, ReadsPhonemesInContextWithEspeaksPauses) {
  std::vector<std::string> w = {"I", "like", "cats", "and", "dogs", "in", "the", "1516", "town."};
  std::vector<std::string> alone = Tts::instance().phonemes(w, "en+f3");
  std::vector<std::string> ph = TimingNetwork::phonemes_in_context(alone, Tts::instance().phoneme_stream(w, "en+f3"));
  ASSERT_EQ(ph.size(), w.size());
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_FALSE(ph[i].empty()) << w[i];
  EXPECT_GT(TimingNetwork::pauses_after(ph[2]), 0) << ph[2];  // "cats _: and"
  for (std::size_t i : {0u, 1u, 3u, 4u, 5u, 6u, 7u}) EXPECT_EQ(TimingNetwork::pauses_after(ph[i]), 0) << w[i] << " " << ph[i];
  EXPECT_EQ(TimingNetwork::pauses_after(alone[2]), 0) << alone[2];
  // "I" alone is stressed, unstressed in the clause; "in the" is read as one word, each keeps its sounds.
  EXPECT_NE(alone[0].find('\''), std::string::npos) << alone[0];
  EXPECT_EQ(ph[0].find('\''), std::string::npos) << ph[0];
  EXPECT_EQ(TimingNetwork::parse_phonemes(ph[5]).size(), 2u) << ph[5];
  EXPECT_EQ(TimingNetwork::parse_phonemes(ph[6]).size(), 2u) << ph[6];
  EXPECT_EQ(TimingNetwork::parse_phonemes(ph[7]).back().word, 3) << ph[7];
  // Nothing to align: the words alone.
  EXPECT_EQ(TimingNetwork::phonemes_in_context(alone, ""), alone);
}

// Phonemizing goes through the one shared engine and changes nothing of the speech that follows it
// (a second espeak-ng initialisation once did), in another voice neither: the voice, rate and options
// stay. espeak-ng itself varies by a few ms from one synthesis of a text to the next (5.398 / 5.403 s
// for the last word here), so the words must agree within 20 ms, not to the sample; a rate or voice
// left changed moves them by hundreds of ms.
TEST(TimingNetwork, PhonemizingLeavesTheSpeechAlone) {
  const std::string text = "From 1358 it was the free Republic of Dubrovnik. It abolished the slave trade in 1416.";
  Voice v;
  v.rate = 190;
  Synthesis before = Tts::instance().say(text, v);
  ASSERT_FALSE(before.words.empty());
  Tts::instance().phonemes({"Dobrodošli", "u", "Dubrovnik."}, "hr");
  Tts::instance().phonemes({"1516", "and", "1522."}, "en+f3");
  Synthesis after = Tts::instance().say(text, v);
  ASSERT_EQ(after.words.size(), before.words.size());
  for (std::size_t i = 0; i < before.words.size(); ++i) EXPECT_NEAR(after.words[i].start, before.words[i].start, 0.020) << i;
  EXPECT_NEAR(after.duration(), before.duration(), 0.020);
}

TEST(UtteranceCache, RoundTripsAndRefusesOtherSentences) {
  std::vector<std::string> s = {"The old town is surrounded by walls.", "Boats leave the harbour, early."};
  std::vector<Utterance> d = measure_all(s, Voice{});
  ASSERT_EQ(d.size(), 2u);
  fs::path f = fs::temp_directory_path() / ("dubravka_cache_" + std::to_string(::getpid()) + ".tsv");
  std::string error;
  ASSERT_TRUE(save_utterances(f, s, d, &error)) << error;
  auto back = load_utterances(f, s);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ((*back)[k].words, d[k].words);
    EXPECT_NEAR((*back)[k].end, d[k].end, 1e-6);
    ASSERT_EQ((*back)[k].starts.size(), d[k].starts.size());
    for (std::size_t i = 0; i < d[k].starts.size(); ++i) EXPECT_NEAR((*back)[k].starts[i], d[k].starts[i], 1e-6);
  }
  EXPECT_FALSE(load_utterances(f, {s[0], "Another sentence than the one measured."}).has_value());
  EXPECT_FALSE(load_utterances(f, {s[0]}).has_value());
  // A file of the earlier format (no header: measured in one process) is measured again.
  std::ifstream in(f);
  std::string header, rest((std::istreambuf_iterator<char>(std::getline(in, header))), std::istreambuf_iterator<char>());
  EXPECT_EQ(header, kUtteranceCacheHeader);
  std::ofstream(f, std::ios::trunc) << rest;
  EXPECT_FALSE(load_utterances(f, s).has_value());
  fs::remove(f);
}

// espeak-ng 1.51 carries state from one text to the next (pitch flutter, wave phase, rand()), which
// moved a word after a pause by ~30 ms with what the process said before. Measured, one text gives the
// same onsets, to the sample, whatever was measured before it.
TEST(Measuring, OnsetsDoNotDependOnWhatWasMeasuredBefore) {
  const std::string text = "Tell me why, tupelos grow here. Then the bells of the city ring at noon.";
  const Voice v;
  measure("Stop.", v);
  const Utterance first = measure(text, v);
  measure("The Rector's Palace was the seat of the government, and its prison.", v);
  measure("Ah! Sixteen hundred and sixty-seven, the great earthquake.", v);
  const Utterance again = measure(text, v);
  ASSERT_GT(first.words.size(), 10u);
  EXPECT_EQ(again.words, first.words);
  EXPECT_EQ(again.starts, first.starts);
  EXPECT_EQ(again.end, first.end);
}

TEST(ThesisNetworks, TrainsOnTheSameData) {
  std::vector<Utterance> data = tiny_data();
  ThesisNetworks t;
  t.train(data, 30);
  ASSERT_TRUE(t.trained());
  EXPECT_GT(t.duration("harbour,"), t.duration("the"));
  fs::path f = fs::temp_directory_path() / ("dubravka_thesis_" + std::to_string(::getpid()) + ".net");
  std::string error;
  ASSERT_TRUE(t.save(f, &error)) << error;
  ThesisNetworks back;
  ASSERT_TRUE(back.load(f, &error)) << error;
  EXPECT_NEAR(back.duration("walls."), t.duration("walls."), 0.002);
  fs::remove(f);
}

TEST(RateTable, Interpolates) {
  RateTable r;
  r.points = {{100, 1.7}, {175, 1.0}, {300, 0.6}};
  EXPECT_DOUBLE_EQ(r.factor(175), 1.0);
  EXPECT_NEAR(r.factor(237), 0.8, 0.01);
  EXPECT_GT(r.factor(80), 1.7);
  EXPECT_DOUBLE_EQ(RateTable{}.factor(200), 1.0);
}

// The committed weights: ours must beat the thesis layout on held-out sentences, and keep the issue's
// targets (97 % within 80 ms at 500 ms, 92 % at 1500 ms on the whole held-out set; on these 150
// sentences a little lower for the smaller sample). The weights trained before the onset fix scored
// 96.7 % and 87.0 % on the whole set: they fail here.
TEST(CommittedWeights, BeatTheThesisLayoutOnHeldOutSentences) {
  TimingNetwork net;
  ThesisNetworks thesis;
  std::string error;
  if (!net.load(timing_weights_path("en+f3"), &error) || !thesis.load(timing_weights_path("en+f3", true), &error))
    GTEST_FAIL() << error;
  Corpus c = load_corpus("en");
  if (c.eval.size() < 100) GTEST_SKIP() << "the fortunes package is not installed";
  std::vector<std::string> some(c.eval.begin(), c.eval.begin() + 150);
  std::vector<Utterance> data = measure_all(some, Voice{});
  for (double interval : {0.5, 1.5}) {
    TimingEval ours = evaluate(net, data, interval, 175), theirs = evaluate(thesis, data, interval, 175);
    std::printf("%.0f ms: %zu words, within 80 ms: net %.2f %%, thesis %.2f %%; mean %.1f / %.1f ms\n", interval * 1000, ours.handled,
                ours.within80 * 100, theirs.within80 * 100, ours.mean * 1000, theirs.mean * 1000);
    EXPECT_GT(ours.handled, 100u);
    EXPECT_GT(ours.within80, theirs.within80);
    EXPECT_LT(ours.mean, theirs.mean);
    EXPECT_GE(ours.within80, interval < 1 ? 0.96 : 0.88) << interval;
  }
}

// Every word of the tour's held-out utterances (several sentences, years, names; never trained on):
// the committed network before phonemes and sentence reading had 41 % of them within 80 ms.
TEST(CommittedWeights, TimeWholeTourUtterances) {
  TimingNetwork net;
  std::string error;
  if (!net.load(timing_weights_path("en+f3"), &error)) GTEST_FAIL() << error;
  std::vector<std::string> tour = script_utterances(project_dir() / kTourScript, &error);
  ASSERT_TRUE(error.empty()) << error;
  std::vector<std::string> held;
  for (const std::string& u : tour)
    if (held_out(u)) held.push_back(u);
  ASSERT_GE(held.size(), 5u);
  std::vector<Utterance> data = measure_all(held, Voice{});
  TimingEval e = evaluate_whole(net, data, 175);
  std::printf("tour held-out: %zu utterances, %zu words, within 80 ms %.2f %%, largest %.0f ms\n", data.size(), e.handled,
              e.within80 * 100, e.largest * 1000);
  EXPECT_GT(e.handled, 200u);
  EXPECT_GE(e.within80, 0.75);
}

// After a pause espeak-ng starts a word on a voiceless stop later than one on a voiced stop (its closure):
// "Tell me why, tupelos / bogwoods grow here." 26 ms apart after the comma and after a full stop alike
// (`speech say`, each text in a fresh process; within one process espeak's word event after a pause moves
// by 32 ms with what was synthesized before, so the difference is not measured here). The network sees
// the sound after the pause, also across a sentence end; the v4 network put them 4 and 0 ms apart.
TEST(CommittedWeights, TheSoundAfterAPauseMovesTheNextOnset) {
  TimingNetwork net;
  std::string error;
  if (!net.load(timing_weights_path("en+f3"), &error)) GTEST_FAIL() << error;
  for (const std::string stop : {"why,", "why."}) {
    auto onset = [&](std::string next) {
      if (stop.back() == '.') next[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(next[0])));
      return net.starts({"Tell", "me", stop, next, "grow", "here."}, 175).at(3);
    };
    const double later = onset("tupelos") - onset("bogwoods");
    std::printf("%s: ours %.1f ms later before the voiceless stop (espeak-ng 26 ms)\n", stop.c_str(), later * 1000);
    EXPECT_GT(later, 0.015) << stop;
    EXPECT_LT(later, 0.040) << stop;
  }
}

}  // namespace
}  // namespace dubravka::realizer::speech
