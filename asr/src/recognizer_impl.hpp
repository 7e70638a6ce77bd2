#pragma once
// The recognizer's state, shared by recognizer.cpp, recognizer_decode.cpp and recognizer_lm.cpp (the
// language-model pass and its N-best list). Includes pocketsphinx: only for those three files (its
// `int64` clashes with OpenCV's).
#include <pocketsphinx.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "dubravka/asr/pronunciation.hpp"
#include "dubravka/asr/recognizer.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "language_model.hpp"
#include "recognizer_support.hpp"

namespace dubravka::asr {
namespace detail {

// What sphinxbase reported on this thread since the last call (recognizer.cpp).
std::string take_errors();

// Most HMMs a frame a search keeps (-maxhmmpf): fixed sentences, and the costlier word loops.
constexpr int kSentenceMaxHmms = 3000;
constexpr int kWordLoopMaxHmms = 1000;

struct Pass {
  std::string search;  // pocketsphinx search name
  double factor = 1.0;
  const char* label = "closed";
  int max_hmms = kSentenceMaxHmms;  // -maxhmmpf while this pass is searched
};

}  // namespace detail

using namespace detail;

struct Recognizer::Impl {
  RecognizerOptions options;
  ps_decoder_t* ps = nullptr;        // grammars and keywords, searched on the phone loop's scores
  ps_decoder_t* phone_ps = nullptr;  // the phone loop; computes the senone scores and logs them
  std::filesystem::path score_dir;   // where phone_ps logs each utterance's senone scores
  std::filesystem::path model;
  std::string grammar_name;
  bool has_grammar = false;
  std::vector<Pass> passes;
  std::string kws_search;
  bool open_vocabulary = false;    // the grammar in force has sentences (a language-model pass)
  std::set<std::string> anchors;   // words an accepted language-model hypothesis must contain one of
  std::set<std::string> fixed_sentences;  // the sentences without a wildcard: accepted whole
  std::vector<CommonWord> general; // common words with a pronunciation (built on first use)
  bool has_lm = false;
  int generation = 0;
  // Each distinct grammar's searches, made once: pocketsphinx 5prealpha never frees what
  // ps_set_jsgf_string parsed (about 33 KB a grammar), and a kiosk goes back and forth between a few
  // dialogue states all day (the tour has four). Bounded: past kMaxPrepared the least recently used goes.
  struct Prepared {
    std::vector<Pass> passes;
    std::string kws;
    std::set<std::string> anchors;
    std::uint64_t used = 0;
  };
  static constexpr std::size_t kMaxPrepared = 8;
  std::map<std::string, Prepared> prepared;
  std::string current;  // the key of the grammar in force
  std::uint64_t uses = 0;
  std::vector<std::pair<std::string, std::string>> added;
  std::multimap<std::string, std::string> extra;

  ~Impl() {
    if (ps) ps_free(ps);
    if (phone_ps) ps_free(phone_ps);
    std::error_code ec;
    if (!score_dir.empty()) std::filesystem::remove_all(score_dir, ec);
  }

  // The phone loop on the audio itself. A fresh stream (frame numbers from 0) and the whole utterance
  // at once, so that cepstral mean normalisation uses this utterance alone: every decode is
  // independent of the ones before. Returns the senone score log of this utterance.
  std::vector<Segment> run_phone_loop(std::span<const std::int16_t> samples, std::filesystem::path* scores) {
    std::error_code ec;
    std::filesystem::create_directories(score_dir, ec);  // again, should a temp cleaner have taken it
    for (auto& e : std::filesystem::directory_iterator(score_dir, ec)) std::filesystem::remove(e.path(), ec);
    const double t0 = thread_cpu_seconds();
    select(phone_ps, "_phone");
    ps_start_utt(phone_ps);
    ps_process_raw(phone_ps, samples.data(), samples.size(), FALSE, TRUE);
    ps_end_utt(phone_ps);
    if (std::getenv("DUBRAVKA_ASR_DEBUG")) std::fprintf(stderr, "_phone: %.1f ms CPU\n", (thread_cpu_seconds() - t0) * 1e3);
    scores->clear();
    for (auto& e : std::filesystem::directory_iterator(score_dir, ec)) *scores = e.path();
    return segments(phone_ps, "_phone", nullptr);
  }

