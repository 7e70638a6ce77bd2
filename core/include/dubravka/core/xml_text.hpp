#pragma once
// Text put into XML that other modules write (BML from dialogue, feedback from the realizer).
#include <string>
#include <string_view>

namespace dubravka {

// Escapes & < > " and line breaks (as character references, so an element stays on one line).
std::string xml_escape(std::string_view text);

}  // namespace dubravka
