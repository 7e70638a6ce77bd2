#pragma once
// Whole-utterance recognition with pocketsphinx (en-us), constrained by the grammar and/or keyword
// list the dialogue sends for its current state, with out-of-grammar rejection.
//
// One Recognizer holds one pocketsphinx decoder: use one per channel (a decoder is not thread-safe).
// This header includes no pocketsphinx header (they clash with OpenCV's); only recognizer.cpp does.
//
// Decoding an utterance:
//  1. the grammar's closed part (alternatives without `+`/`*`), when it has one;
//  2. when it has repetitions (a word loop such as the dialogue's `<word>+`): the grammar with each
//     repetition bounded to two (JsgfGrammar::bounded), with a stricter acceptance; the unbounded
//     grammar only when `unbounded_pass` is set (slow, and it fits unrelated speech word by word);
//  3. the keyword list, when there is one (keywords spot inside free speech);
//  and otherwise: unrecognized. A grammar hypothesis is accepted when its acoustic score is close
//  enough to that of an unconstrained phone loop decoded on the same audio, for the utterance as a
//  whole and for its worst word (a log-likelihood-ratio test): speech the grammar cannot produce is
//  flagged as unrecognized instead of being forced onto the nearest sentence.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dubravka/core/speech_messages.hpp"

namespace dubravka::asr {

struct RecognizerOptions {
  std::filesystem::path model_dir;      // holds en-us/, cmudict-en-us.dict, en-us-phone.lm.bin; "" = Debian's
  std::filesystem::path extra_dictionary;  // "" = the project's asr/data/dubravka.dict
  // Acceptance: per-frame log-likelihood ratio (phone loop minus grammar path, pocketsphinx score
  // units) for the utterance and for its worst word; larger means a worse fit.
  double max_utterance_llr = 48.0;
  double max_word_llr = 110.0;
  double max_whole_llr = 40.0;          // the same over the whole utterance, fillers included
  double open_factor = 0.5;             // thresholds for the word-loop passes are multiplied by this
  // Speech (within 12 dB of the utterance's peak level) that the search gave to silence and noise
  // fillers instead of words: a long sentence heard as "bye" plus noise. Seconds; not scaled.
  double max_speech_left_out = 0.25;
  // Word insertion penalties. A fixed sentence pays per word, so a heavy penalty makes the search
  // prefer short sentences and lose long ones to silence ("walls" for "how long are the walls");
  // in a word loop it stops strings of short words from covering unrelated speech.
  double sentence_wip = 0.65;
  double word_loop_wip = 1e-3;
  // Open vocabulary (a grammar with sentences): a bigram from the sentences interpolated with the
  // commonest words of the general en-us model, searched instead of the bounded word loop.
  std::size_t common_words = 3000;      // general words in the language model's vocabulary
  double lm_script_bigram = 0.7;        // the script's bigram share after one of its words
  double lm_script_unigram = 0.5;       // the script's words' share of the unigram distribution
  double lm_factor = 1.0;               // thresholds for the language-model pass are multiplied by this
  double lm_wip = 0.2;                  // its word insertion penalty
  double lm_weight = 6.5;               // its language weight in the first pass (pocketsphinx -lw)
  double lm_flat_weight = 8.5;          // ... and in the second, whose words are heard (-fwdflatlw)
  // An accepted language-model hypothesis holds at least one word of the sentences that is not among
  // this many commonest words ("walls", "ticket", "goodbye"): "and it was the" answers nothing.
  double lm_anchor_rank = 500;
  // ... unless it is plain English that nothing else explains: when no pass was accepted, a reading
  // that failed only for holding no anchor ("where can i change money", "how big is the city today",
  // "hi there") is heard when its mean natural log-probability per word under the general en-us
  // trigram model is at least this (word salad such as "which think products not did the": -7.3).
  // 0 = never. Author half, en-us, without own examples: off 73.2 / 23.2 / 3.6 %, -4.5 75.0 / 21.4 /
  // 3.6 %, -5 75.6 / 20.2 / 4.2 % (in scope appropriate / clarification / wrong); none answered as a topic.
  double lm_plain_log_prob = -4.5;
  double lm_max_speech_left_out = 0.25;  // 0.5 made question_repeat's "please repeat" utterance heard
  // A language-model hypothesis needs this SpeechLikeness::hiss_fraction: generated buzzes and door
  // thumps have none, nearly every spoken question some (16 of 384 author-half items had none).
  double lm_min_hiss_fraction = 0.01;
  double lm_max_hmms = 1000;            // -maxhmmpf while the language model is searched
  double lm_max_wpf = 20;               // -maxwpf of its search: word exits kept a frame (-1: all)
  // Its -wbeam, -lpbeam, -lponlybeam (0: pocketsphinx's 7e-29, 1e-40, 7e-29). Author half, en-us:
  // 1e-20 / 1e-30 / 1e-20 lost 4 of 168 answers (83.9 -> 81.5 %), 1e-24 / 1e-35 / 1e-24 none, and
  // -maxwpf 20 changed nothing; together about 10 % of a channel's CPU (bench/README.md, asr11).
  double lm_wbeam = 1e-24;
  double lm_lpbeam = 1e-35;
  double lm_lponlybeam = 1e-24;
  // The language model's lattice read back (N-best): up to `lm_alternatives` other word sequences that
  // hold an anchor (of its first `lm_nbest` distinct ones, `lm_nbest_paths` paths looked at) are
  // aligned on the audio and put to the same tests. When the best path fails, the first that passes
  // is heard; the others that pass are Decoded::alternatives (the dialogue may prefer one). Not when a
  // fixed sentence passed. 0 = off (the default): author half, en-us, 3 gave 75.0 / 16.1 / 8.9 % (off:
  // 66.7 / 25.6 / 7.7), but wrong answers rose past 8 % there and on the held-out half (58.5 / 28.2 /
  // 13.3 % against 53.3 / 38.5 / 8.2; out of scope answered 13.3 % against 6.7): see asr/README.md.
  double lm_alternatives = 0;
  double lm_nbest = 20;
  double lm_nbest_paths = 200;
  // Non-zero: look for them when the best path passes too (0: author 72.0 / 19.0 / 8.9 %).
  double lm_alternatives_always = 1;
  // Non-zero: in an open-vocabulary state, when no fixed sentence passed, a fixed sentence followed by
  // another of three words or more where the script takes the first and anything after it ("no" + "i
  // have been here before") is searched as a pass of its own ("pairs").
  double sentence_pairs = 1;
  // A fixed sentence accepted in an open-vocabulary state is refused when the language model's
  // hypothesis (other words) fits the whole utterance better than it fits, less this margin (per frame):
  // "how long are the city walls" for "how tall are the city walls", "what is the pile gate" for "what
  // is the price of the city walls". Chosen on the author half, en-us, once the language model's words
  // were scored on their own frames (-pl_window 0): margin 0 and +5 gave the same; without the rule
  // (1e9) wrong was 21.4 %, with it 8.9 %, and refusing also for a rejected hypothesis 7.7 %.
  double refuse_for_rejected_lm = 1;  // non-zero: refuse it even when the language model's hypothesis fails its own tests
  double closed_margin = 0;
  double closed_extra_words = 0;    // ... and only when the language model heard at least this many more words
  // The same for a hypothesis that failed its own tests: with 0, "hello" lost to a rejected "oh" and
  // "what is your name" to "what are the you"; a longer question fitted as a short sentence needs 2.
  double rejected_extra_words = 2;
  // Non-speech: an utterance whose spectral shape changes less than this (dB between loud frames
  // 20 ms apart) is a tone, a held note or a buzz, and is not decoded; 0 turns the test off.
  double min_spectral_change_db = 1.8;
  // ... unless it has hiss (fricatives: at least this SpeechLikeness::hiss_fraction, which tones and held
  // notes have none of): then this lower change is enough. Slow or accented speech ("Yes, it is." at
  // 120 words/min, espeak's Caribbean and West Midlands voices) changes by 1.27-1.8 dB, so 13-15 % of
  // such utterances were dropped as non-speech (bench/README.md, lead11).
  double min_spectral_change_hiss_db = 1.2;
  double speech_hiss_fraction = 0.03;
  double min_formant_change_db = 0.0;   // over wide bands 50 ms apart: a buzz with fixed formants
  double min_voiced_fraction = 0.15;
  double min_hiss_fraction = 0.0;       // SpeechLikeness::hiss_fraction: a buzz of harmonics has none
  // The two tests above apply to open-vocabulary grammars (with sentences: the kiosk's dialogue
  // states) unless this is set. On asr_eval's fixed grammars they cost in-grammar 95.3 -> 92.1 % and
  // answers 83.3 -> 52.8 % (noisy and short utterances): not yet tuned for those.
  bool non_speech_test_always = false;    // and one with fewer voiced frames (70-400 Hz pitch) of its loud ones

