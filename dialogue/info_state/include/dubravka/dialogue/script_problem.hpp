#pragma once
// Problems found in a script: errors stop the kiosk from using it, warnings are worth a look.
#include <string>
#include <vector>

#include "dubravka/core/diagnostic.hpp"

namespace dubravka::dialogue {

enum class Severity { Warning, Error };

struct ScriptProblem {
  Severity severity = Severity::Error;
  Diagnostic where;

  // "file:line:column: error: reason"
  std::string to_string() const;
};

bool has_errors(const std::vector<ScriptProblem>& problems);

}  // namespace dubravka::dialogue
