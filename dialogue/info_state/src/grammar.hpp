#pragma once
// The ASR grammar for the categories that can currently match.
#include <vector>

#include "dubravka/dialogue/engine.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

Grammar build_grammar(const std::vector<const Category*>& categories);

}  // namespace dubravka::dialogue
