// Bytes as a user-area specification, for a few frame sizes: parse_areas either throws
// std::invalid_argument or returns areas that are non-empty, uniquely named, inside the frame, and
// read back the same from format_areas.
#include <cstdint>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string_view>

#include "dubravka/perception/user_areas.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const int sizes[][2] = {{640, 480}, {320, 240}, {1, 1}, {0, 0}};
  for (const auto& s : sizes) {
    std::vector<dubravka::UserArea> areas;
    try {
      areas = dubravka::perception::parse_areas(text, s[0], s[1]);
    } catch (const std::invalid_argument&) {
      continue;
    }
    if (areas.empty()) std::abort();
    std::set<std::string> names;
    for (const auto& a : areas) {
      if (a.rect.width <= 0 || a.rect.height <= 0 || !names.insert(a.name).second) std::abort();
      if (s[0] > 0 && (a.rect.x < 0 || a.rect.y < 0 || a.rect.x + a.rect.width > s[0] || a.rect.y + a.rect.height > s[1])) std::abort();
    }
    const auto again = dubravka::perception::parse_areas(dubravka::perception::format_areas(areas), s[0], s[1]);
    if (again.size() != areas.size()) std::abort();
    for (std::size_t i = 0; i < areas.size(); ++i)
      if (again[i].name != areas[i].name || !(again[i].rect == areas[i].rect)) std::abort();
  }
  return 0;
}
