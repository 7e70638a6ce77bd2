#include "builtin_variables.hpp"

#include <charconv>

#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

struct Builtin {
  const char* name;
  VarType type;
  const char* initial;
};

// SpeechInput: the last recognized words. Speaker: area of the last speaker. UserNumber: visitors in
// the user areas. UserStatus: which areas are occupied (none, left, right, both). UserAttention: high
// while every visitor faces the agent, else low. Addressee: whom the last utterance addressed.
// GlobalState: the current dialogue state. EventArea: area of the event being handled. FreePlace:
// an empty user area when exactly one is taken (else none). Interrupted: an utterance waits for d:resume.
// InterruptedQuestion: and it ends with a question, so it is asked again ("As I was asking"), not narrated.
// InterruptedUnsaid: and none of it was said yet (cut off before its first sample), so it is said as new.
// Speaking: a line of hers was being said or waited when the event came (a reply will cut it off).
constexpr Builtin kBuiltins[] = {
    {"SpeechInput", VarType::String, ""},   {"Speaker", VarType::String, "none"},
    {"UserNumber", VarType::Int, "0"},      {"UserStatus", VarType::String, "none"},
    {"UserAttention", VarType::String, "high"}, {"Addressee", VarType::String, "both"},
    {"GlobalState", VarType::String, ""},   {"EventArea", VarType::String, "none"},
    {"FreePlace", VarType::String, "none"}, {"Interrupted", VarType::Bool, "false"},
    {"InterruptedQuestion", VarType::Bool, "false"}, {"InterruptedUnsaid", VarType::Bool, "false"},
    {"Speaking", VarType::Bool, "false"},   {"topic", VarType::String, ""},
};

}  // namespace

bool is_later_builtin_variable(const std::string& name) { return name == "InterruptedUnsaid" || name == "Speaking"; }

bool is_builtin_variable(const std::string& name) {
  for (auto& b : kBuiltins) {
    if (name == b.name) return true;
  }
  return false;
}

void add_builtin_variables(Script& script) {
  for (auto& b : kBuiltins) {
    VariableDecl v;
    v.name = b.name;
    v.type = b.type;
    v.initial = b.initial;
    v.builtin = true;
    script.variables[v.name] = v;
  }
}

bool fits_type(VarType type, const std::string& value) {
  if (type == VarType::Int) {
    long v = 0;
    auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    return !value.empty() && ec == std::errc() && p == value.data() + value.size();
  }
  if (type == VarType::Bool) {
    auto u = to_upper(value);
    return u == "TRUE" || u == "FALSE" || u == "YES" || u == "NO" || u == "1" || u == "0";
  }
  return true;
}

std::string canonical_value(VarType type, const std::string& value) {
  if (type == VarType::Bool) {
    auto u = to_upper(value);
    return (u == "TRUE" || u == "YES" || u == "1") ? "true" : "false";
  }
  if (type == VarType::Int) return std::to_string(std::stol(value));
  return value;
}

}  // namespace dubravka::dialogue
