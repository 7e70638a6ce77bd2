#include "xml_names.hpp"

#include <cstring>

#include "dubravka/core/diagnostic.hpp"

namespace dubravka::realizer {
namespace {

constexpr std::string_view kBml = "http://www.bml-initiative.org/bml/bml-1.0";
constexpr std::string_view kBmlExtensions = "http://www.bml-initiative.org/bml/coreextensions-1.0";
constexpr std::string_view kMindmakers = "http://www.mindmakers.org/projects/BML";
constexpr std::string_view kBmla = "http://www.asap-project.org/bmla";

// The URI bound to `prefix` (empty prefix: the default namespace) at `node`; "" when undeclared.
std::string_view namespace_of(pugi::xml_node node, std::string_view prefix) {
  std::string attribute = prefix.empty() ? "xmlns" : "xmlns:" + std::string(prefix);
  for (pugi::xml_node n = node; n; n = n.parent()) {
    if (n.type() != pugi::node_element) continue;
    if (pugi::xml_attribute a = n.attribute(attribute.c_str())) return a.value();
  }
  return {};
}

Vocabulary classify(std::string_view prefix, std::string_view uri) {
  if (uri == kBml || uri == kBmlExtensions || uri == kMindmakers) return Vocabulary::Core;
  if (uri == kBmla) return Vocabulary::Bmla;
  if (uri == "extern" || uri.find("realactor") != std::string_view::npos) return Vocabulary::RealActor;
  if (uri.empty()) {
    if (prefix.empty()) return Vocabulary::Core;  // RealActor scripts carry no namespace at all
    if (prefix == "ra" || prefix == "bm") return Vocabulary::RealActor;
  }
  return Vocabulary::Other;
}

}  // namespace

QName split_qname(const char* name) {
  std::string_view n(name);
  std::size_t colon = n.find(':');
  if (colon == std::string_view::npos) return {{}, n};
  return {n.substr(0, colon), n.substr(colon + 1)};
}

Vocabulary element_vocabulary(pugi::xml_node element) {
  QName q = split_qname(element.name());
  return classify(q.prefix, namespace_of(element, q.prefix));
}

Vocabulary attribute_vocabulary(pugi::xml_node element, const char* attribute_name) {
  QName q = split_qname(attribute_name);
  if (q.prefix.empty()) return Vocabulary::Core;
  return classify(q.prefix, namespace_of(element, q.prefix));
}

bool is_namespace_declaration(const char* attribute_name) {
  return std::strcmp(attribute_name, "xmlns") == 0 || std::strncmp(attribute_name, "xmlns:", 6) == 0;
}

SourcePos position_of(std::string_view text, pugi::xml_node node) {
  std::ptrdiff_t offset = node.offset_debug();
  if (offset < 0 || static_cast<std::size_t>(offset) > text.size()) return {};
  auto [line, column] = line_column_at(text, static_cast<std::size_t>(offset));
  return {line, column};
}

}  // namespace dubravka::realizer
