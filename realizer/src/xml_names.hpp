#pragma once
// Namespace handling on top of pugixml (which does not resolve prefixes itself).
#include <string>
#include <string_view>

#include <pugixml.hpp>

#include "dubravka/realizer/bml_document.hpp"

namespace dubravka::realizer {

struct QName {
  std::string_view prefix;  // empty: none
  std::string_view local;
};
QName split_qname(const char* name);

// Which vocabulary an element or attribute belongs to.
enum class Vocabulary {
  Core,       // BML 1.0, its core extensions, the older mindmakers draft, or no namespace at all
  RealActor,  // ra:/bm: elements of the thesis dialect (namespace "extern" or undeclared ra:)
  Bmla,       // AsapRealizer's BMLA extensions
  Other,
};
Vocabulary element_vocabulary(pugi::xml_node element);
// Unprefixed attributes belong to their element (Core); prefixed ones are classified by prefix.
Vocabulary attribute_vocabulary(pugi::xml_node element, const char* attribute_name);
bool is_namespace_declaration(const char* attribute_name);

SourcePos position_of(std::string_view text, pugi::xml_node node);

}  // namespace dubravka::realizer
