#include "pattern.hpp"

namespace dubravka::dialogue {
namespace {

// Depth first, remembering (pattern position, input position) pairs known to fail, so patterns with
// many wildcards cost O(pattern x input^2) rather than exponential time.
struct Matcher {
  const std::vector<std::string>& pattern;
  const std::vector<std::string>& input;
  std::vector<std::string>& captures;
  std::vector<char> failed;

  bool from(std::size_t p, std::size_t i) {
    if (p == pattern.size()) return i == input.size();
    auto& known = failed[p * (input.size() + 1) + i];
    if (known) return false;
    const auto& token = pattern[p];
    bool ok = false;
    if (is_wildcard(token)) {
      // Shortest first, as AIML interpreters do, so "* ARE THE *" splits at the first ARE.
      for (std::size_t end = i + 1; end <= input.size() && !ok; ++end) {
        auto mark = captures.size();
        captures.push_back(join_range(input, i, end));
        ok = from(p + 1, end);
        if (!ok) captures.resize(mark);
      }
    } else {
      ok = i < input.size() && input[i] == token && from(p + 1, i + 1);
    }
    if (!ok) known = 1;
    return ok;
  }
};

}  // namespace

std::string join_range(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t k = from; k < to; ++k) {
    if (k > from) out += ' ';
    out += words[k];
  }
  return out;
}

bool is_wildcard(const std::string& token) { return token == "*" || token == "_"; }

bool match_words(const std::vector<std::string>& pattern, const std::vector<std::string>& input,
                 std::vector<std::string>& captures) {
  Matcher m{pattern, input, captures, std::vector<char>((pattern.size() + 1) * (input.size() + 1), 0)};
  return m.from(0, 0);
}

}  // namespace dubravka::dialogue
