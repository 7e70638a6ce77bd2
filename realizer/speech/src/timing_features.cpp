// TimingNetwork inputs: the hashed sparse features and the dense ones of one word in its sentence,
// from its letters and from espeak-ng's phonemes for it (what the synthesizer will really say: "1516"
// is "one thousand five hundred and sixteen", "St." is "saint").
#include <string_view>

#include "dubravka/realizer/speech/word_timing.hpp"
#include "timing_detail.hpp"
#include "utf8.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

namespace {

bool starts_lower_case(const std::string& token) {
  std::size_t a = 0;
  while (a < token.size() && std::ispunct(static_cast<unsigned char>(token[a]))) ++a;
  if (a == token.size()) return false;
  std::uint32_t c = code_points(std::string_view(token).substr(a, 4)).front();
  return c < 128 ? std::islower(static_cast<int>(c)) != 0 : (lower_cp(c) == c && c >= 0xC0);
}

// "Man. manual": one full stop, the next word in lower case.
bool dot_before_lower_case(const std::string& token, const std::string& next) {
  return token.size() >= 2 && token.back() == '.' && token[token.size() - 2] != '.' && starts_lower_case(next);
}

// v7: espeak-ng lengthens a clause's last syllable from its vowel's table length, by how the clause
// ends; the measured lengths of that vowel and of the pause, by kind of end, let unseen words share it.
void lengthening_inputs(const TimingNetwork::Lengths& lengths, const std::vector<TimingNetwork::Phoneme>& ph, bool clause_final,
                        char mark, bool last_word, std::array<float, TimingNetwork::kDense>& d) {
  float own = 0;  // the word's vowels at their table lengths
  for (const TimingNetwork::Phoneme& p : ph)
    if (p.vowel) own += lengths.vowel(p.code);
  d[67] = own / 0.3f;
  if (!clause_final || ph.empty()) return;
  std::size_t v = ph.size();
  while (v > 0 && !ph[v - 1].vowel) --v;
  if (v == 0) return;
  const TimingNetwork::Phoneme& vowel = ph[v - 1];
  const float len = lengths.vowel(vowel.code) / 0.1f;
  const float pause = lengths.pause(mark) / 0.3f;
  d[60] = len;
  d[61] = mark == ',' || mark == ';' || mark == ':' ? len : 0.0f;
  d[62] = mark == '.' || mark == '?' || mark == '!' ? len : 0.0f;
  d[63] = last_word ? len : 0.0f;
  d[64] = pause;
  d[65] = static_cast<float>(vowel.stress) / 2.0f;
  d[66] = static_cast<float>(ph.size() - v) / 3.0f;  // the sounds after it
}

}  // namespace

std::vector<TimingNetwork::Phoneme> TimingNetwork::parse_phonemes(const std::string& mnemonics) {
  std::vector<Phoneme> out;
  int word = 0;
  std::size_t i = 0;
  while (i < mnemonics.size()) {
    char c = mnemonics[i];
    if (c == ' ') { ++word, ++i; continue; }
    if (c == '_' || c == '#') { ++i; continue; }  // '#': a pause after the token (pauses_after())
    std::size_t j = i;
    while (j < mnemonics.size() && mnemonics[j] != '_' && mnemonics[j] != ' ') ++j;
    std::string_view m(mnemonics.data() + i, j - i);
    i = j;
    Phoneme p;
    p.word = word;
    // Stress marks before the phoneme: ' primary, , secondary; % and = mark unstressed syllables.
    while (!m.empty() && std::string_view("',%=").find(m.front()) != std::string_view::npos) {
      if (m.front() == '\'') p.stress = 2;
      else if (m.front() == ',' && p.stress == 0) p.stress = 1;
      m.remove_prefix(1);
    }
    if (m.empty()) continue;
    p.code = phoneme_code(m);
    p.vowel = is_vowel_mnemonic(m);
    p.long_vowel = p.vowel && (m.find(':') != std::string_view::npos ||
                               (m.size() >= 2 && (std::isalpha(static_cast<unsigned char>(m[1])) || m[1] == '@') && m[1] != '2'));
    out.push_back(p);
  }
  return out;
}

TimingNetwork::Sentence::Sentence(const std::vector<std::string>& w, const std::vector<std::string>& ph, bool is_first, bool is_followed)
    : words(w), first(is_first), followed(is_followed) {
  letters.reserve(w.size());
  punct.reserve(w.size());
  phonemes.reserve(w.size());
  pauses.reserve(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    letters.push_back(code_points(core_word(w[i])));
    // espeak-ng does not end a clause at a full stop before a lower-case word ("Man. manual"): no pause.
    punct.push_back(i + 1 < w.size() && dot_before_lower_case(w[i], w[i + 1]) ? 0 : punctuation_class(w[i]));
    phonemes.push_back(i < ph.size() ? parse_phonemes(ph[i]) : std::vector<Phoneme>{});
    pauses.push_back(i < ph.size() ? pauses_after(ph[i]) : 0);
  }
}

