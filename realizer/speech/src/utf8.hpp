#pragma once
// Small UTF-8 helpers shared by the speech sources.
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace dubravka::realizer::speech {

inline std::size_t utf8_char_length(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead >> 5) == 0x6) return 2;
  if ((lead >> 4) == 0xE) return 3;
  if ((lead >> 3) == 0x1E) return 4;
  return 1;  // stray continuation byte: count it alone
}

// Code points (stray bytes count one each).
inline std::size_t utf8_length(std::string_view s) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); i += utf8_char_length(static_cast<unsigned char>(s[i]))) ++n;
  return n;
}

inline std::vector<std::string> split_blanks(std::string_view v) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < v.size()) {
    while (i < v.size() && std::isspace(static_cast<unsigned char>(v[i]))) ++i;
    std::size_t start = i;
    while (i < v.size() && !std::isspace(static_cast<unsigned char>(v[i]))) ++i;
    if (i > start) out.emplace_back(v.substr(start, i - start));
  }
  return out;
}

}  // namespace dubravka::realizer::speech
