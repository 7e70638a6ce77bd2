// What the word-timing network reads: an utterance cut into its sentences, numbers read out.
#include <array>
#include <cctype>

#include "dubravka/realizer/speech/word_timing.hpp"
#include "utf8.hpp"

namespace dubravka::realizer::speech {
namespace {

constexpr std::array<const char*, 20> kOnes = {"zero",    "one",     "two",       "three",    "four",     "five",    "six",
                                               "seven",   "eight",   "nine",      "ten",      "eleven",   "twelve",  "thirteen",
                                               "fourteen", "fifteen", "sixteen",  "seventeen", "eighteen", "nineteen"};
constexpr std::array<const char*, 10> kTens = {"", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"};

void below_hundred(int n, std::vector<std::string>& out) {
  if (n < 20) {
    out.emplace_back(kOnes[static_cast<std::size_t>(n)]);
    return;
  }
  out.emplace_back(kTens[static_cast<std::size_t>(n / 10)]);
  if (n % 10) out.emplace_back(kOnes[static_cast<std::size_t>(n % 10)]);
}

// 1..999, "and" before the tens as espeak-ng's British English says it ("five hundred and sixteen").
void below_thousand(int n, std::vector<std::string>& out) {
  if (n >= 100) {
    out.emplace_back(kOnes[static_cast<std::size_t>(n / 100)]);
    out.emplace_back("hundred");
    if (n % 100) out.emplace_back("and");
  }
  if (n % 100 || n < 100) below_hundred(n % 100, out);
}

// The words espeak-ng's English says for a whole number below a million: 1516 "one thousand five hundred
// and sixteen", but 1900-1999 "nineteen hundred and ninety one" (checked with espeak-ng -x).
std::vector<std::string> english_number(int n) {
  std::vector<std::string> out;
  if (n >= 1900 && n <= 1999) {
    out = {"nineteen", "hundred"};
    if (n % 100) out.emplace_back("and"), below_hundred(n % 100, out);
    return out;
  }
  if (n >= 1000) {
    below_thousand(n / 1000, out);
    out.emplace_back("thousand");
    int rest = n % 1000;
    if (rest > 0 && rest < 100) out.emplace_back("and");
    if (rest > 0) below_thousand(rest, out);
    return out;
  }
  if (n == 0) return {"zero"};
  below_thousand(n, out);
  return out;
}

// A token that is a whole number with punctuation around it: its digits ("1516," -> "1516").
std::string_view number_core(std::string_view token, std::size_t& first, std::size_t& last) {
  first = 0, last = token.size();
  while (first < last && std::ispunct(static_cast<unsigned char>(token[first]))) ++first;
  while (last > first && std::ispunct(static_cast<unsigned char>(token[last - 1]))) --last;
  std::string_view core = token.substr(first, last - first);
  if (core.empty() || core.size() > 6) return {};
  for (char c : core)
    if (!std::isdigit(static_cast<unsigned char>(c))) return {};
  return core;
}

// "Mr. Smith", "e.g. this", "St. Blaise": the full stop of a short abbreviation does not end the sentence.
// As the corpus splits sentences (sentences_of): the token ends in . ! or ? itself, not in a quote after it.
bool ends_sentence(const std::string& token) {
  if (token.empty() || std::string_view(".!?").find(token.back()) == std::string_view::npos) return false;
  int p = punctuation_class(token);
  if (p < 2 || p > 4) return false;
  if (p != 2) return true;
  std::string core = core_word(token);
  if (core == "mr" || core == "mrs" || core == "dr" || core == "st" || core == "vs" || core == "etc") return false;
  if (core.find('.') != std::string::npos) return false;
  return !(utf8_length(core) == 1 && std::isupper(static_cast<unsigned char>(token[token.find_first_not_of("\"'(")])));
}

}  // namespace

TimingUnits timing_units(const std::vector<std::string>& words, bool read_numbers) {
  TimingUnits u;
  u.sentences.emplace_back();
  u.owners.emplace_back();
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& token = words[i];
    std::size_t first = 0, last = 0;
    std::string_view digits = read_numbers ? number_core(token, first, last) : std::string_view();
    if (!digits.empty()) {
      std::vector<std::string> spoken = english_number(std::stoi(std::string(digits)));
      spoken.front().insert(0, token.substr(0, first));  // an opening quote stays before the number
      spoken.back() += token.substr(last);               // its punctuation stays after it
      for (std::string& w : spoken) u.sentences.back().push_back(std::move(w)), u.owners.back().push_back(i);
    } else {
      u.sentences.back().push_back(token);
      u.owners.back().push_back(i);
    }
    if (ends_sentence(token) && i + 1 < words.size()) u.sentences.emplace_back(), u.owners.emplace_back();
  }
  if (u.sentences.back().empty()) u.sentences.pop_back(), u.owners.pop_back();
  return u;
}

}  // namespace dubravka::realizer::speech
