// Only this file and recognizer.cpp include sphinxbase (its `int64` clashes with OpenCV's).
#include "language_model.hpp"

#include <sphinxbase/logmath.h>
#include <sphinxbase/ngram_model.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dubravka::asr {
namespace {

bool plain_word(const std::string& w) {
  if (w.empty()) return false;
  for (char c : w)
    if (!std::islower(static_cast<unsigned char>(c)) && c != '\'') return false;
  return std::islower(static_cast<unsigned char>(w[0])) != 0;
}

// A guide does not put these in a visitor's mouth (the general model has them among its commonest).
bool offensive(const std::string& w) {
  static const std::set<std::string> words = {"fuck", "fucking", "fucked", "shit", "damn", "bitch", "ass", "hell", "sex", "gay", "kill", "killed"};
  return words.count(w) > 0;
}

std::vector<std::string> tokens(const std::string& sentence) {
  std::vector<std::string> out;
  std::istringstream in(sentence);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

std::string log10_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", p > 0 ? std::log10(p) : -99.0);
  return buf;
}

// The general model, read once per process and file and kept (tens of MB): the commonest words and the
// plain-English score both come from it. Callers hold general_mutex(): the trie model's caches are not
// meant for two threads at once.
struct GeneralModel {
  logmath_t* lmath = nullptr;
  ngram_model_t* lm = nullptr;
};
std::mutex& general_mutex() {
  static std::mutex mutex;
  return mutex;
}
GeneralModel& general_model(const std::filesystem::path& general_lm) {
  static std::map<std::string, GeneralModel> models;  // kept for the process's life
  GeneralModel& m = models[general_lm.string()];
  if (!m.lm) {
    if (!m.lmath) m.lmath = logmath_init(1.0001, 0, 0);
    m.lm = ngram_model_read(nullptr, general_lm.string().c_str(), NGRAM_AUTO, m.lmath);
    if (!m.lm) throw std::runtime_error("cannot read the general language model " + general_lm.string());
  }
  return m;
}

}  // namespace

const std::vector<CommonWord>& common_words(const std::filesystem::path& general_lm, std::size_t count) {
  static std::map<std::pair<std::string, std::size_t>, std::vector<CommonWord>> cache;
  std::lock_guard lock(general_mutex());
  auto key = std::make_pair(general_lm.string(), count);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  auto [lmath, lm] = general_model(general_lm);
  std::vector<CommonWord> words;
  // (Debian's sphinxbase does not export the n-gram iterators: every word id, its unigram probability.)
  const int32 size = ngram_model_get_counts(lm)[0];
  for (int32 wid = 0; wid < size; ++wid) {
    const char* w = ngram_word(lm, wid);
    int32 used = 0;
    if (w && plain_word(w) && !offensive(w)) words.push_back({w, logmath_exp(lmath, ngram_ng_prob(lm, wid, nullptr, 0, &used))});
  }
  std::stable_sort(words.begin(), words.end(), [](auto& a, auto& b) { return a.probability > b.probability; });
  if (words.size() > count) words.resize(count);
  return cache[key] = std::move(words);
}

double general_log_prob_per_word(const std::filesystem::path& general_lm, const std::vector<std::string>& words) {
  std::lock_guard lock(general_mutex());
  auto [lmath, lm] = general_model(general_lm);
  std::vector<int32> ids{ngram_wid(lm, "<s>")};
  for (auto& w : words) ids.push_back(ngram_wid(lm, w.c_str()));
  ids.push_back(ngram_wid(lm, "</s>"));
  double total = 0;
  for (std::size_t i = 1; i < ids.size(); ++i) {
    if (ids[i] == NGRAM_INVALID_WID) {
      total += kUnknownWordLogProb;
      continue;
    }
    int32 history[2];  // most recent first, up to the first unknown word
    int n = 0;
    for (std::size_t k = 1; k <= 2 && k <= i && ids[i - k] != NGRAM_INVALID_WID; ++k) history[n++] = ids[i - k];
    int32 used = 0;
    total += logmath_log_to_ln(lmath, ngram_ng_score(lm, ids[i], history, n, &used));
  }
  return total / static_cast<double>(ids.size() - 1);
}

std::vector<std::string> sentence_words(const std::vector<std::string>& sentences) {
  std::set<std::string> words;
  for (auto& s : sentences)
    for (auto& w : tokens(s))
      if (w != "*") words.insert(w);
  return {words.begin(), words.end()};
}

std::string replace_words(const std::string& sentence, const std::set<std::string>& words, const std::string& by) {
  std::string out;
  for (auto& w : tokens(sentence)) out += (out.empty() ? "" : " ") + (words.count(w) ? by : w);
  return out;
}

// P(w) = mu Ps(w) + (1 - mu) Pg(w) over the script's words (with </s>) and the common words;
// after a script word h, P(w | h) = lambda Ps(w | h) + (1 - lambda) P(w) for the words seen after
// h, and the rest (a wildcard's share included) by backing off to P(w). After any other word: P(w).
std::string build_arpa(const std::vector<std::string>& sentences, const std::vector<CommonWord>& general,
                       const LanguageModelWeights& weights) {
  const std::string kStart = "<s>", kEnd = "</s>", kAny = "*";
  std::map<std::string, double> script_count;
  std::map<std::string, std::map<std::string, double>> follow;  // h -> successor -> count ("*" too)
  double script_total = 0;
  for (auto& s : sentences) {
    auto t = tokens(s);
    if (t.empty()) continue;
    t.insert(t.begin(), kStart);
    t.push_back(kEnd);
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i] != kAny) script_count[t[i]] += 1, script_total += 1;
      if (t[i - 1] != kAny) follow[t[i - 1]][t[i]] += 1;
    }
  }
  double general_total = 0;
  for (auto& g : general) general_total += g.probability;
  const double mu = script_total > 0 ? (general_total > 0 ? weights.script_unigram : 1.0) : 0.0;
  std::map<std::string, double> unigram;
  for (auto& [w, c] : script_count) unigram[w] += mu * c / script_total;
  for (auto& g : general) unigram[g.word] += (1 - mu) * g.probability / general_total;
  if (!unigram.count(kEnd)) unigram[kEnd] = 1e-3;  // only general words: sentences still end

  std::map<std::string, double> backoff;
  std::vector<std::string> bigrams;
  for (auto& [h, next] : follow) {
    double total = 0;
    for (auto& [w, c] : next) total += c;
    double seen_p = 0, seen_uni = 0;
    for (auto& [w, c] : next) {
      if (w == kAny) continue;
      const double p = weights.script_bigram * c / total + (1 - weights.script_bigram) * unigram[w];
      seen_p += p;
      seen_uni += unigram[w];
      bigrams.push_back(log10_text(p) + " " + h + " " + w);
    }
    backoff[h] = seen_uni < 1 ? std::max(1e-9, (1 - seen_p) / (1 - seen_uni)) : 1e-9;
  }
  std::ostringstream out;
  out << "\\data\\\nngram 1=" << unigram.size() + 1 << "\nngram 2=" << bigrams.size() << "\n\n\\1-grams:\n";
  out << "-99.000000 " << kStart << " " << log10_text(backoff.count(kStart) ? backoff[kStart] : 1.0) << "\n";
  for (auto& [w, p] : unigram) {
    out << log10_text(p) << " " << w;
    if (auto b = backoff.find(w); b != backoff.end()) out << " " << log10_text(b->second);
    out << "\n";
  }
  out << "\n\\2-grams:\n";
  for (auto& b : bigrams) out << b << "\n";
  out << "\n\\end\\\n";
  return out.str();
}

}  // namespace dubravka::asr
