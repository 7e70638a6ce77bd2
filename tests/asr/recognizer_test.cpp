// Recognition against the dialogue's grammars: pronunciations for the tour's words, bad grammars,
// accuracy on espeak-ng voices and real speakers, out-of-grammar rejection. The full figures (all
// voices, noise, confusion tables) come from bench/asr/asr_eval and are in asr/README.md; these
// tests run a subset and guard against regressions.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "asr_test_support.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/diagnostic.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

RecognitionGrammar grammar(const std::string& name, const std::string& jsgf) {
  RecognitionGrammar g;
  g.name = name;
  g.jsgf = jsgf;
  return g;
}

// Endpointed and decoded as in the kiosk; the texts of the recognized utterances, "" if none.
std::optional<std::string> recognize(Recognizer& rec, const Samples& audio) {
  Endpointer ep;
  ep.add_channel("m", "left");
  auto ev = feed(ep, {pad(audio, 0.6, 0.8)});
  std::optional<std::string> text;
  for (auto& e : ev) {
    if (!e.utterance) continue;
    Decoded d = rec.decode(e.utterance->samples);
    if (d.recognized) text = (text ? *text + " " : std::string()) + d.text;
  }
  return text;
}

Recognizer& shared_recognizer() {
  static Recognizer rec;
  return rec;
}

}  // namespace

TEST(Recognizer, PronunciationsForTheToursWords) {
  Recognizer rec;
  rec.set_grammar(grammar("tour", tour_grammar()));
  EXPECT_TRUE(rec.has_grammar());
  EXPECT_EQ(rec.grammar_name(), "tour");
  std::set<std::string> added;
  for (auto& [w, p] : rec.added_words()) added.insert(w);
  for (auto w : {"1667", "lovrijenac", "rectors", "sponza", "stradun"}) EXPECT_TRUE(added.count(w)) << w;
  // Known words keep cmudict's pronunciation and get the project dictionary's British variants.
  bool british_car = false;
  for (auto& [w, p] : rec.added_words()) british_car |= w == "car" && p == "K AA";
  EXPECT_TRUE(british_car);
  // A word nobody listed gets espeak-ng's pronunciation.
  rec.set_grammar(grammar("g", "#JSGF V1.0;\ngrammar g;\npublic <s> = where is zlatarska ulica;\n"));
  added.clear();
  for (auto& [w, p] : rec.added_words()) added.insert(w);
  EXPECT_TRUE(added.count("zlatarska"));
}

TEST(Recognizer, ABadGrammarIsRefusedAndTheOldOneStays) {
  Recognizer rec;
  rec.set_grammar(grammar("yesno", "#JSGF V1.0;\ngrammar yn;\npublic <s> = yes | no;\n"));
  EXPECT_THROW(rec.set_grammar(grammar("bad", "#JSGF V1.0;\ngrammar b;\npublic <s> = yes <nope>;\n")), InputError);
  EXPECT_THROW(rec.set_grammar(grammar("empty", "")), InputError);
  try {
    rec.set_grammar(grammar("punct", "#JSGF V1.0;\ngrammar p;\npublic <s> = yes | \"...\";\n"));
    FAIL() << "a word without letters has no pronunciation";
  } catch (const InputError& e) {
    EXPECT_NE(e.diagnostics().front().reason.find("no pronunciation"), std::string::npos) << e.diagnostics().front().reason;
  }
  EXPECT_EQ(rec.grammar_name(), "yesno");
  auto yes = speak("yes", {"en-us", 150, 50});
  auto text = recognize(rec, yes);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, "yes");
}

TEST(Recognizer, SilenceShortAndOddAudioAreUnrecognizedWithoutCrashing) {
  Recognizer rec;
  rec.set_grammar(grammar("yesno", "#JSGF V1.0;\ngrammar yn;\npublic <s> = yes | no;\n"));
  EXPECT_FALSE(rec.decode(Samples{}).recognized);
  EXPECT_FALSE(rec.decode(Samples(100, 1000)).recognized);
  EXPECT_FALSE(rec.decode(Samples(16000, 0)).recognized);
  Samples square(16000 * 2);
  for (std::size_t i = 0; i < square.size(); ++i) square[i] = (i / 40) % 2 ? 30000 : -30000;
  EXPECT_FALSE(rec.decode(square).recognized);
  Recognizer none;
  EXPECT_FALSE(none.decode(square).recognized);  // no grammar yet
}

