// The only file that includes pocketsphinx/sphinxbase (their `int64` clashes with OpenCV's).
#include "dubravka/asr/recognizer.hpp"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <signal.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "dubravka/asr/audio.hpp"
#include "dubravka/asr/jsgf.hpp"
#include "language_model.hpp"
#include "pass_scoring.hpp"
#include "recognizer_impl.hpp"
#include "recognizer_support.hpp"
#include "speech_likeness.hpp"
#include "dubravka/asr/pronunciation.hpp"
#include "dubravka/core/diagnostic.hpp"

namespace dubravka::asr {
using namespace detail;
namespace {

// sphinxbase reports problems through one process-wide callback; each thread collects its own.
thread_local std::string sphinx_errors;

void sphinx_log(void*, err_lvl_t level, const char* fmt, ...) {
  if (level < ERR_WARN) return;
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  std::string msg(buf);
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  if (msg.empty()) return;
  if (sphinx_errors.size() < 8192) sphinx_errors += (sphinx_errors.empty() ? "" : "; ") + msg;
}

void install_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    err_set_callback(sphinx_log, nullptr);
    err_set_logfp(nullptr);  // no configuration dump on the console
  });
}

}  // namespace

std::string detail::take_errors() {
  std::string s;
  s.swap(sphinx_errors);
  return s;
}

Recognizer::Recognizer(RecognizerOptions options) : impl_(std::make_unique<Impl>()) {
  install_logging();
  impl_->options = options;
  const std::filesystem::path dir = options.model_dir.empty() ? std::filesystem::path(DUBRAVKA_POCKETSPHINX_MODEL_DIR) : options.model_dir;
  const auto hmm = dir / "en-us";
  const auto dict = dir / "cmudict-en-us.dict";
  const auto phone_lm = dir / "en-us-phone.lm.bin";
  for (const auto& p : {hmm / "mdef", hmm / "means", hmm / "feat.params", dict, phone_lm}) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      throw ModelError("pocketsphinx model incomplete: " + p.string() + " is missing (install pocketsphinx-en-us)");
  }
  impl_->model = dir;
  const auto extra = options.extra_dictionary.empty() ? project_dictionary() : options.extra_dictionary;
  std::error_code ec;
  if (std::filesystem::exists(extra, ec)) {
    try {
      impl_->extra = load_dictionary(extra);
    } catch (const InputError& e) {
      throw ModelError(std::string("bad pronunciation dictionary: ") + e.diagnostics().front().to_string());
    }
  }
  const std::string hmm_s = hmm.string(), dict_s = dict.string();
  // Whole utterances: cepstral mean from the utterance itself (-cmn current); the phone loop uses
  // context-independent phones (fast). Word insertion penalties are set per search (set_grammar).
  // -compallsen: pocketsphinx scores each frame relative to its best senone among those it computed;
  // by default only the active ones, which differ between the grammar and the phone loop, so their
  // scores would not be comparable. Computing every senone in both gives one reference and makes
  // the phone-loop test a true likelihood ratio (in noise it was off by tens of units a frame).
  // (Computed once per utterance for all searches, see below; -topn 8 gained little for 40 % more.)
  // -bestpath no: the language-model pass's words keep their forward-search scores (the lattice's best
  // path gave acoustic scores on another scale, tens of thousands a frame), which the test needs.
  // -pl_window 0: the n-gram search's phone-loop lookahead (5 frames by default) reads the senone log
  // out of step when it searches a logged utterance (ps_decode_senscr): the language model's words came
  // out stretched over three times the utterance's frames, so their likelihood tests compared them with
  // the wrong audio (random rejections: "are you a robot" heard right, 0.41 s "left out"). Without it
  // the words' frames are those of decoding the audio itself (to a frame).
  // -maxhmmpf: at most 3000 HMMs a frame (1000 in the word loops, set per pass in run()); capped so,
  // the whole evaluation gives the same figures (two or three more stray words rejected) in less time.
  std::vector<std::string> args = {"-hmm", hmm_s, "-dict", dict_s, "-samprate", "16000", "-allphone_ci", "yes",
                                    "-remove_noise", "yes", "-remove_silence", "no", "-cmn", "current",
                                    "-compallsen", "yes", "-maxhmmpf", std::to_string(kSentenceMaxHmms),
                                    "-bestpath", "no", "-pl_window", "0"};
  if (const char* env = std::getenv("DUBRAVKA_PS_ARGS")) {
    std::istringstream in(env);
    std::string a;
    while (in >> a) args.push_back(a);
  }
  args.insert(args.end(), options.decoder_args.begin(), options.decoder_args.end());
  // The phone loop logs its senone scores (a private directory, one file per utterance) and the
  // grammar searches read them instead of computing them again.
  const std::string score_dir = make_score_dir().string();
  impl_->score_dir = score_dir;
  auto configure = [&](std::vector<std::string> a) {
    std::vector<char*> argv{const_cast<char*>("dubravka")};
    for (auto& x : a) argv.push_back(x.data());
    cmd_ln_t* config = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()), argv.data(), FALSE);
    if (!config) throw ModelError("pocketsphinx configuration refused: " + take_errors());
    ps_decoder_t* decoder = ps_init(config);
    cmd_ln_free_r(config);
    if (!decoder) throw ModelError("pocketsphinx could not load " + dir.string() + ": " + take_errors());
    return decoder;
  };
  impl_->ps = configure(args);
  args.insert(args.end(), {"-senlogdir", score_dir});
  impl_->phone_ps = configure(args);
  if (ps_set_allphone_file(impl_->phone_ps, "_phone", phone_lm.string().c_str()) < 0)
    throw ModelError("pocketsphinx could not load the phone loop " + phone_lm.string() + ": " + take_errors());
  take_errors();
}

