#pragma once
// Matching one pattern against words ("*" and "_" take one or more words). The engine chooses among
// categories with the Graphmaster (graphmaster.hpp); this serves conditions, grammars and checks.
#include <string>
#include <vector>

#include "script_model.hpp"

namespace dubravka::dialogue {

struct Captures {
  std::vector<std::string> stars, thatstars, topicstars;
};

// Matches `input` against `pattern`, appending one capture per wildcard.
bool match_words(const std::vector<std::string>& pattern, const std::vector<std::string>& input,
                 std::vector<std::string>& captures);

bool is_wildcard(const std::string& token);
std::string join_range(const std::vector<std::string>& words, std::size_t from, std::size_t to);

}  // namespace dubravka::dialogue
