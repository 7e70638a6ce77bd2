// Recognizer::decode: one utterance through the phone loop, the grammar's passes and the language
// model, and the decision between them (construction and grammars: recognizer.cpp). Includes
// pocketsphinx through recognizer_impl.hpp: no OpenCV header here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>

#include "dubravka/asr/audio.hpp"
#include "pass_scoring.hpp"
#include "recognizer_impl.hpp"
#include "recognizer_support.hpp"
#include "speech_likeness.hpp"

namespace dubravka::asr {
using namespace detail;

namespace {

// Per frame, over the whole utterance: a fixed sentence fitting this much worse than the language
// model's reading is refused (see decode).
constexpr double kClearlyBetterReading = 15.0;
// ... and a pair of sentences (see the refusals in decode).
constexpr double kPairBetterReading = 8.0;
// Frames as loud as speech that a pair's head must lie on (without_empty_head in decode).
constexpr int kMinHeadSpeechFrames = 10;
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
  if (std::getenv("DUBRAVKA_ASR_DEBUG"))
    std::fprintf(stderr, "likeness: spectral change %.2f dB, formant change %.2f dB, voiced %.3f, hiss %.3f (%d loud frames)%s\n", out.spectral_change_db,
                 out.formant_change_db, out.voiced_fraction, out.hiss_fraction, likeness.loud_frames, gate ? "" : " (not applied)");
  const double min_change = out.hiss_fraction >= d.options.speech_hiss_fraction ? d.options.min_spectral_change_hiss_db
                                                                              : d.options.min_spectral_change_db;
  if (gate && (out.spectral_change_db < min_change || out.formant_change_db < d.options.min_formant_change_db || out.voiced_fraction < d.options.min_voiced_fraction ||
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
    bool plain = false;  // a language-model reading that failed only for holding no anchor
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
    const bool hiss = !lm || out.hiss_fraction >= d.options.lm_min_hiss_fraction;
    const double left_out = lm ? d.options.lm_max_speech_left_out : d.options.max_speech_left_out;
    const bool fits = sc.utterance_llr <= d.options.max_utterance_llr * pass.factor && sc.worst_word_llr <= d.options.max_word_llr * pass.factor &&
                      sc.whole_llr <= d.options.max_whole_llr * pass.factor && sc.speech_left_out <= left_out && hiss;
    x.accept = fits && anchored;
    x.plain = fits && !anchored;
    if (std::getenv("DUBRAVKA_ASR_DEBUG"))
      std::fprintf(stderr, "judged %s '%s': utterance %.1f word %.1f whole %.1f left out %.2f s%s\n", pass.label, sc.text.c_str(), sc.utterance_llr,
                   sc.worst_word_llr, sc.whole_llr, sc.speech_left_out, x.accept ? " accepted" : "");
  };
  auto has_anchor = [&](const std::string& text) {
    std::istringstream in(text);
    for (std::string w; in >> w;)
      if (d.anchors.count(w)) return true;
    return d.fixed_sentences.count(text) > 0;
  };
  // A pair whose head lies on the lead-in, not on speech ("hi" over 6 frames of silence before "who
  // built the city walls", "bye" over 11 before "are you a robot"): the tail alone is what was said,
  // aligned and judged on its own.
  auto without_empty_head = [&](Scored& x) {
    std::string head;
    for (std::size_t k = 0; k + 1 < x.score.words.size(); ++k) {
      head += (head.empty() ? "" : " ") + base_word(x.score.words[k]->word);
      const std::string tail = x.score.text.substr(head.size() + 1);
      if (!d.fixed_sentences.count(head) || !d.fixed_sentences.count(tail)) continue;
      int speech = 0;
      for (std::size_t i = 0; i <= k; ++i)
        for (int f = x.score.words[i]->start; f <= x.score.words[i]->end; ++f) speech += sounding(f);
      if (speech >= kMinHeadSpeechFrames) return;
      Scored y{x.pass, align_words(d, tail, scores.get()), {}, false};
      judge(y);
      if (!y.score.words.empty()) x = std::move(y);
      return;
    }
  };
  for (auto& pass : d.passes) {
    // The sentence pairs only when no fixed sentence passed its tests (recognizer.cpp).
    const bool heard = std::any_of(scored.begin(), scored.end(), [](const Scored& s) { return s.accept; });
    if (std::string_view(pass.label) == "pairs" && heard) continue;
    std::string hyp;
    Scored x{&pass, d.run(pass.search, scores.get(), &hyp, pass.max_hmms), {}, false};
    judge(x);
    const bool lm = std::string_view(pass.label) == "lm";
    if (std::string_view(pass.label) == "pairs") without_empty_head(x);
    // The language model's best path refused (most often: right but for the one uncommon word, "how
    // old is the so"): its lattice's other word sequences that hold an anchor, best first, each aligned
    // on the audio and put to the same tests; the first that passes is what the model heard, the
    // others that pass go on the bus as alternatives (the dialogue may prefer one it understands).
    // Not when a fixed sentence passed: another reading would only refuse it ("what is the pile gate"
    // lost to "what is the pile the i").
    // (A sentence pair does not count: it is often refused for the reading below, "hello what is that
    // fountain" for "how old is this town".)
    const bool sentence_heard = std::any_of(scored.begin(), scored.end(), [](const Scored& s) { return s.accept && std::string_view(s.pass->label) != "pairs"; });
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
  Scored* lm_pass = nullptr;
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
    // A pair is two sentences strung together, a weaker guess than one: refused for an accepted reading
    // that fits more than 8/frame better ("bye where does the tour go" for "where does the tour go",
    // 13.3 worse than the reading; "bye" over the "wh").
    if (std::string_view(x.pass->label) == "pairs" && lm_pass->accept && lm_pass->score.whole_llr + kPairBetterReading < x.score.whole_llr) {
      x.accept = false;
      continue;
    }
    if (at < mine.size() && lm_pass->score.whole_llr + kClearlyBetterReading < x.score.whole_llr) {
      x.accept = false;
      continue;
    }
    const double extra = lm_pass->accept ? d.options.closed_extra_words : d.options.rejected_extra_words;
    if (static_cast<double>(lm_pass->score.words.size()) < static_cast<double>(x.score.words.size()) + extra) continue;
    if (!lm_pass->accept && !d.options.refuse_for_rejected_lm) continue;  // only for words it would hear
    if (lm_pass->score.whole_llr + d.options.closed_margin < x.score.whole_llr) x.accept = false;
  }
  // Nothing heard, and the language model's reading failed only for want of an anchor: heard when it
  // is plain English by the general model (after the refusals above, so that such a reading never
  // refuses a fixed sentence: it only fills in where nothing else was heard).
  const bool any = std::any_of(scored.begin(), scored.end(), [](const Scored& s) { return s.accept; });
  if (!any && lm_pass && lm_pass->plain && d.options.lm_plain_log_prob < 0) {
    std::vector<std::string> words;
    for (auto* w : lm_pass->score.words) words.push_back(base_word(w->word));
    const double per_word = general_log_prob_per_word(d.model / "en-us.lm.bin", words);
    if (std::getenv("DUBRAVKA_ASR_DEBUG"))
      std::fprintf(stderr, "plain reading '%s': %.2f per word in the general model\n", lm_pass->score.text.c_str(), per_word);
    lm_pass->accept = per_word >= d.options.lm_plain_log_prob;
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