Recognizer::~Recognizer() = default;

bool Recognizer::has_grammar() const { return impl_->has_grammar; }
const std::string& Recognizer::grammar_name() const { return impl_->grammar_name; }
std::vector<std::pair<std::string, std::string>> Recognizer::added_words() const { return impl_->added; }



void Recognizer::set_grammar(const RecognitionGrammar& grammar) {
  auto& d = *impl_;
  if (grammar.jsgf.empty() && grammar.keywords.empty())
    throw InputError(Diagnostic{grammar.name.empty() ? "grammar" : grammar.name, 0, 0, "neither a JSGF grammar nor keywords: nothing to listen for"});
  const std::filesystem::path source = grammar.name.empty() ? "grammar" : grammar.name;
  std::optional<JsgfGrammar> full, closed;
  std::set<std::string> words;
  if (!grammar.jsgf.empty()) {
    full = parse_jsgf(grammar.jsgf, source);
    words = full->words();
    if (full->has_repetition()) closed = full->closed();
  }
  std::vector<Keyword> keywords;
  for (auto& k : grammar.keywords) {
    auto parsed = parse_keywords(k, source);
    keywords.insert(keywords.end(), parsed.begin(), parsed.end());
  }
  for (auto& k : keywords) {
    std::istringstream in(k.phrase);
    std::string w;
    while (in >> w) words.insert(w);
  }
  take_errors();
  for (auto& w : words) {
    try {
      d.add_word(w);
    } catch (const InputError& e) {
      Diagnostic diag = e.diagnostics().front();
      diag.file = source;
      throw InputError(diag);
    }
  }
  std::string key = grammar.jsgf;
  for (const auto& list : {grammar.keywords, grammar.sentences}) {
    key += '\x1e';
    for (const auto& item : list) key += item + '\x1f';
  }
  auto in_force = [&](const Impl::Prepared& p) {
    d.passes = p.passes;
    d.kws_search = p.kws;
    d.anchors = p.anchors;
    d.fixed_sentences.clear();
    for (auto& sentence : grammar.sentences)
      if (sentence.find('*') == std::string::npos) d.fixed_sentences.insert(sentence);
    d.open_vocabulary = !grammar.sentences.empty() && full && full->has_repetition();
    d.current = key;
    d.grammar_name = grammar.name;
    d.has_grammar = true;
  };
  if (auto known = d.prepared.find(key); known != d.prepared.end()) {
    known->second.used = ++d.uses;
    in_force(known->second);
    take_errors();
    return;
  }
  // New searches under fresh names; what is in force changes only once everything is in place.
  const std::string gen = std::to_string(++d.generation);
  std::vector<Pass> passes;
  // A search takes its word insertion penalty from the configuration when it is created.
  auto add_jsgf = [&](const std::string& name, const std::string& text, double wip) {
    cmd_ln_set_float_r(ps_get_config(d.ps), "-wip", wip);
    if (set_jsgf(d.ps, name, text) < 0) {
      std::string why = take_errors();
      throw InputError(Diagnostic{source, 0, 0, "pocketsphinx refused the grammar" + (why.empty() ? std::string() : ": " + why)});
    }
  };
  std::vector<std::string> created;
  std::set<std::string> anchors;
  try {
    if (full) {
      auto add_pass = [&](const std::string& label, const JsgfGrammar& g, double factor) {
        const std::string search = label + gen;
        const bool sentences = label == "closed";
        add_jsgf(search, g.to_text(), sentences ? d.options.sentence_wip : d.options.word_loop_wip);
        created.push_back(search);
        passes.push_back({search, factor, sentences ? "closed" : (label == "bounded" ? "bounded" : "open"),
                          sentences ? kSentenceMaxHmms : kWordLoopMaxHmms});
      };
      if (!full->has_repetition()) {
        add_pass("closed", *full, 1.0);
      } else {
        if (closed) add_pass("closed", *closed, 1.0);
        if (!grammar.sentences.empty()) {
          const std::string search = "lm" + gen;
          add_language_model(d, search, grammar.sentences, source, &anchors);
          created.push_back(search);
          passes.push_back({search, d.options.lm_factor, "lm", static_cast<int>(d.options.lm_max_hmms)});
        } else {
          add_pass("bounded", full->bounded(), d.options.open_factor);
        }
        if (d.options.unbounded_pass) add_pass("open", *full, d.options.open_factor);
      }
    }
    std::string kws;
    // With a language model, keywords would only spot its words again in what it rejected.
    if (!keywords.empty() && (grammar.sentences.empty() || !full)) {
      char tmpl[] = "/tmp/dubravka_kws_XXXXXX";
      const int fd = mkstemp(tmpl);
      if (fd < 0) throw std::runtime_error("cannot create a temporary keyword file");
      close(fd);
      {
        std::ofstream out(tmpl);
        for (auto& k : keywords) {
          int phones = 0;
          std::istringstream in(k.phrase);
          std::string w;
          while (in >> w) {
            char* p = ps_lookup_word(d.ps, w.c_str());
            if (p) {
              phones += static_cast<int>(std::count(p, p + std::strlen(p), ' ')) + 1;
              ckd_free(p);
            }
          }
          double thr = k.threshold > 0 ? k.threshold : std::pow(10.0, -std::clamp(3.0 * phones, 5.0, 40.0));
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.3g", thr);
          out << k.phrase << " /" << buf << "/\n";
        }
      }
      kws = "kws" + gen;
      const int rc = ps_set_kws(d.ps, kws.c_str(), tmpl);
      std::filesystem::remove(tmpl);
      if (rc < 0) throw InputError(Diagnostic{source, 0, 0, "pocketsphinx refused the keyword list: " + take_errors()});
      created.push_back(kws);
    }
    // Too many distinct grammars (a script that makes them up as it goes): the least recently used goes.
    if (d.prepared.size() >= Impl::kMaxPrepared) {
      auto oldest = d.prepared.end();
      for (auto it = d.prepared.begin(); it != d.prepared.end(); ++it)
        if (it->first != d.current && (oldest == d.prepared.end() || it->second.used < oldest->second.used)) oldest = it;
      if (oldest != d.prepared.end()) {
        for (auto& p : oldest->second.passes) ps_unset_search(d.ps, p.search.c_str());
        if (!oldest->second.kws.empty()) ps_unset_search(d.ps, oldest->second.kws.c_str());
        d.prepared.erase(oldest);
      }
    }
    Impl::Prepared& made = d.prepared[key];
    made = {std::move(passes), kws, std::move(anchors), ++d.uses};
    in_force(made);
  } catch (...) {
    for (auto& n : created) ps_unset_search(d.ps, n.c_str());
    throw;
  }
  take_errors();
}

