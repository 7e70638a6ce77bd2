// Issue 18: open-vocabulary recognition where the script has wildcards, non-speech rejection, and
// the kiosk's recognition for a dialogue state outside the kiosk (kiosk::state_recognition).
#include <gtest/gtest.h>

#include <malloc.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "dubravka/asr/audio.hpp"
#include "dubravka/asr/jsgf.hpp"
#include "dubravka/asr/listener.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/kiosk/state_recognition.hpp"
#include "nonspeech.hpp"
#include "speech_corpus.hpp"

using namespace dubravka;
using namespace dubravka::asr;
using namespace dubravka::asr::testing;

namespace {

const std::string kScript = std::string(DUBRAVKA_TEST_DATA) + "/../../scripts/dubrovnik.aiml";

std::set<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::set<std::string> out;
  std::string w;
  while (in >> w) out.insert(w);
  return out;
}

std::string heard(Listener& listener, const Samples& audio) {
  std::string text;
  for (auto& d : listener.listen(audio))
    if (d.recognized) text += (text.empty() ? "" : " ") + d.text;
  return text;
}

Samples question(const std::string& text, const Voice& voice = {"en-us", 150, 50}) {
  return pad_in_noise(trim(speak(text, voice)), 0.6, 0.8, 30, 7);
}

}  // namespace

TEST(OpenVocabulary, TheTourStatesGrammarCarriesItsSentences) {
  auto g = kiosk::state_recognition(kScript, "Tour");
  EXPECT_EQ(g.name, "Tour");
  ASSERT_FALSE(g.sentences.empty());
  std::set<std::string> s(g.sentences.begin(), g.sentences.end());
  EXPECT_TRUE(s.count("where * cable car")) << "the wildcard of WHERE * CABLE CAR is kept as *";
  EXPECT_TRUE(s.count("how long are the walls"));
  EXPECT_FALSE(s.count("*")) << "the catch-all says nothing about what visitors say";
}

// The tour's script has grown to hold "get" and "ticket" in patterns of their own, so the question no
// longer shows words the grammar lacks; it shows the wildcard question heard in its ordinary words.
TEST(OpenVocabulary, AWildcardQuestionIsHeardInItsOrdinaryWords) {
  const auto g = kiosk::state_recognition(kScript, "Tour");
  Listener listener;
  listener.set_grammar(g);
  const std::string text = heard(listener, question("where can i get a ticket for the cable car"));
  auto w = words(text);
  EXPECT_TRUE(w.count("get")) << text;
  EXPECT_TRUE(w.count("ticket") || w.count("tickets")) << text;
}

TEST(OpenVocabulary, FixedQuestionsKeepTheirSentenceWithConfidences) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  auto result = listener.listen(question("how long are the walls"));
  ASSERT_EQ(result.size(), 1u);
  EXPECT_TRUE(result[0].recognized);
  EXPECT_EQ(result[0].text, "how long are the walls");
  EXPECT_EQ(result[0].pass, "closed");
  ASSERT_EQ(result[0].words.size(), 5u);
  for (auto& w : result[0].words) EXPECT_GT(w.confidence, 0.0);
}

TEST(NonSpeech, AGeneratedSubsetIsNotRecognized) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  int recognized = 0;
  std::string what;
  for (auto& s : non_speech_sounds(2)) {  // two of each kind: 14 sounds
    const std::string text = heard(listener, s.samples);
    if (!text.empty()) ++recognized, what += s.name + " as '" + text + "'; ";
  }
  EXPECT_EQ(recognized, 0) << what;
}

TEST(NonSpeech, TheSyntheticSessionsVoicedSignalIsNotRecognized) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  for (const char* mic : {"mic_left.wav", "mic_right.wav"}) {
    auto audio = load_wav(std::string(DUBRAVKA_TEST_DATA) + "/../recorded_sessions/synthetic_two_visitors/" + mic);
    auto results = listener.listen(audio.samples);
    EXPECT_GE(results.size(), 1u) << mic << ": the endpointer still hears it as sound";
    for (auto& d : results) EXPECT_FALSE(d.recognized) << mic << ": heard as '" << d.text << "'";
  }
}

