#include "hesitation.hpp"

#include <algorithm>
#include <array>
#include <string_view>

namespace dubravka::dialogue {

namespace {

// Sounds that carry no words. Not "oh" or "well" (answers of their own), nor "mhm" (a yes), nor
// "home" (a word the recognizer may hear for "hmm": the dialogue cannot tell it from a real one).
constexpr std::array<std::string_view, 17> kFillers = {"UM",  "UMM", "UHM", "UH",  "UHH", "ER", "ERR", "ERM", "EHM",
                                                       "HM",  "HMM", "HMMM", "AH", "AHM", "EH", "MM",  "MMM"};
constexpr std::size_t kLongestRepeat = 3;  // words in a phrase said twice ("where is the where is the")

bool is_filler(const std::string& w) { return std::find(kFillers.begin(), kFillers.end(), w) != kFillers.end(); }

// "where is the sponza I mean the rectors palace": the repair (after I MEAN) replaces what was said
// from the last word it starts with ("THE SPONZA"), or else the one word before the marker, which may
// begin with NO or SORRY. Only between words: "I mean" at either end ("what I mean") is left alone.
void repair(std::vector<std::string>& w) {
  for (std::size_t k = 1; k + 2 < w.size(); ++k) {
    if (w[k] != "I" || w[k + 1] != "MEAN") continue;
    std::size_t marker = k;
    if (marker > 1 && (w[marker - 1] == "NO" || w[marker - 1] == "SORRY")) --marker;
    std::size_t from = marker - 1;
    for (std::size_t j = marker; j-- > 0;)
      if (w[j] == w[k + 2]) {
        from = j;
        break;
      }
    w.erase(w.begin() + static_cast<std::ptrdiff_t>(from), w.begin() + static_cast<std::ptrdiff_t>(k + 2));
    k = from;
  }
}

}  // namespace

Hesitations::Hesitations(const Script& script) {
  for (auto& c : script.categories) {
    const auto& p = c.pattern;
    pattern_words_.insert(p.begin(), p.end());
    for (std::size_t n = 1; n <= kLongestRepeat; ++n)
      for (std::size_t i = 0; i + 2 * n <= p.size(); ++i)
        if (std::equal(p.begin() + i, p.begin() + i + n, p.begin() + i + n))
          pattern_repeats_.insert({p.begin() + i, p.begin() + i + n});
  }
}

std::vector<std::string> Hesitations::clean(std::vector<std::string> words) const {
  std::erase_if(words, [&](const std::string& w) { return is_filler(w) && !pattern_words_.count(w); });
  repair(words);
  // A phrase said twice running, shortest first, until none is left ("the the" inside "is the is the").
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t n = 1; n <= kLongestRepeat && !changed; ++n)
      for (std::size_t i = 0; i + 2 * n <= words.size(); ++i) {
        auto from = words.begin() + static_cast<std::ptrdiff_t>(i), mid = from + static_cast<std::ptrdiff_t>(n);
        if (!std::equal(from, mid, mid) || pattern_repeats_.count({from, mid})) continue;
        words.erase(mid, mid + static_cast<std::ptrdiff_t>(n));
        changed = true;
        break;
      }
  }
  return words;
}

}  // namespace dubravka::dialogue