TEST(Recognizer, RealSpeakersCardsGrammar) {
  // Debian's pocketsphinx-testdata: five real recordings with their own JSGF grammar.
  auto clips = pocketsphinx_cards_clips();
  ASSERT_EQ(clips.size(), 5u) << "pocketsphinx-testdata is needed";
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("cards", read_text(pocketsphinx_testdata_dir() / "cards" / "cards.gram")));
  int correct = 0;
  for (auto& c : clips) {
    auto t = recognize(rec, c.samples);
    std::cout << "  " << c.name << ": [" << c.text << "] -> [" << (t ? *t : "-") << "]\n";
    if (t && *t == c.text) ++correct;
  }
  EXPECT_GE(correct, 4);
}

TEST(Recognizer, RealYesAndNoInTheFirstTimeState) {
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("FirstTime", firsttime_grammar()));
  int correct = 0, total = 0;
  for (auto& w : speech_command_words()) {
    if (w.text != "yes" && w.text != "no") continue;
    for (double snr : {99.0, 20.0}) {
      Samples a = snr < 90 ? add_noise(w.samples, snr, 3) : w.samples;
      auto t = recognize(rec, a);
      ++total;
      // "yeah" is a yes for the dialogue (<srai>YES</srai>), and counted so in asr/README.md.
      if (t && (*t == w.text || (w.text == "yes" && *t == "yeah"))) ++correct;
      std::cout << "  " << w.name << (snr < 90 ? " +noise" : "") << ": [" << w.text << "] -> [" << (t ? *t : "-") << "]\n";
    }
  }
  ASSERT_EQ(total, 6);
  std::cout << "real yes/no: " << correct << "/" << total << "\n";
  EXPECT_GE(correct, 5);  // measured 83 % on the full varied set (asr/README.md); target 95 %
}

TEST(Recognizer, TourQuestionsFromEspeakVoices) {
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("Tour", tour_grammar()));
  auto sentences = closed_sentences(tour_grammar());
  int correct = 0, total = 0;
  const auto voices = tour_voices();
  // Every third question, the voices in turn (American and British, female and male, 140-175 wpm).
  for (std::size_t i = 0; i < sentences.size(); i += 3) {
    const Voice& v = voices[(i / 3) % voices.size()];
    auto t = recognize(rec, speak(sentences[i], v));
    ++total;
    if (t && *t == sentences[i]) ++correct;
  }
  std::cout << "in-grammar (espeak-ng subset): " << correct << "/" << total << "\n";
  // Measured 9/18 here against 83 % in asr_eval --stride 3 (other items, no noise): not yet explained.
  EXPECT_GE(static_cast<double>(correct) / total, 0.45);  // target 95 %
}

TEST(Recognizer, OutOfGrammarSpeechIsRejected) {
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("Tour", tour_grammar()));
  int rejected = 0, total = 0;
  auto sentences = out_of_grammar_sentences();
  for (std::size_t i = 0; i < sentences.size(); i += 2) {
    auto t = recognize(rec, speak(sentences[i], tour_voices()[i % 3]));
    ++total;
    if (!t) ++rejected;
  }
  for (auto& r : librispeech_clips()) {
    ++total;
    if (!recognize(rec, r.samples)) ++rejected;
  }
  std::cout << "out-of-grammar rejected: " << rejected << "/" << total << "\n";
  EXPECT_GE(static_cast<double>(rejected) / total, 0.75);  // 11 of these 14; 90.4 % on the full set (target 90 %)
}

// The grammar passes read the senone scores the phone loop logged for the same utterance: every
// decode must use its own utterance's scores only, and nothing may be left in the temp folder.
TEST(Recognizer, EachDecodeUsesItsOwnScoresAndLeavesNoFilesBehind) {
  const Samples walls = pad(speak("how high are the walls", tour_voices()[0]), 0.3, 0.3);
  const Samples palace = pad(speak("where is the rectors palace", tour_voices()[1]), 0.3, 0.3);
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("dubravka-asr-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const std::string old_tmpdir = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  {
    Recognizer rec;
    rec.set_grammar(grammar("Tour", tour_grammar()));
    const Decoded a = rec.decode(walls);
    const Decoded b = rec.decode(palace);
    std::filesystem::remove_all(tmp);  // a temp cleaner takes the folder between two utterances
    const Decoded c = rec.decode(walls);
    EXPECT_EQ(a.text, "how high are the walls");
    EXPECT_EQ(b.text, "where is the rectors palace");
    EXPECT_EQ(c.text, a.text);
    EXPECT_EQ(c.utterance_llr, a.utterance_llr);
    EXPECT_EQ(c.worst_word_llr, a.worst_word_llr);
  }
  if (old_tmpdir.empty()) ::unsetenv("TMPDIR");
  else ::setenv("TMPDIR", old_tmpdir.c_str(), 1);
  std::error_code ec;
  EXPECT_TRUE(!std::filesystem::exists(tmp, ec) || std::filesystem::is_empty(tmp, ec)) << tmp;
  std::filesystem::remove_all(tmp, ec);
}

