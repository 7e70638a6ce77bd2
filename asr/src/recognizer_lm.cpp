// The language-model pass of open-vocabulary states: its search, and the N-best list of its hypotheses.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>

#include "dubravka/core/diagnostic.hpp"
#include "hesitation_fillers.hpp"
#include "recognizer_impl.hpp"

namespace dubravka::asr::detail {

// The open-vocabulary pass: a bigram built from the state's sentences and the general model's
// commonest words (language_model.hpp), as a pocketsphinx n-gram search named `search`.
void add_language_model(Recognizer::Impl& d, const std::string& search, const std::vector<std::string>& sentences,
                        const std::filesystem::path& source, std::set<std::string>* anchors) {
  if (d.general.empty() && d.options.common_words > 0) {
    for (auto& c : common_words(d.model / "en-us.lm.bin", d.options.common_words)) {
      char* p = ps_lookup_word(d.ps, c.word.c_str());
      if (!p) continue;
      ckd_free(p);
      d.general.push_back(c);
    }
  }
  // Read now, with the grammar, not at the first plain reading heard (an utterance would wait for it).
  if (d.options.lm_plain_log_prob < 0) general_log_prob_per_word(d.model / "en-us.lm.bin", {});
  std::set<std::string> frequent;
  for (std::size_t i = 0; i < d.general.size() && static_cast<double>(i) < d.options.lm_anchor_rank; ++i) frequent.insert(d.general[i].word);
  std::set<std::string> unsayable;  // an example's word that no pronunciation could be found for
  for (auto& w : sentence_words(sentences)) {
    try {
      d.add_word(w);
    } catch (const InputError&) {
      unsayable.insert(w);
      continue;
    }
    if (!frequent.count(w)) anchors->insert(w);
  }
  std::vector<std::string> sayable = sentences;
  if (!unsayable.empty())
    for (auto& s : sayable) s = replace_words(s, unsayable, "*");  // it stays a gap of any words
  std::vector<CommonWord> general = d.general;
  if (d.options.lm_hesitation_prob > 0) {
    double mass = 0;
    for (auto& g : d.general) mass += g.probability;
    for (auto& h : hesitation_words()) {
      char* p = ps_lookup_word(d.ps, h.c_str());
      if (!p) continue;
      ckd_free(p);
      general.push_back({h, d.options.lm_hesitation_prob * mass});
    }
  }
  const std::string arpa = build_arpa(sayable, general, {d.options.lm_script_bigram, d.options.lm_script_unigram});
  if (const char* dump = std::getenv("DUBRAVKA_ASR_LM_DUMP")) std::ofstream(dump) << arpa;
  char tmpl[] = "/tmp/dubravka_lm_XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) throw std::runtime_error("cannot create a temporary language-model file");
  close(fd);
  {
    std::ofstream out(tmpl);
    out << arpa;
  }
  cmd_ln_set_float_r(ps_get_config(d.ps), "-wip", d.options.lm_wip);
  cmd_ln_set_float_r(ps_get_config(d.ps), "-lw", d.options.lm_weight);
  // The words heard are the second (flat-lexicon) pass's, which weighs the language model by -fwdflatlw
  // (pocketsphinx scales the first pass's scores by fwdflatlw / lw): that is the weight that counts.
  cmd_ln_set_float_r(ps_get_config(d.ps), "-fwdflatlw", d.options.lm_flat_weight);
  // The n-gram search takes its pruning (-maxhmmpf, -maxwpf) when it is created, not when it runs
  // (Recognizer::Impl::run sets -maxhmmpf for the grammar searches only): without this it kept
  // whatever the last pass searched had left, 3000 for a state's first grammar.
  cmd_ln_set_int32_r(ps_get_config(d.ps), "-maxhmmpf", static_cast<int32>(d.options.lm_max_hmms));
  const int32 max_wpf = cmd_ln_int32_r(ps_get_config(d.ps), "-maxwpf");
  if (d.options.lm_max_wpf > 0) cmd_ln_set_int32_r(ps_get_config(d.ps), "-maxwpf", static_cast<int32>(d.options.lm_max_wpf));
  // Its own beams, when set (0 keeps the configuration's): -wbeam is the grammar searches' too.
  const std::pair<const char*, double> beams[] = {{"-wbeam", d.options.lm_wbeam}, {"-lpbeam", d.options.lm_lpbeam}, {"-lponlybeam", d.options.lm_lponlybeam}};
  double kept[3];
  for (int i = 0; i < 3; ++i) {
    kept[i] = cmd_ln_float64_r(ps_get_config(d.ps), beams[i].first);
    if (beams[i].second > 0) cmd_ln_set_float_r(ps_get_config(d.ps), beams[i].first, beams[i].second);
  }
  const int rc = ps_set_lm_file(d.ps, search.c_str(), tmpl);
  for (int i = 0; i < 3; ++i) cmd_ln_set_float_r(ps_get_config(d.ps), beams[i].first, kept[i]);
  cmd_ln_set_float_r(ps_get_config(d.ps), "-lw", 6.5);  // the grammars' default
  cmd_ln_set_int32_r(ps_get_config(d.ps), "-maxhmmpf", kSentenceMaxHmms);
  cmd_ln_set_int32_r(ps_get_config(d.ps), "-maxwpf", max_wpf);
  std::filesystem::remove(tmpl);
  if (rc < 0) throw InputError(Diagnostic{source, 0, 0, "pocketsphinx refused the language model: " + take_errors()});
}

// What ps_set_jsgf_string does, and then frees the parsed grammar: Debian's pocketsphinx
// (0.8+5prealpha) never does (upstream fixed it later), about 33 KB lost per grammar.
int set_jsgf(ps_decoder_t* ps, const std::string& name, const std::string& text) {
  jsgf_t* jsgf = jsgf_parse_string(text.c_str(), nullptr);
  if (!jsgf) return -1;
  int result = -1;
  if (jsgf_rule_t* rule = jsgf_get_public_rule(jsgf)) {
    fsg_model_t* fsg = jsgf_build_fsg(jsgf, rule, ps_get_logmath(ps), cmd_ln_float32_r(ps_get_config(ps), "-lw"));
    if (fsg) {
      result = ps_set_fsg(ps, name.c_str(), fsg);  // the search keeps its own reference
      fsg_model_free(fsg);
    }
  }
  jsgf_grammar_free(jsgf);
  return result;
}


std::vector<std::string> lm_nbest(Recognizer::Impl& d, std::size_t max_alternatives, int max_paths) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  ps_nbest_t* nb = ps_nbest(d.ps);
  for (int i = 0; nb && i < max_paths && out.size() < max_alternatives; ++i) {
    int32 score = 0;
    if (const char* hyp = ps_nbest_hyp(nb, &score)) {
      std::string text;
      std::istringstream in(hyp);
      for (std::string w; in >> w;)
        if (!is_filler(w)) text += (text.empty() ? "" : " ") + base_word(w);
      if (!text.empty() && seen.insert(text).second) out.push_back(text);
    }
    nb = ps_nbest_next(nb);  // frees the iterator at the end of the list
  }
  if (nb) ps_nbest_free(nb);
  take_errors();
  return out;
}

std::vector<Segment> align_words(Recognizer::Impl& d, const std::string& words, std::FILE* scores) {
  const std::string name = "_align";
  cmd_ln_set_float_r(ps_get_config(d.ps), "-wip", d.options.sentence_wip);
  if (set_jsgf(d.ps, name, "#JSGF V1.0;\ngrammar align;\npublic <s> = " + words + ";\n") < 0) {
    take_errors();
    return {};
  }
  std::string hyp;
  std::vector<Segment> segs = d.run(name, scores, &hyp, kSentenceMaxHmms);
  ps_unset_search(d.ps, name.c_str());
  take_errors();
  return segs;
}

}  // namespace dubravka::asr::detail
