#pragma once
// The information-state variables the engine keeps up to date from events (thesis 5.3.2), and type
// checks shared by the parser, the checks and the engine.
#include <string>

#include "script_model.hpp"

namespace dubravka::dialogue {

bool is_builtin_variable(const std::string& name);
// A built-in variable newer than saved states already in use (InterruptedUnsaid): a state saved
// without it is still read, the variable at its initial value (Speaking too).
bool is_later_builtin_variable(const std::string& name);
// Adds SpeechInput, Speaker, UserNumber, UserStatus, UserAttention, Addressee, GlobalState, EventArea,
// FreePlace, Interrupted, InterruptedQuestion, InterruptedUnsaid, Speaking and topic to the script's declarations.
void add_builtin_variables(Script& script);
bool fits_type(VarType type, const std::string& value);
// "true"/"false" for Bool (accepting yes/no/1/0), the number for Int, the text for String.
std::string canonical_value(VarType type, const std::string& value);

}  // namespace dubravka::dialogue
