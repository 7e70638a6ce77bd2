#pragma once
// Small text helpers shared by the parser, matcher and BML builder.
#include <string>
#include <string_view>
#include <vector>

namespace dubravka::dialogue {

std::string to_upper(std::string_view s);
std::string to_lower(std::string_view s);
// Collapses runs of white space into one space and trims the ends.
std::string squeeze_spaces(std::string_view s);
std::vector<std::string> split_words(std::string_view s);
// A word that ends a sentence (its last character is . ? or !): where the next sentence starts.
bool ends_sentence(std::string_view word);
std::string join_words(const std::vector<std::string>& words, std::size_t from = 0, std::size_t to = std::string::npos);
// AIML input normalisation: upper case, anything but letters, digits and apostrophes becomes a space.
std::vector<std::string> normalise_input(std::string_view s);

}  // namespace dubravka::dialogue
