// Words the script does not hold, in a visitor's question: a typing slip of a known word, or a
// WordNet relative of one ("basilica" is a kind of church), stands in for it at a lower weight.
#include <algorithm>

#include "retrieval.hpp"
#include "retrieval_lexicon.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

// A slip is the word the visitor meant; a relative only says something near it.
constexpr double kSlipWeight = 1.0;
constexpr double kRelativeWeight = 0.5;
// The relatives' known terms kept, commonest sense first: more would let one unknown word point everywhere.
constexpr std::size_t kRelatives = 2;

// One letter added, dropped, changed, or two neighbours swapped (optimal string alignment distance 1).
bool one_slip(const std::string& a, const std::string& b) {
  if (a == b) return false;
  const auto& s = a.size() <= b.size() ? a : b;
  const auto& l = a.size() <= b.size() ? b : a;
  if (l.size() - s.size() > 1) return false;
  std::size_t i = 0;
  while (i < s.size() && s[i] == l[i]) ++i;
  if (s.size() == l.size()) {
    if (s.compare(i + 1, std::string::npos, l, i + 1) == 0) return true;  // changed
    return i + 1 < s.size() && s[i] == l[i + 1] && s[i + 1] == l[i] && s.compare(i + 2, std::string::npos, l, i + 2) == 0;
  }
  return s.compare(i, std::string::npos, l, i + 1) == 0;  // dropped or added
}

}  // namespace

Retriever::StandIn Retriever::stand_in(const std::string& lower_word, const std::string& state,
                                       const std::vector<std::string>& that, const std::vector<std::string>& topic) const {
  return stand_in(lower_word, index_for(state, that, topic));
}

Retriever::StandIn Retriever::stand_in(const std::string& lower_word, const Index& x) const {
  StandIn out;
  auto known = [&](const std::vector<std::string>& words) {
    std::vector<std::string> kept;
    for (auto& t : terms(words))
      if (x.df.count(t) && std::find(out.terms.begin(), out.terms.end(), t) == out.terms.end()) kept.push_back(t);
    return kept;
  };
  if (lower_word.size() >= 5) {
    for (auto& v : vocabulary_) {  // sorted: the first slip found is always the same one
      if (!one_slip(lower_word, v)) continue;
      out.terms = known({v});
      if (out.terms.empty()) continue;
      out.weight = kSlipWeight;
      return out;
    }
  }
  for (auto& lemma : Lexicon::wordnet().related(lower_word)) {
    for (auto& t : known(normalise_input(lemma))) {
      if (out.terms.size() < kRelatives) out.terms.push_back(t);
    }
    if (out.terms.size() >= kRelatives) break;
  }
  if (!out.terms.empty()) out.weight = kRelativeWeight;
  return out;
}

}  // namespace dubravka::dialogue
