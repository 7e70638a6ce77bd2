#include <map>
#include <stdexcept>
#include <string>

#include "dubravka/asr/recognizer.hpp"

namespace dubravka::asr {
namespace {

// Names kept short for command lines; each is a RecognizerOptions field (see recognizer.hpp).
std::map<std::string, double*> known_options(RecognizerOptions& o) {
  return {{"closed_margin", &o.closed_margin},       {"refuse_for_rejected", &o.refuse_for_rejected_lm},
          {"lm_left_out", &o.lm_max_speech_left_out}, {"lm_factor", &o.lm_factor},
          {"lm_weight", &o.lm_weight},               {"lm_wip", &o.lm_wip},
          {"lm_bigram", &o.lm_script_bigram},        {"lm_unigram", &o.lm_script_unigram},
          {"lm_max_hmms", &o.lm_max_hmms},           {"lm_min_hiss", &o.lm_min_hiss_fraction},
          {"min_hiss", &o.min_hiss_fraction},        {"left_out", &o.max_speech_left_out},
          {"whole", &o.max_whole_llr},               {"utt", &o.max_utterance_llr},
          {"word", &o.max_word_llr},                 {"open_factor", &o.open_factor},
          {"closed_extra_words", &o.closed_extra_words}, {"rejected_extra_words", &o.rejected_extra_words},
          {"lm_anchor_rank", &o.lm_anchor_rank},         {"lm_flat_weight", &o.lm_flat_weight},
          {"lm_alternatives", &o.lm_alternatives},       {"lm_nbest", &o.lm_nbest},
          {"lm_nbest_paths", &o.lm_nbest_paths},         {"lm_alternatives_always", &o.lm_alternatives_always},
          {"noise_floor", &o.noise_floor},               {"noise_floor_db", &o.noise_floor_db},
          {"sentence_pairs", &o.sentence_pairs},         {"lm_plain_log_prob", &o.lm_plain_log_prob},
          {"lm_hesitation_prob", &o.lm_hesitation_prob}, {"lm_max_wpf", &o.lm_max_wpf},
          {"lm_wbeam", &o.lm_wbeam},                     {"lm_lpbeam", &o.lm_lpbeam},
          {"lm_lponlybeam", &o.lm_lponlybeam},           {"min_change", &o.min_spectral_change_db},
          {"min_change_hiss", &o.min_spectral_change_hiss_db}, {"speech_hiss", &o.speech_hiss_fraction}};
}

}  // namespace

std::vector<std::string> recognizer_option_names() {
  RecognizerOptions o;
  std::vector<std::string> out;
  for (auto& [name, field] : known_options(o)) out.push_back(name);
  return out;
}

void set_recognizer_option(RecognizerOptions& options, const std::string& name_value) {
  const auto eq = name_value.find('=');
  const auto known = known_options(options);
  const auto it = eq == std::string::npos ? known.end() : known.find(name_value.substr(0, eq));
  if (it == known.end()) {
    std::string names;
    for (auto& [name, field] : known) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("recognizer option '" + name_value + "': expected NAME=VALUE with NAME one of " + names);
  }
  const std::string value = name_value.substr(eq + 1);
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (value.empty() || used != value.size()) throw std::invalid_argument("recognizer option '" + name_value + "': '" + value + "' is not a number");
  *it->second = v;
}

}  // namespace dubravka::asr
