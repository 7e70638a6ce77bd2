// espeak-ng's own lengths for the v7 network's inputs, measured by saying sentences: each vowel where no
// pause follows it (its table length at the reference rate, before a clause's end lengthens it), and the
// pause espeak-ng makes after each punctuation mark.
#include <map>

#include "dubravka/realizer/speech/word_timing.hpp"
#include "timing_detail.hpp"

namespace dubravka::realizer::speech {
using namespace timing_detail;

float TimingNetwork::Lengths::vowel(std::uint32_t code) const {
  auto it = std::lower_bound(vowels.begin(), vowels.end(), code, [](const auto& e, std::uint32_t c) { return e.first < c; });
  return it != vowels.end() && it->first == code ? it->second : 0.0f;
}

float TimingNetwork::Lengths::pause(char mark) const {
  const char* at = std::strchr(kPauseMarks, mark);
  return mark != '\0' && at ? pauses[static_cast<std::size_t>(at - kPauseMarks)] : 0.0f;
}

TimingNetwork::Lengths TimingNetwork::measure_lengths(const std::vector<std::string>& sentences, const std::string& voice, std::size_t max_sentences) {
  std::map<std::uint32_t, std::pair<double, int>> vowel_sum;
  std::array<std::pair<double, int>, 6> pause_sum{};
  Voice v;
  v.name = voice;
  v.rate = kReferenceRate;
  const std::size_t n = std::min(sentences.size(), max_sentences);
  for (std::size_t s = 0; s < n; ++s) {
    // Spread over the list (the first sentences of a corpus file share its style); two sentences said
    // together, so that the pause after a full stop is followed by speech and measured too.
    const std::size_t at = s * sentences.size() / std::max<std::size_t>(n, 1);
    const std::string text = at + 1 < sentences.size() ? sentences[at] + " " + sentences[at + 1] : sentences[at];
    Synthesis syn = Tts::instance().say(text, v);
    const std::vector<SynthPhoneme>& ph = syn.phonemes;
    for (std::size_t k = 0; k + 1 < ph.size(); ++k) {
      const std::string& name = ph[k].name;
      if (name.empty()) continue;
      const bool pause_next = !ph[k + 1].name.empty() && ph[k + 1].name[0] == '_';
      if (name[0] != '_') {
        if (is_vowel_mnemonic(name) && !pause_next) {
          auto& [sum, count] = vowel_sum[phoneme_code(name)];
          sum += ph[k + 1].start - ph[k].start, ++count;
        }
        if (!pause_next || ph[k].word < 0 || static_cast<std::size_t>(ph[k].word) >= syn.words.size()) continue;
        // The pause phonemes after a word that ends in a mark: their length together.
        const std::string& token = syn.words[static_cast<std::size_t>(ph[k].word)].text;
        const char* at = token.empty() ? nullptr : std::strchr(Lengths::kPauseMarks, token.back());
        std::size_t e = k + 1;
        while (e < ph.size() && !ph[e].name.empty() && ph[e].name[0] == '_') ++e;
        if (at && e < ph.size()) {
          auto& [sum, count] = pause_sum[static_cast<std::size_t>(at - Lengths::kPauseMarks)];
          sum += ph[e].start - ph[k + 1].start, ++count;
        }
      }
    }
  }
  Lengths out;
  for (const auto& [code, sc] : vowel_sum)
    if (sc.second >= 3) out.vowels.emplace_back(code, static_cast<float>(sc.first / sc.second));
  for (std::size_t i = 0; i < out.pauses.size(); ++i)
    if (pause_sum[i].second > 0) out.pauses[i] = static_cast<float>(pause_sum[i].first / pause_sum[i].second);
  return out;
}

}  // namespace dubravka::realizer::speech
