#pragma once
// Helpers shared by the JSGF reader (jsgf_parser.cpp) and the grammar forms (jsgf.cpp).
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/asr/jsgf.hpp"

namespace dubravka::asr::jsgf_detail {

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Every rule reference under `e`.
inline void collect_refs(const JsgfExpansion& e, std::vector<const JsgfExpansion*>& out) {
  if (e.kind == JsgfExpansion::Kind::RuleRef) out.push_back(&e);
  for (auto& c : e.children) collect_refs(c, out);
}

}  // namespace dubravka::asr::jsgf_detail