TEST(StateRecognition, BadStatesAndContextsAreNamed) {
  try {
    kiosk::state_recognition(kScript, "Nowhere");
    FAIL() << "no such state";
  } catch (const InputError& e) {
    const std::string m = e.diagnostics().front().to_string();
    EXPECT_NE(m.find("Nowhere"), std::string::npos) << m;
    EXPECT_NE(m.find("FirstTime"), std::string::npos) << "the states are listed: " << m;
  }
  EXPECT_THROW(kiosk::state_recognition(kScript, "Choice", {"left: yes"}), InputError);  // then in Tour
  EXPECT_THROW(kiosk::state_recognition(kScript, "Tour", {"left yes"}), InputError);     // not a chat line
  auto g = kiosk::state_recognition(kScript, "Tour", {"left: yes"});
  // the tour's first sight opens the walls' topic: "where" questions about them are heard there
  EXPECT_NE(g.jsgf.find("where <word>+"), std::string::npos);
}

// A kiosk goes back and forth between its dialogue states all day: each distinct grammar becomes
// pocketsphinx searches once (pocketsphinx 5prealpha never frees a JSGF grammar it parsed, ~33 KB each),
// and coming back to a state decodes as the first time.
TEST(OpenVocabulary, GoingBackToAStateReusesItsSearchesAndHearsTheSame) {
  const auto tour = kiosk::state_recognition(kScript, "Tour");
  const auto first_time = kiosk::state_recognition(kScript, "FirstTime");
  Listener listener;
  listener.set_grammar(tour);
  const Samples audio = question("how long are the walls");
  const std::string first = heard(listener, audio);
  listener.set_grammar(first_time);
  listener.set_grammar(tour);
  const std::size_t before = mallinfo2().uordblks;
  for (int i = 0; i < 40; ++i) {
    listener.set_grammar(first_time);
    listener.set_grammar(tour);
  }
  const std::size_t after = mallinfo2().uordblks;
  EXPECT_LT(after, before + 256 * 1024) << "80 grammar changes kept " << (after - before) / 1024 << " KB";
  EXPECT_EQ(heard(listener, audio), first);
}

// The language model's words lie on the utterance's own frames: pocketsphinx's n-gram search, searching
// the logged senone scores, stretched them over three times the utterance with its phone-loop lookahead
// (-pl_window), so "are you a robot", heard right, failed the left-out test (0.41 s) and was rejected.
TEST(OpenVocabulary, TheLanguageModelsWordsLieOnTheUtterancesFrames) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  const auto results = listener.listen(question("are you a robot"));
  ASSERT_EQ(results.size(), 1u);
  bool seen = false;
  for (auto& a : results[0].attempts) {
    if (a.pass != "lm") continue;
    seen = true;
    EXPECT_EQ(a.text, "are you a robot");
    EXPECT_LT(a.speech_left_out, 0.1) << a.text;
    EXPECT_TRUE(a.accepted) << a.text << " " << a.utterance_llr << "/" << a.worst_word_llr << "/" << a.whole_llr;
  }
  EXPECT_TRUE(seen) << "the language model is searched on every utterance of an open-vocabulary state";
}

// The language model's lattice read back: its other readings that hold a script word are aligned on
// the audio and tested; those that pass go on as alternatives for the dialogue to choose from ("how
// old is this town" heard as "how old is the stone", the right words second). Without it, none.
TEST(OpenVocabulary, TheLanguageModelsOtherReadingsGoOnAsAlternatives) {
  RecognizerOptions on, off;
  on.lm_alternatives = 3;  // off by default (asr/README.md)
  off.lm_alternatives = 0;
  // The lattice the alternatives come from, as wide as pocketsphinx makes it (the default beams since
  // asr11 prune "how old is this town" out of it).
  for (auto* o : {&on, &off}) {
    o->lm_wbeam = o->lm_lponlybeam = 7e-29;
    o->lm_lpbeam = 1e-40;
    o->lm_max_wpf = -1;
  }
  Listener with({}, on), without({}, off);
  with.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  without.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  const Samples audio = question("how old is this town");
  const auto a = with.listen(audio), b = without.listen(audio);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_TRUE(a[0].recognized);
  EXPECT_EQ(a[0].text, b[0].text) << "the best reading that passes is heard either way";
  const auto& alts = a[0].alternatives;
  EXPECT_NE(std::find(alts.begin(), alts.end(), "how old is this town"), alts.end()) << ::testing::PrintToString(alts);
  EXPECT_LE(alts.size(), 3u);
  for (auto& x : alts) EXPECT_NE(x, a[0].text);
  EXPECT_TRUE(b[0].alternatives.empty());
}

