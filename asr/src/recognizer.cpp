// The recognizer: pocketsphinx set up, and the grammars of the dialogue states made into searches
// (decoding: recognizer_decode.cpp). Includes pocketsphinx/sphinxbase (their `int64` clashes with OpenCV's).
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



namespace {

// A fixed sentence followed by another where the script takes that sentence and anything after it
// ("NO *" and "I HAVE BEEN HERE BEFORE": "no, i have been here before"), as a grammar of its own
// (empty when there are none). The closed sentences hold neither whole, so the pair was fitted as
// another sentence ("who was the rector", rejected) or left to the language model, whose common
// words ("go onto been here before") mean nothing to the state. A pass of its own, searched only when
// no fixed sentence passed: in the closed grammar the pairs took the best path away from short
// answers ("yes" + silence pruned for "yes" + a tail, no final state reached: "Yes, it is." lost).
constexpr int kMinTailWords = 3;

std::string sentence_pairs(const std::vector<std::string>& sentences, const std::set<std::string>& words) {
  auto sayable = [&](const std::string& s) {
    std::istringstream in(s);
    for (std::string w; in >> w;)
      if (!words.count(w)) return false;
    return !s.empty();
  };
  std::set<std::string> fixed, all(sentences.begin(), sentences.end());
  for (auto& s : sentences)
    if (s.find('*') == std::string::npos && sayable(s)) fixed.insert(s);
  std::string heads, tails;
  for (auto& s : fixed)
    if (all.count(s + " *")) heads += (heads.empty() ? "" : " | ") + s;
  // A tail of three words or more: a short one is fitted from pieces of other words as easily as a
  // head is ("bye thanks" for "great thanks").
  for (auto& s : fixed)
    if (std::count(s.begin(), s.end(), ' ') >= kMinTailWords - 1) tails += (tails.empty() ? "" : " | ") + s;
  if (heads.empty() || tails.empty()) return "";
  return "#JSGF V1.0;\ngrammar pairs;\npublic <pair> = <head> <tail>;\n<head> = " + heads + ";\n<tail> = " + tails + ";\n";
}

}  // namespace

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
        if (const char* dump = std::getenv("DUBRAVKA_ASR_JSGF_DUMP")) std::ofstream(std::string(dump) + "." + search) << g.to_text();
        add_jsgf(search, g.to_text(), sentences ? d.options.sentence_wip : d.options.word_loop_wip);
        created.push_back(search);
        passes.push_back({search, factor, sentences ? "closed" : (label == "bounded" ? "bounded" : "open"),
                          sentences ? kSentenceMaxHmms : kWordLoopMaxHmms});
      };
      if (!full->has_repetition()) {
        add_pass("closed", *full, 1.0);
      } else {
        if (closed) add_pass("closed", *closed, 1.0);
        if (const std::string pairs = sentence_pairs(grammar.sentences, words); d.options.sentence_pairs && closed && !pairs.empty()) {
          const std::string search = "pairs" + gen;
          add_jsgf(search, pairs, d.options.sentence_wip);
          created.push_back(search);
          passes.push_back({search, 1.0, "pairs", kSentenceMaxHmms});
        }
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

}  // namespace dubravka::asr