namespace {

// The punctuation after a token's letters ("walls;" ";", "end...\"" "...\""), hashed; 0 without any.
std::uint32_t trailing_punctuation(const std::string& token) {
  std::size_t b = token.size();
  while (b > 0 && static_cast<unsigned char>(token[b - 1]) < 0x80 && !std::isalnum(static_cast<unsigned char>(token[b - 1]))) --b;
  if (b == token.size() || b == 0) return 0;
  std::uint32_t h = 2166136261u;
  for (std::size_t k = b; k < token.size(); ++k) h = (h ^ static_cast<unsigned char>(token[k])) * 16777619u;
  return h | 1u;
}

// The punctuation before a token's letters ("(see" "(", "\"Yes" "\""), hashed; 0 without any.
std::uint32_t leading_punctuation(const std::string& token) {
  std::size_t a = 0;
  while (a < token.size() && static_cast<unsigned char>(token[a]) < 0x80 && !std::isalnum(static_cast<unsigned char>(token[a]))) ++a;
  if (a == 0 || a == token.size()) return 0;
  std::uint32_t h = 2166136261u;
  for (std::size_t k = 0; k < a; ++k) h = (h ^ static_cast<unsigned char>(token[k])) * 16777619u;
  return h | 1u;
}

// "Mr. Smith", "e.g. this", "St. Blaise": the full stop of a short abbreviation does not end the sentence.
bool ends_sentence(const std::string& token, const std::string* next) {
  if (token.empty() || std::string_view(".!?").find(token.back()) == std::string_view::npos) return false;
  if (next && dot_before_lower_case(token, *next)) return false;
  int p = punctuation_class(token);
  if (p < 2 || p > 4) return false;
  if (p != 2) return true;
  std::string core = core_word(token);
  if (core == "mr" || core == "mrs" || core == "dr" || core == "st" || core == "vs" || core == "etc") return false;
  if (core.find('.') != std::string::npos) return false;
  std::size_t first = token.find_first_not_of("\"'(");
  return !(utf8_length(core) == 1 && first != std::string::npos && std::isupper(static_cast<unsigned char>(token[first])));
}

}  // namespace

std::vector<std::size_t> TimingNetwork::sentence_starts(const std::vector<std::string>& words) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i + 1 < words.size(); ++i)
    if (ends_sentence(words[i], &words[i + 1])) starts.push_back(i + 1);
  starts.push_back(words.size());
  return starts;
}