// espeak-ng's clean audio in digital silence (as `eval-dialogue --spoken` and a noise-suppressing
// microphone give it) has spectral bands with no energy at all, whose log energies dominated the
// cepstrum: the acoustic model heard a second of "tell me about the cable car" as silence. The
// recognizer brings such audio up to a noise floor under its loud blocks (noise_floor_db) first.
TEST(OpenVocabulary, CleanSynthesizedSpeechIsHeardOverTheRecognizersOwnNoiseFloor) {
  RecognizerOptions without;
  without.noise_floor_db = 0;
  Listener with_floor, clean({}, without);
  with_floor.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  clean.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  int heard_with = 0, heard_without = 0;
  for (const std::string q : {"tell me about the cable car", "how long is the cable car ride", "when was the fountain built"}) {
    const Samples audio = pad(trim(speak(q, {"en-us", 175, 50})), 0.5, 0.5);
    const auto w = words(heard(with_floor, audio)), c = words(heard(clean, audio));
    heard_with += w.count("cable") || w.count("fountain");
    heard_without += c.count("cable") || c.count("fountain");
  }
  EXPECT_GE(heard_with, 2);
  EXPECT_LE(heard_without, 1);
}

namespace {

// A visitor's own microphone track of a recorded session, cut at one of her lines.
Samples session_cut(const std::string& session, const std::string& mic, double from_s, double seconds) {
  auto audio = load_wav(std::string(DUBRAVKA_TEST_DATA) + "/../recorded_sessions/" + session + "/" + mic);
  const auto a = static_cast<std::size_t>(from_s * kSampleRate), n = static_cast<std::size_t>(seconds * kSampleRate);
  EXPECT_LE(a + n, audio.samples.size()) << session << "/" << mic;
  return Samples(audio.samples.begin() + static_cast<std::ptrdiff_t>(a), audio.samples.begin() + static_cast<std::ptrdiff_t>(std::min(a + n, audio.samples.size())));
}

}  // namespace

// "No, I have been here before" (question_repeat's Scottish voice, tour_two_visitors' en+m3) in the
// FirstTime state, whose script has NO * and I HAVE BEEN HERE BEFORE: the closed sentences held
// neither whole ("who was the rector" fitted it, rejected) and the language model heard common words
// ("go onto been here before"). The pair of fixed sentences is one closed alternative now.
TEST(OpenVocabulary, AFixedSentenceFollowedByAnotherIsHeardWhereTheScriptTakesTheFirstAndMore) {
  RecognizerOptions off;
  off.sentence_pairs = 0;
  Listener pairs, no_pairs({}, off);
  pairs.set_grammar(kiosk::state_recognition(kScript, "FirstTime"));
  no_pairs.set_grammar(kiosk::state_recognition(kScript, "FirstTime"));
  for (const auto& [session, mic] : {std::pair{"question_repeat", "mic_right.wav"}, std::pair{"tour_two_visitors", "mic_right.wav"}}) {
    const Samples audio = session_cut(session, mic, 29.7, 4.5);
    EXPECT_EQ(heard(pairs, audio), "no i have been here before") << session;
    EXPECT_NE(heard(no_pairs, audio), "no i have been here before") << session << ": heard so without the pairs";
  }
  // history_after_offer's "No, I was here last year." (en-us+m2): fitted as "who was the rector" while
  // the script took its tail only through NO *; I WAS HERE LAST YEAR is a fixed sentence now (kiosk12).
  EXPECT_EQ(heard(pairs, session_cut("history_after_offer", "mic_right.wav", 15.0, 4.0)), "no i was here last year");
  // A short answer stays itself: in the closed grammar the pairs took passer_behind's "Yes, it is."
  // away ("yes" and its silence pruned for "yes" and a longer tail; nothing heard).
  EXPECT_EQ(heard(pairs, session_cut("passer_behind", "mic_left.wav", 28.0, 3.0)), "yes");
}

// "No, thanks" in a low voice (en+m3, pitch 30: about 75 Hz, gliding down): on the pre-emphasised
// signal its period drifted by a cycle of the high harmonics within the 32 ms window, 7 of its 48 loud
// frames counted as voiced (under the 15 % the non-speech test asks) and it was ignored as a sound.
TEST(NonSpeech, ALowVoicesShortAnswerIsSpeech) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "FirstTime"));
  const auto results = listener.listen(session_cut("turned_away_stays", "mic_left.wav", 44.5, 3.0));
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].non_speech) << "voiced " << results[0].voiced_fraction;
  EXPECT_GE(results[0].voiced_fraction, 0.2);
  EXPECT_TRUE(results[0].recognized);
}