namespace {

// Per frame, over the whole utterance: a fixed sentence fitting this much worse than the language
// model's reading is refused (see decode).
constexpr double kClearlyBetterReading = 15.0;
// Quiet blocks under this (dBFS) are digital silence, not a room: only then is a noise floor added.
constexpr double kDigitalSilenceDb = -70.0;

// The deviation of the noise that brings the utterance's quiet 10 ms blocks up to `noise_floor_db`
// under its loud ones (none when the room's own noise is already there), else `noise_floor`.
double noise_to_add(const std::vector<double>& block_db, const RecognizerOptions& o) {
  if (o.noise_floor_db <= 0) return o.noise_floor;
  // Only audio with near-digital silence in it (a synthetic voice, a noise-suppressing microphone): a
  // room's noise is already there, and more of it cost question_repeat's "How long does it take to
  // walk around the walls?" (heard "how long does it the that what can right the walls").
  if (nth_loudest(block_db, 0.9) > kDigitalSilenceDb) return 0.0;
  const double target = std::pow(10.0, (nth_loudest(block_db, 0.05) - o.noise_floor_db) / 10.0);
  const double present = std::pow(10.0, nth_loudest(block_db, 0.9) / 10.0);
  return target > present ? 32768.0 * std::sqrt(target - present) : 0.0;
}

}  // namespace

