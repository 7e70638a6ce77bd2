#pragma once
// Parsing the script language's robust-matching additions (scripts/README.md): d:id, d:fallback and
// <d:example> on categories; <d:synonyms> and <d:match threshold> at the top of the script.
#include <pugixml.hpp>

#include "parser_context.hpp"
#include "script_model.hpp"

namespace dubravka::dialogue {

// Reads d:id and d:fallback of a <category>.
void read_understanding_attributes(const pugi::xml_node& category, ParserContext& ctx, Category& c);
// A child of <category>: true when it was one of ours (<d:example>) and has been read.
bool parse_understanding_child(const pugi::xml_node& child, ParserContext& ctx, Category& c);
// A top-level element: true when it was one of ours (<d:synonyms>, <d:match>) and has been read.
bool parse_understanding_top(const pugi::xml_node& el, ParserContext& ctx, Script& s);

}  // namespace dubravka::dialogue
