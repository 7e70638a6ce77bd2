#pragma once
// The user areas of a camera (where the left and right visitor stand), from a command line or a
// configuration string.
#include <string_view>
#include <vector>

#include "dubravka/core/session.hpp"

namespace dubravka::perception {

// Accepted forms (entries separated by ';', ',' between numbers, whitespace ignored):
//   "halves"                                 left and right half of the frame (the default)
//   "left=0,0,320,480; right=320,0,320,480"  pixels: x, y, width, height
//   "left=0%,0%,50%,100%; right=50%,0%,50%,100%"  percent of the frame
//   {"left": [0, 0, 320, 480], "right": [...]}     JSON, as in session.json
// Every area must be non-empty and inside the width x height frame; names are letters, digits, '_'
// or '-', unique. Throws std::invalid_argument saying what is wrong and where.
std::vector<UserArea> parse_areas(std::string_view text, int width, int height);

// The left and right halves of a frame.
std::vector<UserArea> default_areas(int width, int height);

// "left=0,0,320,480;right=320,0,320,480" (what parse_areas reads back).
std::string format_areas(const std::vector<UserArea>& areas);

}  // namespace dubravka::perception
