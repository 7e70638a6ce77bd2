#pragma once
// Parses BML 1.0 documents (<bml> root) and RealActor documents (<act> holding <bml> blocks).
// Never throws on bad input: problems come back as warnings, with line and column where known.
#include <string_view>

#include "dubravka/realizer/bml_document.hpp"

namespace dubravka::realizer {

// `source` names the input in warning texts (a file name, or "<bml>").
ParseResult parse_bml(std::string_view xml, std::string_view source = "<bml>");

}  // namespace dubravka::realizer
