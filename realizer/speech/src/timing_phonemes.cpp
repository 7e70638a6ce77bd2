// The network's phoneme input: espeak-ng's reading of the whole text (phonemes in context and the pauses
// it makes inside a clause) cut back into the tokens, by aligning it with each token's reading alone.
#include <algorithm>
#include <string_view>

#include "dubravka/realizer/speech/tts.hpp"
#include "dubravka/realizer/speech/word_timing.hpp"

namespace dubravka::realizer::speech {

namespace {

// A phoneme's mnemonic without its stress marks: what must agree between the two readings.
std::string_view bare(std::string_view m) {
  while (!m.empty() && std::string_view("',%=").find(m.front()) != std::string_view::npos) m.remove_prefix(1);
  return m;
}

struct Spoken {
  std::string text;      // the mnemonic with its stress
  bool word_start = false;
  int pauses_after = 0;  // espeak's pause phonemes (_: _! _) right after it
};

}  // namespace

std::vector<std::string> TimingNetwork::phonemes_in_context(const std::vector<std::string>& alone, const std::string& stream) {
  // Each token alone: its phonemes ('_' between them, ' ' between the words it is read as).
  std::vector<std::string_view> a_key;
  std::vector<std::size_t> a_token;
  for (std::size_t t = 0; t < alone.size(); ++t) {
    std::string_view s = alone[t];
    for (std::size_t i = 0; i < s.size();) {
      std::size_t j = s.find_first_of("_ ", i);
      if (j == std::string_view::npos) j = s.size();
      std::string_view k = bare(s.substr(i, j - i));
      if (!k.empty()) a_key.push_back(k), a_token.push_back(t);
      i = j + 1;
    }
  }
  // The text read whole.
  std::vector<Spoken> b;
  for (std::size_t i = 0; i < stream.size();) {
    std::size_t j = stream.find_first_of("| ", i);
    if (j == std::string::npos) j = stream.size();
    std::string_view m(stream.data() + i, j - i);
    const bool starts_word = i == 0 || stream[i - 1] == ' ';
    i = j + 1;
    if (m.empty()) continue;
    if (m.front() == '_') {
      if (!b.empty()) ++b.back().pauses_after;
      continue;
    }
    if (bare(m).empty()) continue;
    b.push_back({std::string(m), starts_word, 0});
  }
  const std::size_t n = a_key.size(), m = b.size();
  if (n == 0 || m == 0 || (n + 1) * (m + 1) > (1u << 22)) return alone;
  // Edit distance between the two phoneme sequences; the path gives each spoken phoneme its token.
  std::vector<std::uint16_t> d((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> std::uint16_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = static_cast<std::uint16_t>(i);
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = static_cast<std::uint16_t>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const int same = a_key[i - 1] == bare(b[j - 1].text) ? 0 : 1;
      at(i, j) = static_cast<std::uint16_t>(std::min({at(i - 1, j - 1) + same, at(i - 1, j) + 1, at(i, j - 1) + 1}));
    }
  std::vector<std::size_t> token(m, alone.size());
  for (std::size_t i = n, j = m; j > 0;) {
    const int same = i > 0 && a_key[i - 1] == bare(b[j - 1].text) ? 0 : 1;
    if (i > 0 && at(i, j) == at(i - 1, j - 1) + same) token[--j] = a_token[--i];
    else if (i > 0 && at(i, j) == at(i - 1, j) + 1) --i;
    else --j;  // a sound only the whole reading has (a link): it goes with its neighbour
  }
  for (std::size_t j = 0; j < m; ++j)
    if (token[j] == alone.size()) token[j] = j > 0 ? token[j - 1] : a_token.front();
  for (std::size_t j = m; j-- > 1;)  // tokens stay in order (a leading inserted sound took the first token)
    if (token[j - 1] > token[j]) token[j - 1] = token[j];
  std::vector<std::string> out(alone.size());
  for (std::size_t j = 0; j < m; ++j) {
    std::string& s = out[token[j]];
    if (!s.empty()) s += b[j].word_start && j > 0 && token[j - 1] == token[j] ? ' ' : '_';
    s += b[j].text;
    for (int p = 0; p < b[j].pauses_after; ++p) s += "_#";
  }
  return out;
}

int TimingNetwork::pauses_after(const std::string& mnemonics) {
  return static_cast<int>(std::count(mnemonics.begin(), mnemonics.end(), '#'));
}

}  // namespace dubravka::realizer::speech