// A crashed recognizer's score folder (its process gone) is removed by the next one; a live one's is not.
TEST(Recognizer, RemovesTheScoreFoldersOfProcessesThatAreGone) {
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("dubravka-asr-stale-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  long pid_max = 4194304;
  std::ifstream("/proc/sys/kernel/pid_max") >> pid_max;
  const auto dead = tmp / ("dubravka-asr-" + std::to_string(pid_max + 1) + "-AbC123");  // no such process
  const auto alive = tmp / ("dubravka-asr-" + std::to_string(::getppid()) + "-XyZ789");
  const auto other = tmp / "dubravka-asr-notapid";
  for (const auto& d : {dead, alive, other}) {
    std::filesystem::create_directories(d);
    std::ofstream(d / "scores") << "x";
  }
  const std::string old_tmpdir = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  std::size_t folders_meanwhile = 0;
  {
    Recognizer rec;
    for (auto& e : std::filesystem::directory_iterator(tmp)) folders_meanwhile += e.is_directory();
  }
  if (old_tmpdir.empty()) ::unsetenv("TMPDIR");
  else ::setenv("TMPDIR", old_tmpdir.c_str(), 1);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive / "scores"));
  EXPECT_TRUE(std::filesystem::exists(other / "scores"));
  EXPECT_EQ(folders_meanwhile, 3u);  // the live and foreign ones, and the recognizer's own
  std::filesystem::remove_all(tmp);
}

// A kiosk whose temp folder is missing or read-only still recognizes: the scores go to another folder.
TEST(Recognizer, WorksWhenTheTempFolderCannotBeWritten) {
  const std::string old_tmpdir = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "";
  ::setenv("TMPDIR", "/proc", 1);  // a folder nobody can create anything in, root included
  std::optional<Recognizer> rec;
  EXPECT_NO_THROW(rec.emplace());
  if (old_tmpdir.empty()) ::unsetenv("TMPDIR");
  else ::setenv("TMPDIR", old_tmpdir.c_str(), 1);
  ASSERT_TRUE(rec.has_value());
  rec->set_grammar(grammar("Tour", tour_grammar()));
  EXPECT_EQ(rec->decode(pad(speak("how high are the walls", tour_voices()[0]), 0.3, 0.3)).text, "how high are the walls");
}

// A long sentence outside the grammar that the search fits as one short phrase, giving the rest of
// the speech to its noise fillers ("my children are hungry and tired" came out "sorry").
TEST(Recognizer, ASentenceHeardAsAShortPhraseAndNoiseIsRejected) {
  const Samples children = speak("my children are hungry and tired", tour_voices()[0]);
  const Samples photo = speak("let us take a photograph together", tour_voices()[0]);
  RecognizerOptions without_rule;
  without_rule.max_speech_left_out = 1e9;
  // This clean audio is heard better over the recognizer's noise floor, which then rejects both without
  // the rule too; the rule is shown on the audio as it was decoded before the floor.
  without_rule.noise_floor_db = 0;
  Recognizer lenient(without_rule);
  lenient.set_grammar(grammar("Tour", tour_grammar()));
  EXPECT_TRUE(recognize(lenient, children).has_value());  // what the rule is there for
  EXPECT_TRUE(recognize(lenient, photo).has_value());
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("Tour", tour_grammar()));
  EXPECT_EQ(recognize(rec, children), std::nullopt);
  EXPECT_EQ(recognize(rec, photo), std::nullopt);
}

// "Umm" and a short pause before the question: the hesitation is left to the fillers, but it is set
// apart from the words by the pause, so it is not taken for speech the grammar failed to explain.
TEST(Recognizer, AHesitationBeforeTheQuestionIsNotHeldAgainstIt) {
  Samples audio = trim(speak("umm", tour_voices()[0]));
  audio.resize(audio.size() + 1600, 0);  // 0.1 s
  const Samples question = trim(speak("where is the cathedral", tour_voices()[0]));
  audio.insert(audio.end(), question.begin(), question.end());
  Recognizer& rec = shared_recognizer();
  rec.set_grammar(grammar("t", "#JSGF V1.0;\ngrammar t;\npublic <s> = where is the cathedral | how high are the walls | yes | no;\n"));
  EXPECT_EQ(recognize(rec, audio), "where is the cathedral");
  EXPECT_EQ(recognize(rec, question), "where is the cathedral");
}
