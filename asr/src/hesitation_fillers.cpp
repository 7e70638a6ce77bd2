#include "hesitation_fillers.hpp"

#include <algorithm>

namespace dubravka::asr::detail {

const std::vector<std::string>& hesitation_words() {
  static const std::vector<std::string> words = {"um", "uh", "er", "hmm", "mm"};
  return words;
}

bool is_hesitation(const std::string& w) {
  auto& h = hesitation_words();
  return std::find(h.begin(), h.end(), w) != h.end();
}

}  // namespace dubravka::asr::detail
