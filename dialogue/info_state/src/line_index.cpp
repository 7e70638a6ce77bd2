#include "line_index.hpp"

#include <algorithm>

namespace dubravka::dialogue {

LineIndex::LineIndex(std::string_view text) : size_(text.size()) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') line_starts_.push_back(i + 1);
  }
}

std::pair<int, int> LineIndex::at(std::ptrdiff_t offset) const {
  std::size_t o = offset < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(offset), size_);
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), o);
  auto line = static_cast<std::size_t>(it - line_starts_.begin());  // >= 1
  return {static_cast<int>(line), static_cast<int>(o - line_starts_[line - 1] + 1)};
}

}  // namespace dubravka::dialogue