Decoded Recognizer::decode(std::span<const std::int16_t> samples) {
  auto& d = *impl_;
  Decoded out;
  out.grammar = d.grammar_name;
  out.audio_seconds = static_cast<double>(samples.size()) / 16000.0;
  const double cpu0 = thread_cpu_seconds();
  // Nothing to decode: no grammar, under 0.1 s, or no frame that could be speech.
  std::vector<double> block_db;  // energy of each 10 ms block
  double loudest = -120;
  for (std::size_t i = 0; i + 160 <= samples.size(); i += 160) {
    block_db.push_back(level_db(samples.subspan(i, 160)));
    loudest = std::max(loudest, block_db.back());
  }
  const double speech_db = nth_loudest(block_db, 0.05) - 12.0;  // as loud as speech: within 12 dB of its peak
  // Frame f's analysis window (25.6 ms from sample 160 f) is centred on block f + 1.
  auto sounding = [&](int f) { return f + 1 >= 0 && static_cast<std::size_t>(f + 1) < block_db.size() && block_db[static_cast<std::size_t>(f + 1)] >= speech_db; };
  if (!d.has_grammar || samples.size() < 1600 || loudest < -65) {
    out.cpu_seconds = thread_cpu_seconds() - cpu0;
    return out;
  }
  const SpeechLikeness likeness = measure_speech_likeness(samples);
  out.spectral_change_db = likeness.spectral_change_db;
  out.voiced_fraction = likeness.voiced_fraction;
  out.formant_change_db = likeness.formant_change_db;
  out.hiss_fraction = likeness.hiss_fraction;
  const bool gate = d.options.non_speech_test_always || d.open_vocabulary;
  if (gate && (out.spectral_change_db < d.options.min_spectral_change_db || out.formant_change_db < d.options.min_formant_change_db || out.voiced_fraction < d.options.min_voiced_fraction ||
               out.hiss_fraction < d.options.min_hiss_fraction)) {
    out.non_speech = true;
    out.cpu_seconds = thread_cpu_seconds() - cpu0;
    return out;
  }
  std::vector<std::int16_t> dither_buffer;
  if (d.options.dither) {
    dither_buffer = dithered(samples, noise_to_add(block_db, d.options));
    samples = dither_buffer;
  }
  // The phone loop first: it computes every senone's score, which the grammar passes then read.
  std::filesystem::path score_file;
  const std::vector<Segment> phone_segs = d.run_phone_loop(samples, &score_file);
  // Read once into memory: every pass rewinds and reads all of it (about 1 MB per second of audio).
  std::string score_bytes;
  if (!score_file.empty()) {
    std::ifstream in(score_file, std::ios::binary);
    score_bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> scores(
      score_bytes.empty() ? nullptr : fmemopen(score_bytes.data(), score_bytes.size(), "rb"), &std::fclose);
  if (!scores)
    throw std::runtime_error("pocketsphinx wrote no senone scores to " + d.score_dir.string() + ": " + take_errors());
  std::vector<double> phone_frame;  // per-frame acoustic score of the phone loop
  for (auto& s : phone_segs) {
    if (static_cast<std::size_t>(s.end + 1) > phone_frame.size()) phone_frame.resize(static_cast<std::size_t>(s.end + 1), 0.0);
    const double per = s.ascr / (s.end - s.start + 1);
    for (int f = s.start; f <= s.end; ++f) phone_frame[static_cast<std::size_t>(f)] = per;
  }
  // Every pass is scored first. In an open-vocabulary state both the fixed sentences and the language
  // model are searched: a fixed sentence fitted onto a longer question ("how old are you" for "how do
  // i get from the fountain to the sponza palace") is refused when the language model explains the
  // audio clearly better, which the likelihood tests alone let through (they compare with the phone
  // loop, which is far better than either).
  struct Scored {
    const Pass* pass;
    std::vector<Segment> segs;
    PassScore score;
    bool accept = false;
  };
  std::vector<Scored> scored;
  scored.reserve(d.passes.size());
  // Scores a search's segments and decides whether its hypothesis passes the tests.
  auto judge = [&](Scored& x) {
    const Pass& pass = *x.pass;
    // A sentence start laid over audio in the middle of an utterance ("<s> 103-112 18242") comes out of
    // the n-gram search with its language score taken from the acoustic one: a positive acoustic score,
    // which no path has. Scored as fitting that audio only as well as the utterance test allows, so it
    // neither passes the tests nor makes the words around it look better than the phone loop.
    for (auto& g : x.segs) {
      if (!is_filler(g.word) || g.ascr <= 0) continue;
      double phone = 0;
      for (int f = g.start; f <= g.end; ++f)
        if (f >= 0 && static_cast<std::size_t>(f) < phone_frame.size()) phone += phone_frame[static_cast<std::size_t>(f)];
      g.ascr = phone - d.options.max_utterance_llr * (g.end - g.start + 1);
    }
    x.score = score_pass(x.segs, phone_frame, sounding);
    if (x.score.words.empty()) return;
    const bool lm = std::string_view(pass.label) == "lm";
    const PassScore& sc = x.score;
    // The language model's words must hold an uncommon script word, or be one of the script's
    // sentences whole ("what can you talk about"), and the sound must have had a fricative or burst
    // somewhere: a buzz of harmonics (hiss_fraction 0) fits the language model's short words as word
    // salad, so without one only a fixed sentence can be heard. This keeps the non-speech decision
    // apart from what the language model holds (more sentences made it fit more noise).
    bool anchored = !lm || d.fixed_sentences.count(sc.text) > 0;
    if (lm && !anchored)
      for (auto* w : sc.words) anchored = anchored || d.anchors.count(base_word(w->word)) > 0;
    if (lm && out.hiss_fraction < d.options.lm_min_hiss_fraction) anchored = false;
    const double left_out = lm ? d.options.lm_max_speech_left_out : d.options.max_speech_left_out;
    x.accept = sc.utterance_llr <= d.options.max_utterance_llr * pass.factor && sc.worst_word_llr <= d.options.max_word_llr * pass.factor &&
               sc.whole_llr <= d.options.max_whole_llr * pass.factor && sc.speech_left_out <= left_out && anchored;
  };
  auto has_anchor = [&](const std::string& text) {
    std::istringstream in(text);
    for (std::string w; in >> w;)
      if (d.anchors.count(w)) return true;
    return d.fixed_sentences.count(text) > 0;
  };
  for (auto& pass : d.passes) {
    std::string hyp;
    Scored x{&pass, d.run(pass.search, scores.get(), &hyp, pass.max_hmms), {}, false};
    judge(x);
    const bool lm = std::string_view(pass.label) == "lm";
    // The language model's best path refused (most often: right but for the one uncommon word, "how
    // old is the so"): its lattice's other word sequences that hold an anchor, best first, each aligned
    // on the audio and put to the same tests; the first that passes is what the model heard, the
    // others that pass go on the bus as alternatives (the dialogue may prefer one it understands).
    // Not when a fixed sentence passed: another reading would only refuse it ("what is the pile gate"
    // lost to "what is the pile the i").
    const bool sentence_heard = std::any_of(scored.begin(), scored.end(), [](const Scored& s) { return s.accept; });
    if (lm && (!x.accept || d.options.lm_alternatives_always) && !sentence_heard && d.options.lm_alternatives > 0) {
      std::size_t tried = 0;
      for (auto& alt : lm_nbest(d, static_cast<std::size_t>(d.options.lm_nbest), static_cast<int>(d.options.lm_nbest_paths))) {
        if (alt == x.score.text || !has_anchor(alt)) continue;
        if (tried++ >= static_cast<std::size_t>(d.options.lm_alternatives)) break;
        Scored y{&pass, align_words(d, alt, scores.get()), {}, false};
        judge(y);
        if (!y.accept) continue;
        if (x.accept) out.alternatives.push_back(y.score.text);
        else x = std::move(y);
      }
    }
    if (x.score.words.empty()) continue;
    scored.push_back(std::move(x));
    if (scored.back().accept && !d.open_vocabulary && !d.options.try_every_pass) break;
  }
  const Scored* lm_pass = nullptr;
  for (auto& x : scored)
    if (std::string_view(x.pass->label) == "lm") lm_pass = &x;
  for (auto& x : scored) {
    if (!x.accept || !lm_pass || &x == lm_pass || x.score.text == lm_pass->score.text) continue;
    // Only a sentence shorter than what the language model heard: a short answer said in other
    // words ("yes" heard as "yes please") is not a longer question.
    // The sentence's words all in the language model's, in order, and the words added say nothing
    // (no anchor: "yes" in "yes it is"): the same answer, not another reading (refusing it lost
    // passer_behind's and welcome_second_visitor's "yes"). "what are the opening hours" in "... of the
    // walls" adds a topic: refused.
    std::vector<std::string> mine;
    for (auto* w : x.score.words) mine.push_back(base_word(w->word));
    std::size_t at = 0;
    bool adds_topic = false;
    for (auto* w : lm_pass->score.words) {
      const std::string word = base_word(w->word);
      if (at < mine.size() && word == mine[at]) ++at;
      else if (d.anchors.count(word)) adds_topic = true;
    }
    if (at == mine.size() && !adds_topic) continue;
    // Whatever the words' counts: a sentence that fits clearly worse than a language-model reading in
    // other words is not what was said ("when was the cathedral built" for "when was lovrijenac built",
    // "pardon" for "hi there"). Author half, en-us: the right sentences were within 7.6 of the reading,
    // the wrong ones 21.5-23.2 over it. Not when the reading holds the sentence and more ("i have to
    // go goodbye"): leaving_one_then_other's "I have to go" was refused so, her goodbye 0.4 s late.
    if (at < mine.size() && lm_pass->score.whole_llr + kClearlyBetterReading < x.score.whole_llr) {
      x.accept = false;
      continue;
    }
    const double extra = lm_pass->accept ? d.options.closed_extra_words : d.options.rejected_extra_words;
    if (static_cast<double>(lm_pass->score.words.size()) < static_cast<double>(x.score.words.size()) + extra) continue;
    if (!lm_pass->accept && !d.options.refuse_for_rejected_lm) continue;  // only for words it would hear
    if (lm_pass->score.whole_llr + d.options.closed_margin < x.score.whole_llr) x.accept = false;
  }
  std::string best_rejected;
  for (auto& x : scored) {
    const Pass& pass = *x.pass;
    const PassScore& sc = x.score;
    const bool accept = x.accept;
    out.attempts.push_back({pass.label, sc.text, sc.utterance_llr, sc.worst_word_llr, sc.whole_llr, sc.speech_left_out, accept});
    if (out.recognized) continue;  // try_every_pass: scored, but the first accepted one stands
    if (best_rejected.empty() || accept) {
      out.utterance_llr = sc.utterance_llr;
      out.worst_word_llr = sc.worst_word_llr;
    }
    if (!accept) {
      if (best_rejected.empty()) best_rejected = sc.text;
      continue;
    }
    const double max_utt = d.options.max_utterance_llr * pass.factor;
    const double max_word = d.options.max_word_llr * pass.factor;
    out.recognized = true;
    out.pass = pass.label;
    out.text = sc.text;
    double conf_min = 1.0;
    for (std::size_t wi = 0; wi < sc.words.size(); ++wi) {
      const Segment* w = sc.words[wi];
      RecognizedWord rw;
      rw.word = base_word(w->word);
      rw.start = w->start * 0.01;
      rw.end = (w->end + 1) * 0.01;
      rw.confidence = logistic((max_word - sc.word_llr[wi]) / (0.15 * max_word));
      conf_min = std::min(conf_min, rw.confidence);
      out.words.push_back(rw);
    }
    out.confidence = std::min(logistic((max_utt - sc.utterance_llr) / (0.15 * max_utt)), std::max(conf_min, 0.5));
  }
  if (!out.recognized && !d.kws_search.empty()) {
    std::string hyp;
    auto segs = d.run(d.kws_search, scores.get(), &hyp);
    for (auto& s : segs) {
      if (is_filler(s.word)) continue;
      RecognizedWord rw;
      rw.word = s.word;
      rw.start = s.start * 0.01;
      rw.end = (s.end + 1) * 0.01;
      rw.confidence = 0.6;
      out.words.push_back(rw);
      out.text += (out.text.empty() ? "" : " ") + s.word;
    }
    if (!out.words.empty()) {
      std::sort(out.words.begin(), out.words.end(), [](auto& a, auto& b) { return a.start < b.start; });
      out.text.clear();
      for (auto& w : out.words) out.text += (out.text.empty() ? "" : " ") + w.word;
      out.recognized = true;
      out.pass = "keywords";
      out.confidence = 0.6;
    }
  }
  if (!out.recognized) {
    out.hypothesis = best_rejected;
    if (d.options.open_decode) {
      if (!d.has_lm) {
        const auto lm = d.model / "en-us.lm.bin";
        d.has_lm = ps_set_lm_file(d.ps, "_lm", lm.string().c_str()) >= 0;
        take_errors();
      }
      if (d.has_lm) {
        std::string hyp;
        d.run("_lm", scores.get(), &hyp);
        std::string clean;
        std::istringstream in(hyp);
        std::string w;
        while (in >> w)
          if (!is_filler(w)) clean += (clean.empty() ? "" : " ") + base_word(w);
        out.hypothesis = clean;
      }
    }
    out.words.clear();
    out.text.clear();
  }
  take_errors();
  out.cpu_seconds = thread_cpu_seconds() - cpu0;
  return out;
}

}  // namespace dubravka::asr
