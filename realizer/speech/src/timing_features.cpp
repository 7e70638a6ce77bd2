// TimingNetwork inputs: the hashed sparse features and the dense ones of one word in its sentence.
#include "dubravka/realizer/speech/word_timing.hpp"

#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

TimingNetwork::Sentence::Sentence(const std::vector<std::string>& w) : words(w) {
  letters.reserve(w.size());
  punct.reserve(w.size());
  for (const std::string& token : w) letters.push_back(code_points(core_word(token))), punct.push_back(punctuation_class(token));
}

TimingNetwork::Features TimingNetwork::features(const Sentence& sentence, std::size_t i) {
  Features f;
  const std::vector<std::string>& words = sentence.words;
  const std::string& token = words[i];
  const std::size_t n = words.size();
  static const std::vector<std::uint32_t> kNone;
  auto letters = [&](std::size_t k) -> const std::vector<std::uint32_t>& { return k < n ? sentence.letters[k] : kNone; };
  auto punctuation = [&](std::size_t k) { return sentence.punct[k]; };
  const std::vector<std::uint32_t>& cps = letters(i);
  const std::vector<std::uint32_t>& prev = i > 0 ? letters(i - 1) : kNone;
  const std::vector<std::uint32_t>& next = letters(i + 1);
  std::vector<std::uint32_t> framed;
  framed.reserve(cps.size() + 2);
  framed.push_back('^');
  framed.insert(framed.end(), cps.begin(), cps.end());
  framed.push_back('$');
  auto add = [&](std::uint32_t h) {
    if (f.n_sparse < static_cast<int>(f.sparse.size())) f.sparse[static_cast<std::size_t>(f.n_sparse++)] = static_cast<std::uint16_t>(h % kBuckets);
  };
  const int punct = punctuation(i);
  if (!cps.empty()) {
    add(hash_ngram(cps.data(), static_cast<int>(cps.size()), 0x5157u));  // the whole word
    // The neighbours as words: stress, reduction and linking depend on them.
    if (!next.empty()) add(hash_ngram(next.data(), static_cast<int>(next.size()), 0x4e58u));
    if (!prev.empty()) add(hash_ngram(prev.data(), static_cast<int>(prev.size()), 0x5052u));
    const std::vector<std::uint32_t>& after = punct == 0 ? letters(i + 2) : kNone;
    if (!after.empty()) add(hash_ngram(after.data(), static_cast<int>(after.size()), 0x4e32u));  // the word after next
    // The next word's first letters: the final consonant moves into a vowel-initial word ("town_is").
    if (!next.empty() && punct == 0) add(hash_ngram(next.data(), std::min<int>(2, static_cast<int>(next.size())), 0x4649u));
    std::uint32_t wp = static_cast<std::uint32_t>(punct) + 0x7000u;
    add(hash_ngram(cps.data(), static_cast<int>(cps.size()), wp));  // the word before its punctuation
    for (int g = 4; g >= 1; --g)
      for (std::size_t k = 0; k + static_cast<std::size_t>(g) <= framed.size(); ++k)
        if (g > 1 || (k > 0 && k + 1 < framed.size())) add(hash_ngram(framed.data() + k, g, static_cast<std::uint32_t>(g)));
  }
  const int len = static_cast<int>(cps.size());
  int groups = 0, digits = 0, upper = 0, tail = 0;
  bool in_group = false;
  for (std::uint32_t c : cps) {
    bool v = is_vowel_cp(c);
    if (v && !in_group) ++groups;
    in_group = v;
    tail = v ? 0 : tail + 1;
    if (c < 128 && std::isdigit(static_cast<int>(c))) ++digits;
  }
  for (std::uint32_t c : code_points(token))
    if (c < 128 && std::isupper(static_cast<int>(c))) ++upper;
  // The clause around the word: from after the previous punctuation to the next punctuated word.
  std::size_t until = 0, clause_end = n - 1;
  for (std::size_t k = i; k < n; ++k, ++until)
    if (punctuation(k) != 0) { clause_end = k; break; }
  std::size_t clause_start = i;
  while (clause_start > 0 && punctuation(clause_start - 1) == 0) --clause_start;
  int clauses = 0;
  for (std::size_t k = 0; k < i; ++k) clauses += punctuation(k) != 0;
  const int terminator = punctuation(clause_end);
  auto& d = f.dense;
  d[0] = len / 10.0f;
  d[1] = d[0] * d[0];
  d[2] = groups / 5.0f;
  d[3] = digits / 4.0f;
  d[4] = digits > 0;
  d[5] = len > 1 && upper == len;
  d[6] = upper > 0;
  d[static_cast<std::size_t>(7 + punct)] = 1;
  d[13] = i == 0;
  d[14] = i + 1 == n;
  d[15] = static_cast<float>(i) / 20.0f;
  d[16] = static_cast<float>(n - 1 - i) / 20.0f;
  d[17] = i > 0 && punctuation(i - 1) != 0;
  d[18] = next.size() / 10.0f;
  d[19] = !next.empty() && is_vowel_cp(next[0]);
  d[20] = std::min<std::size_t>(until, 8) / 8.0f;
  d[21] = token.find('\'') != std::string::npos;
  d[22] = token.find('-') != std::string::npos;
  d[23] = prev.size() / 10.0f;
  d[24] = digits * digits / 16.0f;
  d[25] = tail / 4.0f;
  d[26] = len <= 3;
  d[27] = std::min(clauses, 5) / 5.0f;
  d[static_cast<std::size_t>(28 + terminator)] = 1;  // how the clause ends (its intonation)
  d[34] = static_cast<float>(std::min<std::size_t>(clause_end - clause_start + 1, 24)) / 12.0f;
  d[35] = static_cast<float>(std::min<std::size_t>(i - clause_start, 24)) / 12.0f;
  d[36] = until == 1;  // the clause's last word comes next: where its last stress tends to fall
  d[37] = !prev.empty() && is_vowel_cp(prev.back());
  d[38] = !cps.empty() && is_vowel_cp(cps.front());
  d[39] = clause_start == 0 && clause_end + 1 == n;  // a sentence of one clause
  return f;
}

}  // namespace dubravka::realizer::speech
