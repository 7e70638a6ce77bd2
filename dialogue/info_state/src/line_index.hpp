#pragma once
// Byte offsets (what pugixml reports) to 1-based line and column, in O(log n) per lookup.
#include <cstddef>
#include <string_view>
#include <vector>

namespace dubravka::dialogue {

class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  // Columns count bytes, as editors showing UTF-8 byte columns do; good enough to find the spot.
  std::pair<int, int> at(std::ptrdiff_t offset) const;

 private:
  std::vector<std::size_t> line_starts_;
  std::size_t size_;
};

}  // namespace dubravka::dialogue
