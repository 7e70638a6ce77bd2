#pragma once
// What speech recognition listens for in a named state of a script, before anything was said there
// (no <that>, no topic): the grammar the engine publishes on entering that state.
#include <string>
#include <vector>

#include "dubravka/dialogue/engine.hpp"
#include "dubravka/dialogue/script.hpp"

namespace dubravka::dialogue {

// Throws std::invalid_argument naming the script's states when it has no state `state`.
Grammar state_grammar(const Script& script, const std::string& state);
std::vector<std::string> state_names(const Script& script);

}  // namespace dubravka::dialogue
