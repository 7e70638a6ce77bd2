#include "text_util.hpp"

#include <cctype>

namespace dubravka::dialogue {

std::string to_upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> words;
  std::string cur;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty()) words.push_back(std::move(cur)), cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) words.push_back(std::move(cur));
  return words;
}

std::string join_words(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t i = from; i < words.size() && i < to; ++i) {
    if (!out.empty()) out += ' ';
    out += words[i];
  }
  return out;
}

std::string squeeze_spaces(std::string_view s) { return join_words(split_words(s)); }

bool ends_sentence(std::string_view word) {
  return !word.empty() && (word.back() == '.' || word.back() == '?' || word.back() == '!');
}

std::vector<std::string> normalise_input(std::string_view s) {
  std::string cleaned;
  cleaned.reserve(s.size());
  for (char c : s) {
    auto u = static_cast<unsigned char>(c);
    // Bytes >= 0x80 belong to UTF-8 letters (Croatian names such as "Dubrovačka"): keep them.
    if (std::isalnum(u) || u >= 0x80) {
      cleaned += static_cast<char>(std::toupper(u));
    } else if (c == '\'') {
      continue;  // "what's" -> "WHATS"
    } else {
      cleaned += ' ';
    }
  }
  return split_words(cleaned);
}

}  // namespace dubravka::dialogue