std::vector<TimingNetwork::Features> TimingNetwork::utterance_features(const std::vector<std::string>& words,
                                                                       const std::vector<std::string>& phonemes, const Lengths* lengths,
                                                                       bool identity_on_final) {
  std::vector<Features> out;
  out.reserve(words.size());
  std::vector<std::size_t> starts = sentence_starts(words);
  for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
    auto a = static_cast<std::ptrdiff_t>(starts[s]), b = static_cast<std::ptrdiff_t>(starts[s + 1]);
    std::vector<std::string> w(words.begin() + a, words.begin() + b);
    std::vector<std::string> p;
    if (phonemes.size() == words.size()) p.assign(phonemes.begin() + a, phonemes.begin() + b);
    Sentence sentence(w, p, s == 0, s + 2 < starts.size());
    if (sentence.followed && phonemes.size() == words.size()) sentence.following = parse_phonemes(phonemes[starts[s + 1]]);
    sentence.lengths = lengths;
    sentence.identity_on_final = identity_on_final;
    for (std::size_t i = 0; i < w.size(); ++i) out.push_back(features(sentence, i));
  }
  return out;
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
  // espeak-ng's phonemes: each with its stress, pairs, the whole string, the edges next to the neighbours.
  static const std::vector<Phoneme> kNoPhonemes;
  const std::vector<Phoneme>& ph = sentence.phonemes[i];
  const std::vector<Phoneme>& next_ph = i + 1 < n ? sentence.phonemes[i + 1] : kNoPhonemes;
  const std::vector<Phoneme>& prev_ph = i > 0 ? sentence.phonemes[i - 1] : kNoPhonemes;
  auto mix = [](std::uint32_t a, std::uint32_t b) { std::uint32_t v[2] = {a, b}; return hash_ngram(v, 2, 0x9e37u); };
  std::uint32_t whole = 0x1234u;
  int vowels = 0, primary = 0, secondary = 0, long_vowels = 0;
  for (std::size_t k = 0; k < ph.size(); ++k) {
    const Phoneme& p = ph[k];
    add(mix(p.code, 0x100u + static_cast<std::uint32_t>(p.stress)));
    if (k > 0) add(mix(mix(ph[k - 1].code, p.code), 0x200u + static_cast<std::uint32_t>(p.stress)));
    whole = mix(whole, p.code * 3u + static_cast<std::uint32_t>(p.stress));
    vowels += p.vowel, primary += p.stress == 2, secondary += p.stress == 1, long_vowels += p.long_vowel;
  }
  // The punctuation as written: espeak-ng's pause differs within a class (, 150 ms, ; and : 225 ms,
  // . and ? 301 ms, ! 339 ms at 175 wpm), and an opening quote or bracket of the next token adds one.
  const std::uint32_t written = trailing_punctuation(token);
  const std::uint32_t next_lead = i + 1 < n ? leading_punctuation(words[i + 1]) : 0u;
  if (written) add(mix(written, 0x700u));
  if (next_lead) add(mix(next_lead, 0x710u));
  // A clause's last word is lengthened from its last vowel on: its sounds there, by how the clause ends.
  const bool clause_final = punct != 0 || i + 1 == n;
  const bool identity = sentence.identity_on_final || !clause_final;
  if (clause_final && !ph.empty()) {
    const std::uint32_t end_kind = i + 1 == n ? (sentence.followed ? 0x810u : 0x820u) : 0x830u + written % 64u;
    std::size_t last_vowel = ph.size();
    for (std::size_t k = ph.size(); k-- > 0;)
      if (ph[k].vowel) { last_vowel = k; break; }
    const std::size_t from = last_vowel == ph.size() ? 0 : last_vowel;
    for (std::size_t k = from; k < ph.size(); ++k)
      add(mix(mix(ph[k].code, static_cast<std::uint32_t>(ph[k].stress)), end_kind + static_cast<std::uint32_t>(k - from) * 0x1000u));
    if (identity) add(mix(whole, end_kind));
    // The rhyme as one unit (its sounds from the last vowel on): lengthened together, shared by many words.
    std::uint32_t rhyme = 0x1f00u;
    for (std::size_t k = from; k < ph.size(); ++k) rhyme = mix(rhyme, ph[k].code * 3u + static_cast<std::uint32_t>(ph[k].stress));
    add(mix(rhyme, end_kind));
    add(mix(rhyme, 0x1f10u + static_cast<std::uint32_t>(punct)));
    // The sound after the pause: a voiceless stop starts ~35 ms later than a voiced one, a vowel earlier.
    const std::vector<Phoneme>& after = i + 1 < n ? next_ph : sentence.following;
    if (!after.empty()) {
      const std::uint32_t first = after.front().code;
      add(mix(first, 0xb00u + static_cast<std::uint32_t>(punct)));
      add(mix(mix(first, written), 0xb10u));
      add(mix(mix(ph.back().code, first), 0xb20u + static_cast<std::uint32_t>(punct)));
      if (after.size() > 1) add(mix(mix(first, after[1].code), 0xb30u + static_cast<std::uint32_t>(punct)));
    }
  }
  // espeak's own pause before the next word inside the clause ($pause words: "and", "which"...).
  const int pause = sentence.pauses[i];
  if (pause > 0) {
    add(mix(0xa00u, static_cast<std::uint32_t>(pause)));
    if (!ph.empty()) add(mix(mix(ph.back().code, 0xa10u), static_cast<std::uint32_t>(pause)));
    if (!next.empty()) add(hash_ngram(next.data(), static_cast<int>(next.size()), 0xa20u));
  }
  if (!ph.empty()) {
    if (identity) add(mix(whole, 0x300u));
    add(mix(mix(ph.back().code, 0x400u), static_cast<std::uint32_t>(punct)));  // the last sound before a pause
    if (!next_ph.empty() && punct == 0) add(mix(mix(ph.back().code, next_ph.front().code), 0x500u));  // linking
    if (!prev_ph.empty() && (i == 0 || punctuation(i - 1) == 0)) add(mix(mix(prev_ph.back().code, ph.front().code), 0x600u));
  }
  if (!cps.empty() && identity) {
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
  }
  if (!cps.empty()) {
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
  d[40] = sentence.followed && i + 1 == n;           // its pause leads to the next sentence, not to the end
  d[41] = !sentence.first && i == 0;                 // a sentence after a pause
  d[42] = static_cast<float>(ph.size()) / 10.0f;
  d[43] = vowels / 5.0f;
  d[44] = primary / 3.0f;
  d[45] = secondary / 3.0f;
  d[46] = ph.empty() ? 0.0f : ph.back().word / 4.0f;  // the words a token is read as ("1516": four)
  d[47] = long_vowels / 3.0f;
  d[48] = ph.empty();
  d[49] = static_cast<float>(next_ph.size()) / 10.0f;
  d[50] = !ph.empty() && ph.back().vowel;
  d[51] = !next_ph.empty() && next_ph.front().vowel;
  const char last = token.empty() ? '\0' : token.back();
  d[52] = last == ';' || last == ':';
  d[53] = last == '!';
  d[54] = token.size() >= 3 && token.compare(token.size() - 3, 3, "...") == 0;
  d[55] = next_lead != 0;
  d[56] = i + 1 < n && starts_lower_case(words[i + 1]);
  d[57] = i + 1 < n && !sentence.letters[i + 1].empty() && sentence.letters[i + 1].front() < 128 &&
          std::isdigit(static_cast<int>(sentence.letters[i + 1].front()));
  d[58] = static_cast<float>(pause) / 2.0f;
  d[59] = i > 0 && sentence.pauses[i - 1] > 0;  // the word after such a pause
  if (sentence.lengths) lengthening_inputs(*sentence.lengths, ph, punct != 0 || i + 1 == n, last, i + 1 == n, d);
  return f;
}

}  // namespace dubravka::realizer::speech
