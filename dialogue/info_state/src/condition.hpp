#pragma once
// d:if expressions: comparisons joined by "and", e.g. "UserNumber == 2 and Speaker == left".
// Right-hand sides are literals: numbers, bare words or 'quoted text'; "*" means "is set".
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dubravka::dialogue {

enum class CompareOp { Equal, NotEqual, Less, LessEqual, Greater, GreaterEqual };

struct Comparison {
  std::string variable;
  CompareOp op = CompareOp::Equal;
  std::string value;
};

struct Condition {
  std::vector<Comparison> all;  // conjunction
  std::string text;             // as written, for messages
};

// The parsed condition, or the reason it is malformed.
struct ConditionParse {
  std::optional<Condition> condition;
  std::string error;
};
ConditionParse parse_condition(const std::string& text);

// Looks up a variable's current value; nullopt when it does not exist.
using VariableLookup = std::function<std::optional<std::string>(const std::string&)>;

// Numbers compare numerically when both sides are integers, otherwise as case-insensitive text.
bool evaluate(const Condition& condition, const VariableLookup& lookup);

}  // namespace dubravka::dialogue