  // A grammar, keyword or language-model search over senone scores already computed: the scores are
  // the same for every search (all senones, one reference), so they are computed once per utterance.
  // pocketsphinx reads -maxhmmpf from the shared configuration when a search runs, not when it is
  // created, so the cap of each pass is set here.
  std::vector<Segment> run(const std::string& search, std::FILE* scores, std::string* hyp_out, int max_hmms = kSentenceMaxHmms) {
    const double t0 = thread_cpu_seconds();
    cmd_ln_set_int32_r(ps_get_config(ps), "-maxhmmpf", max_hmms);
    select(ps, search);
    std::rewind(scores);
    ps_decode_senscr(ps, scores);
    if (std::getenv("DUBRAVKA_ASR_DEBUG")) std::fprintf(stderr, "%s: %.1f ms CPU\n", search.c_str(), (thread_cpu_seconds() - t0) * 1e3);
    return segments(ps, search, hyp_out);
  }

  static void select(ps_decoder_t* decoder, const std::string& search) {
    if (ps_set_search(decoder, search.c_str()) < 0) throw std::runtime_error("pocketsphinx: no search '" + search + "': " + take_errors());
    ps_start_stream(decoder);
  }

  static std::vector<Segment> segments(ps_decoder_t* ps, const std::string& search, std::string* hyp_out) {
    std::vector<Segment> segs;
    int32 score = 0;
    const char* hyp = ps_get_hyp(ps, &score);
    if (hyp_out) *hyp_out = hyp ? hyp : "";
    if (!hyp) return segs;
    for (ps_seg_t* s = ps_seg_iter(ps); s; s = ps_seg_next(s)) {
      Segment g;
      g.word = ps_seg_word(s);
      ps_seg_frames(s, &g.start, &g.end);
      int32 ascr = 0, lscr = 0, lback = 0;
      ps_seg_prob(s, &ascr, &lscr, &lback);
      g.ascr = ascr;
      if (g.end >= g.start) segs.push_back(std::move(g));
    }
    if (std::getenv("DUBRAVKA_ASR_DEBUG")) {
      std::fprintf(stderr, "%s: %s\n  ", search.c_str(), hyp);
      for (auto& g : segs) std::fprintf(stderr, "[%s %d-%d %.0f] ", g.word.c_str(), g.start, g.end, g.ascr);
      std::fprintf(stderr, "\n");
    }
    return segs;
  }

  // A known word keeps cmudict's pronunciations and gets the project dictionary's as variants
  // (British vowels, non-rhotic endings); a word cmudict lacks comes from the project dictionary or,
  // failing that, from espeak-ng's rules.
  void add_word(const std::string& word) {
    std::set<std::string> known;
    for (int i = 1;; ++i) {
      char* p = ps_lookup_word(ps, (i == 1 ? word : word + "(" + std::to_string(i) + ")").c_str());
      if (!p) break;
      known.insert(p);
      ckd_free(p);
    }
    std::vector<std::string> prons;
    auto range = extra.equal_range(word);
    for (auto it = range.first; it != range.second; ++it)
      if (!known.count(it->second)) prons.push_back(it->second);
    if (known.empty() && prons.empty()) {
      std::string guess = guess_pronunciation(word);
      if (!guess.empty()) prons.push_back(guess);
    }
    if (known.empty() && prons.empty()) throw InputError(Diagnostic{"grammar", 0, 0, "no pronunciation for the word '" + word + "'"});
    std::size_t n = known.size();
    for (auto& pron : prons) {
      const std::string name = ++n == 1 ? word : word + "(" + std::to_string(n) + ")";
      if (ps_add_word(ps, name.c_str(), pron.c_str(), FALSE) < 0)
        throw InputError(Diagnostic{"grammar", 0, 0, "cannot add '" + word + "' (" + pron + ") to the dictionary: " + take_errors()});
      added.emplace_back(word, pron);
    }
  }
};

namespace detail {

// The open-vocabulary pass: a bigram built from the state's sentences and the general model's
// commonest words (language_model.hpp), as a pocketsphinx n-gram search named `search`.
void add_language_model(Recognizer::Impl& d, const std::string& search, const std::vector<std::string>& sentences,
                        const std::filesystem::path& source, std::set<std::string>* anchors);

// ps_set_jsgf_string without its leak (recognizer_lm.cpp); < 0 when pocketsphinx refused the grammar.
int set_jsgf(ps_decoder_t* ps, const std::string& name, const std::string& text);

// After the language-model search: the distinct word sequences of its lattice, best first (A*,
// ps_nbest; at most `max_paths` paths looked at), fillers left out. The lattice has no acoustic score
// per word (pocketsphinx leaves them 0), so a caller that needs them aligns a sequence (align_words).
std::vector<std::string> lm_nbest(Recognizer::Impl& d, std::size_t max_alternatives, int max_paths);
// `words` as the one sentence of a grammar, searched on this utterance's senone scores: its
// segments with their acoustic scores, or none when it cannot be searched.
std::vector<Segment> align_words(Recognizer::Impl& d, const std::string& words, std::FILE* scores);

}  // namespace detail
}  // namespace dubravka::asr