  // Hesitations ("um", "uh", "er", "hmm", "mm") in the language model, each with this share of the
  // general words' unigram mass, heard as fillers (hesitation_fillers.hpp); 0 = not in the model.
  double lm_hesitation_prob = 1e-2;

  bool dither = true;                   // one bit of fixed-seed noise against digital silence
  // ... or, when above 0, fixed-seed noise of this standard deviation (sample units) added before
  // decoding: a clean synthetic voice has spectral holes whose log energies dominate its cepstrum.
  double noise_floor = 0;
  // Above 0, instead: noise that brings the utterance's quiet blocks up to this many dB under its
  // loud ones, what a room's noise already does (none is added then). Chosen on the author half,
  // en-us (eval-dialogue --spoken, clean audio): off 62.5 / 30.4 / 7.1 %, 30 dB 83.3 / 11.3 / 5.4 %
  // (appropriate / clarification / wrong; asr/README.md). Only under near-digital silence (-70 dBFS).
  double noise_floor_db = 30;
  bool unbounded_pass = false;          // also try the grammar with its repetitions unbounded
  bool open_decode = false;             // decode rejected speech with the en-us language model for the log
  bool try_every_pass = false;          // evaluation: score every pass even after one accepted (Decoded::attempts)
  // Extra pocketsphinx options ("-beam", "1e-50", ...), applied after Dubravka's own (tuning only).
  std::vector<std::string> decoder_args;
};

// The thresholds that can be set by name ("closed_margin=-9": `dubravka asr` and `dubravka
// eval-dialogue --asr-option`), for measuring and for a kiosk tuned to its room. Throws
// std::invalid_argument naming the item and the known names for an unknown name or a bad number.
void set_recognizer_option(RecognizerOptions& options, const std::string& name_value);
std::vector<std::string> recognizer_option_names();

// One grammar pass's best hypothesis and its scores (for the log and for tuning the thresholds).
struct DecodeAttempt {
  std::string pass;
  std::string text;
  double utterance_llr = 0.0;
  double worst_word_llr = 0.0;
  double whole_llr = 0.0;
  double speech_left_out = 0.0;  // seconds as loud as speech that the search gave to fillers
  bool accepted = false;
};

struct Decoded {
  bool recognized = false;
  std::string text;                     // lower case, single spaces (recognized) or ""
  std::vector<RecognizedWord> words;    // times from the start of the decoded audio
  double confidence = 0.0;              // 0..1
  std::string grammar;                  // the grammar's name
  std::string pass;                     // "closed", "pairs", "bounded", "lm", "open", "keywords" or "" (rejected)
  std::string hypothesis;               // rejected: the best grammar match (or the open decode)
  double utterance_llr = 0.0;           // of the best grammar hypothesis (see RecognizerOptions)
  double worst_word_llr = 0.0;
  double spectral_change_db = 0.0;      // see RecognizerOptions::min_spectral_change_db
  double voiced_fraction = 0.0;
  double formant_change_db = 0.0;
  double hiss_fraction = 0.0;
  bool non_speech = false;              // rejected before decoding as not speech
  std::vector<DecodeAttempt> attempts;  // the grammar passes tried, in order
  std::vector<std::string> alternatives;  // other readings of the utterance, best first (see lm_alternatives)
  double audio_seconds = 0.0;
  double cpu_seconds = 0.0;             // CPU spent decoding (both decoder threads)
};

// Thrown when the acoustic model or dictionary cannot be loaded.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Recognizer {
 public:
  explicit Recognizer(RecognizerOptions options = {});  // throws ModelError
  ~Recognizer();
  Recognizer(const Recognizer&) = delete;
  Recognizer& operator=(const Recognizer&) = delete;

  // Installs what to listen for (takes effect for the next decode). Throws InputError for a bad
  // grammar or keyword list, or a word with no pronunciation; the previous grammar stays in force.
  void set_grammar(const RecognitionGrammar& grammar);
  bool has_grammar() const;
  const std::string& grammar_name() const;

  // Decodes one whole utterance (16 kHz mono).
  Decoded decode(std::span<const std::int16_t> samples);

  // Words added to the dictionary so far, with the phones used (for the log and tests).
  std::vector<std::pair<std::string, std::string>> added_words() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::asr
