#pragma once
// Static checks run after parsing: undefined variables, bad types, unknown states, unreachable
// states, shadowed categories and templates, srai loops, star indices beyond the pattern.
#include <vector>

#include "dubravka/dialogue/script_problem.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

void check_script(const Script& script, std::vector<ScriptProblem>& problems);

}  // namespace dubravka::dialogue
