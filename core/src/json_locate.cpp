#include "json_locate.hpp"

namespace dubravka {
namespace {

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      ++pos_;
  }
  bool at(char c) {
    skip_space();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  bool eat(char c) {
    if (!at(c)) return false;
    ++pos_;
    return true;
  }
  // Reads a string token's raw contents (escapes kept as written except \" and \\).
  std::optional<std::string> string() {
    if (!eat('"')) return std::nullopt;
    std::string out;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
      out += text_[pos_++];
    }
    if (pos_ >= text_.size()) return std::nullopt;
    ++pos_;
    return out;
  }
  // Skips one value of any kind; false on malformed text.
  bool skip_value(int depth = 0) {
    if (depth > 512) return false;
    skip_space();
    if (pos_ >= text_.size()) return false;
    char c = text_[pos_];
    if (c == '"') return string().has_value();
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++pos_;
      if (eat(close)) return true;
      for (;;) {
        if (c == '{') {
          if (!string() || !eat(':')) return false;
        }
        if (!skip_value(depth + 1)) return false;
        if (eat(close)) return true;
        if (!eat(',')) return false;
      }
    }
    while (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != '}' && text_[pos_] != ']' &&
           text_[pos_] != ' ' && text_[pos_] != '\n' && text_[pos_] != '\r' && text_[pos_] != '\t')
      ++pos_;
    return true;
  }
  // Moves to the value of one step inside the object/array at the current position.
  bool enter(const JsonStep& step) {
    if (step.is_index) {
      if (!eat('[')) return false;
      for (std::size_t i = 0;; ++i) {
        if (at(']')) return false;
        if (i == step.index) {
          skip_space();
          return true;
        }
        if (!skip_value() || !eat(',')) return false;
      }
    }
    if (!eat('{')) return false;
    for (;;) {
      if (at('}')) return false;
      auto key = string();
      if (!key || !eat(':')) return false;
      if (*key == step.key) {
        skip_space();
        return true;
      }
      if (!skip_value() || !eat(',')) return false;
    }
  }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

std::optional<std::size_t> locate_json_value(std::string_view text, const std::vector<JsonStep>& path) {
  Scanner scanner(text);
  scanner.skip_space();
  for (const auto& step : path)
    if (!scanner.enter(step)) return std::nullopt;
  return scanner.pos();
}

}  // namespace dubravka
