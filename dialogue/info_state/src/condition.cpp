#include "condition.hpp"

#include <cctype>
#include <charconv>

#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

struct Lexer {
  const std::string& s;
  std::size_t i = 0;

  void skip_space() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool at_end() {
    skip_space();
    return i >= s.size();
  }
  std::string word() {
    skip_space();
    std::size_t b = i;
    while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_' || s[i] == '.' ||
                            s[i] == '-' || s[i] == '*')) {
      ++i;
    }
    return s.substr(b, i - b);
  }
  std::optional<CompareOp> op() {
    skip_space();
    auto two = s.substr(i, 2);
    if (two == "==") return i += 2, CompareOp::Equal;
    if (two == "!=") return i += 2, CompareOp::NotEqual;
    if (two == "<=") return i += 2, CompareOp::LessEqual;
    if (two == ">=") return i += 2, CompareOp::GreaterEqual;
    if (i < s.size() && s[i] == '<') return ++i, CompareOp::Less;
    if (i < s.size() && s[i] == '>') return ++i, CompareOp::Greater;
    if (i < s.size() && s[i] == '=') return ++i, CompareOp::Equal;
    return std::nullopt;
  }
  std::optional<std::string> value() {
    skip_space();
    if (i < s.size() && s[i] == '\'') {
      auto end = s.find('\'', i + 1);
      if (end == std::string::npos) return std::nullopt;
      auto v = s.substr(i + 1, end - i - 1);
      i = end + 1;
      return v;
    }
    auto w = word();
    if (w.empty()) return std::nullopt;
    return w;
  }
};

bool is_identifier(const std::string& w) {
  if (w.empty() || !(std::isalpha(static_cast<unsigned char>(w[0])) || w[0] == '_')) return false;
  for (char c : w) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

std::optional<long> to_long(const std::string& s) {
  long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

bool compare(const Comparison& c, const std::string& actual) {
  if (c.value == "*" && (c.op == CompareOp::Equal || c.op == CompareOp::NotEqual)) {
    return actual.empty() == (c.op == CompareOp::NotEqual);
  }
  auto a = to_long(actual), b = to_long(c.value);
  int order = 0;
  if (a && b) {
    order = *a < *b ? -1 : (*a > *b ? 1 : 0);
  } else {
    auto x = to_upper(actual), y = to_upper(c.value);
    order = x < y ? -1 : (x > y ? 1 : 0);
  }
  switch (c.op) {
    case CompareOp::Equal: return order == 0;
    case CompareOp::NotEqual: return order != 0;
    case CompareOp::Less: return order < 0;
    case CompareOp::LessEqual: return order <= 0;
    case CompareOp::Greater: return order > 0;
    case CompareOp::GreaterEqual: return order >= 0;
  }
  return false;
}

}  // namespace

ConditionParse parse_condition(const std::string& text) {
  Condition out;
  out.text = text;
  Lexer lex{text};
  if (lex.at_end()) return {std::nullopt, "the condition is empty"};
  while (true) {
    Comparison c;
    c.variable = lex.word();
    if (!is_identifier(c.variable)) {
      return {std::nullopt, "expected a variable name at character " + std::to_string(lex.i + 1) + " of '" + text + "'"};
    }
    auto op = lex.op();
    if (!op) return {std::nullopt, "expected ==, !=, <, <=, > or >= after '" + c.variable + "'"};
    c.op = *op;
    auto v = lex.value();
    if (!v) return {std::nullopt, "expected a value after the comparison in '" + text + "'"};
    c.value = *v;
    out.all.push_back(std::move(c));
    if (lex.at_end()) break;
    auto joiner = lex.word();
    if (to_upper(joiner) != "AND") {
      return {std::nullopt, "expected 'and' between comparisons in '" + text + "'"};
    }
  }
  return {std::move(out), ""};
}

bool evaluate(const Condition& condition, const VariableLookup& lookup) {
  for (const auto& c : condition.all) {
    auto actual = lookup(c.variable);
    if (!actual || !compare(c, *actual)) return false;
  }
  return true;
}

}  // namespace dubravka::dialogue
