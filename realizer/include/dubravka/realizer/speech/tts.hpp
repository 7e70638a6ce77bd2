#pragma once
// Text to speech with espeak-ng (issue 5). espeak-ng is one process-global engine, so there is exactly
// one Tts (Tts::instance()); every call takes its lock, which makes it safe from any thread (calls run
// one after another). Synthesis goes to a buffer with word, phoneme, sentence and SSML <mark> events.
//
// espeak quirks handled here: a <mark> right after a sentence end gives no event (its time is taken from
// the next word); text positions are 1-based code points that count SSML tags (words are mapped back to
// the caller's tokens through their offsets in the text actually sent); word lengths may include
// punctuation; word starts are given but not ends (an end is the start of the pause that follows the
// word's last phoneme, else the next word's start, trimmed to where the sound ends).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dubravka/realizer/bml_document.hpp"

namespace dubravka::realizer::speech {

// A character's voice. `name` is an espeak-ng voice ("en+f3", "en-us+f2", "hr", ...).
struct Voice {
  std::string name = "en+f3";  // Dubravka: English, female variant 3
  int rate = 175;              // words per minute, 80..450
  int pitch = 50;              // 0..100
  int volume = 100;            // 0..200
  int range = 50;              // pitch range 0..100
  bool operator==(const Voice&) const = default;
};

struct SynthWord {
  std::size_t token = 0;   // index into the caller's tokens (the text split at blanks)
  std::string text;        // the token as given
  double start = 0;        // seconds from the start of the audio
  double end = 0;
  bool spoken = true;      // false: espeak said nothing for it (e.g. "--"); start == end == next start
};

struct SynthPhoneme {
  std::string name;        // espeak mnemonic ("p", "aI", "_:" for a pause)
  double start = 0, end = 0;
  int word = -1;           // index into Synthesis::words, -1 in pauses between words
};

struct SynthMark {
  std::string name;
  double time = 0;
  bool from_event = true;  // false: espeak gave no event (mark after a sentence end); derived from the words
};

struct Synthesis {
  int sample_rate = 22050;
  std::vector<std::int16_t> samples;
  std::vector<SynthWord> words;        // one per token, in order
  std::vector<SynthPhoneme> phonemes;
  std::vector<double> sentence_starts;
  std::vector<SynthMark> marks;
  std::vector<std::string> warnings;   // unknown voice, SSML errors, ...
  std::string error;                   // why nothing (or not all) could be synthesized; empty: it was
  Voice voice;                         // the voice actually used

  double duration() const { return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0; }
  std::vector<double> word_starts() const;
  const SynthMark* mark(const std::string& name) const;
};

// Called with each block of samples as it is made; return false to stop synthesis.
using AudioChunk = std::function<bool(const std::int16_t* samples, std::size_t count)>;

class Tts {
 public:
  static Tts& instance();  // initialises espeak-ng on first use
  Tts(const Tts&) = delete;
  Tts& operator=(const Tts&) = delete;

  bool available() const { return sample_rate_ > 0; }
  int sample_rate() const { return sample_rate_; }
  const std::string& init_error() const { return init_error_; }

  // Plain text, split at blanks into tokens (one SynthWord each).
  Synthesis say(const std::string& text, const Voice& voice = {}, const AudioChunk& chunk = {});
  // SSML (<speak> root optional). Checked first: on an XML error a warning says where, and the text
  // with its tags removed is spoken instead. Tokens are the blank-separated words outside tags.
  Synthesis say_ssml(const std::string& ssml, const Voice& voice = {}, const AudioChunk& chunk = {});
  // BML speech: tokens as the parser split them, with <sync> marks before token `word_index`.
  Synthesis say_words(const std::vector<std::string>& words, const std::vector<SpeechMark>& marks,
                      const Voice& voice = {}, const AudioChunk& chunk = {});

  // espeak-ng's own text-to-phoneme for each token alone, in `voice` (the word-timing network's input):
  // ASCII mnemonics with stress marks, '_' between phonemes, ' ' between the words a token is read as
  // ("1516" is four). No audio is made; the shared engine's lock is taken once for all the tokens.
  std::vector<std::string> phonemes(const std::vector<std::string>& tokens, const std::string& voice);
  // The tokens read together as one text, as espeak-ng says them: its phonemes in context (a word's
  // stress within the clause, "the" before a vowel, words run together) and its pauses inside clauses
  // (before "and", "which"...: a dictionary flag); '|' between phonemes, ' ' between words, clause after
  // clause. TimingNetwork::phonemes_in_context() gives each token its part.
  std::string phoneme_stream(const std::vector<std::string>& tokens, const std::string& voice);

  // Installed espeak-ng voices (file identifiers such as "gmw/en", and their language names).
  std::vector<std::string> voices();
  bool has_voice(const std::string& name);

 private:
  Tts();
  struct Piece {
    std::string text;        // what is sent
    bool ssml = false;
    std::vector<std::size_t> token_offsets;  // code-point offset (0-based) of each token in `text`
    std::vector<std::string> tokens;
    std::vector<std::pair<std::string, std::size_t>> marks;  // mark name, token index it precedes
  };
  Synthesis run(const Piece& piece, const Voice& voice, const AudioChunk& chunk);
  bool apply_voice(const Voice& voice, Synthesis& out);

  int sample_rate_ = 0;
  std::string init_error_;
  std::optional<Voice> current_;
};

// Warnings a voice would give (unknown name, rate/pitch/volume out of range); empty when it is fine.
std::vector<std::string> check_voice(const Voice& voice);

}  // namespace dubravka::realizer::speech
