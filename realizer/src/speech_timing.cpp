#include "dubravka/realizer/speech_timing.hpp"

#include <algorithm>
#include <cctype>

namespace dubravka::realizer {
namespace {

bool is_vowel(unsigned char c) {
  switch (std::tolower(c)) {
    case 'a': case 'e': case 'i': case 'o': case 'u': case 'y': return true;
    default: return c >= 0x80;  // inside a UTF-8 letter (č, ć, š, ž ...): count as vowel-ish, stays bounded
  }
}

}  // namespace

int EstimatedSpeechTiming::syllables(const std::string& word) {
  int groups = 0;
  bool in_group = false;
  bool any_alnum = false;
  for (unsigned char c : word) {
    if (std::isalnum(c) || c >= 0x80) any_alnum = true;
    bool vowel = std::isalpha(c) ? is_vowel(c) : false;
    if (vowel && !in_group) ++groups;
    in_group = vowel;
    if (std::isdigit(c)) ++groups;  // "16" is read out: roughly a syllable a digit
  }
  if (!any_alnum) return 0;
  return std::max(groups, 1);
}

SpeechTimes EstimatedSpeechTiming::time(const std::vector<std::string>& words, const std::string&) const {
  SpeechTimes out;
  out.word_starts.reserve(words.size());
  double t = 0;
  for (const std::string& word : words) {
    out.word_starts.push_back(t);
    int n = syllables(word);
    if (n > 0) t += std::max(rate_.min_word_seconds, n / rate_.syllables_per_second);
    char last = word.empty() ? ' ' : word.back();
    if (last == ',' || last == ';' || last == ':') t += rate_.comma_pause;
    if (last == '.' || last == '!' || last == '?') t += rate_.sentence_pause;
  }
  out.duration = t;
  return out;
}

}  // namespace dubravka::realizer