// Slow or accented speech changes its spectral shape less than espeak-ng's usual voices (1.27-1.8 dB
// between frames 20 ms apart, under the 1.8 dB asked of a sound): midstop_questions' Caribbean voice
// asking hesitantly "Um... how much is, er, a ticket for the walls?" at 130 words/min (1.77 dB) was
// ignored as a tone; so were 16 of 120 espeak-ng utterances of five voices at 120-165 words/min. Its fricatives (hiss, which tones and held notes have none of) now let a lower
// change pass; the generated tones and music are still rejected (asr_open_eval --nonspeech).
TEST(NonSpeech, SlowOrAccentedSpeechWithFricativesIsSpeech) {
  Listener listener;
  listener.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  for (auto [start, length] : {std::pair{61.5, 6.0}}) {
    const auto results = listener.listen(session_cut("midstop_questions", "mic_left.wav", start, length));
    ASSERT_EQ(results.size(), 1u) << start;
    EXPECT_FALSE(results[0].non_speech) << start << " s: spectral change " << results[0].spectral_change_db << " dB, hiss "
                                        << results[0].hiss_fraction;
    EXPECT_LT(results[0].spectral_change_db, 1.8) << start << " s: no longer a case of slow change";
  }
}

// A question in plain words holds no uncommon script word (no anchor), and its reading used to be
// thrown away though the script understands it. Heard now when nothing else is and the general en-us
// model finds it ordinary English. The question's own example is left out of the grammar: a visitor's
// words, not the script's.
TEST(OpenVocabulary, APlainEnglishReadingWithoutAnAnchorIsHeardWhenNothingElseIs) {
  auto g = kiosk::state_recognition(kScript, "Tour");
  const std::string said = "how big is the city today";  // "city" is among the 500 commonest words
  std::erase(g.sentences, said);
  RecognizerOptions never;
  never.lm_plain_log_prob = 0;
  Listener plain, strict({}, never);
  plain.set_grammar(g);
  strict.set_grammar(g);
  const Samples audio = question(said);
  EXPECT_EQ(heard(strict, audio), "") << "without the general model's judgement it has no anchor";
  EXPECT_EQ(heard(plain, audio), said);
}

// pocketsphinx's n-gram search takes its HMM cap (-maxhmmpf) when it is made, not when it runs, and
// the recognizer set it only before each grammar search: a state's language model kept what the last
// pass had left, 3000 for a recognizer's first grammar and `lm_max_hmms` (1000) once a language model
// had been searched. So the same question in the same state was heard differently after another
// state's speech (and the option did nothing for the first state). Now the cap is set with the model.
TEST(OpenVocabulary, TheLanguageModelsSearchDoesNotDependOnWhatWasSearchedBeforeIt) {
  const auto tour = kiosk::state_recognition(kScript, "Tour");
  // An utterance whose reading the cap changes (bench_asr's DecodeBothChannelsDialogueState).
  const Samples audio = add_noise(pad(trim(speak("is there a good restaurant near here", {"en-us+f3", 170, 60})), 0.25, 0.15), 30, 1);
  auto lm_attempt = [](const Decoded& d) {
    for (auto& a : d.attempts)
      if (a.pass == "lm") return a.text + " " + std::to_string(a.whole_llr);
    return std::string("(no language-model pass)");
  };
  Recognizer fresh;
  fresh.set_grammar(tour);
  const std::string first = lm_attempt(fresh.decode(audio));
  Recognizer after;
  after.set_grammar(kiosk::state_recognition(kScript, "FirstTime"));
  after.decode(question("no i have been here before"));
  after.set_grammar(tour);
  EXPECT_EQ(lm_attempt(after.decode(audio)), first);
}

// The language model is searched with narrower beams than pocketsphinx's and at most 20 word exits a
// frame (asr11: about 10 % of a channel's CPU, the spoken evaluation's author half unchanged), and
// still hears a question that needs the open vocabulary.
TEST(OpenVocabulary, TheLanguageModelIsSearchedWithNarrowBeamsAndStillHears) {
  const RecognizerOptions narrow;
  EXPECT_GT(narrow.lm_wbeam, 7e-29);  // pocketsphinx's -wbeam, -lpbeam, -lponlybeam
  EXPECT_GT(narrow.lm_lpbeam, 1e-40);
  EXPECT_GT(narrow.lm_lponlybeam, 7e-29);
  EXPECT_GT(narrow.lm_max_wpf, 0.0);  // -1: every word exit
  Recognizer r(narrow);
  r.set_grammar(kiosk::state_recognition(kScript, "Tour"));
  std::string text;
  for (auto& a : r.decode(question("how can i get up on the walls")).attempts)
    if (a.pass == "lm") text = a.text;
  EXPECT_EQ(text, "how can i get up on the walls");
}
