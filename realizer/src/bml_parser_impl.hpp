#pragma once
// The BML parser (parse_bml): one pass over the document, blocks and their constraints in bml_parser.cpp,
// a behaviour element's kind, description, attributes and content (speech text, marks) in
// bml_behaviour_content.cpp. Private to realizer/src.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "dubravka/realizer/bml_parser.hpp"
#include "realactor_dialect.hpp"
#include "xml_names.hpp"

namespace dubravka::realizer::bml {

// The core BML 1.0 elements (and RealActor's <emit>) by local name.
const std::map<std::string_view, BehaviourType>& core_behaviours();

class Parser {
 public:
  Parser(std::string_view text, std::string_view source) : text_(text), source_(source) {}
  ParseResult run();

 private:
  std::string where(SourcePos p) const;
  void warn(std::vector<Warning>& to, std::string id, std::string_view type, SourcePos pos, const std::string& text);

  // RealActor: <act> holds <bml> blocks, possibly inside wrappers such as <ra:animation>.
  void collect_blocks(pugi::xml_node node, ParseResult& out);
  void parse_block(pugi::xml_node node, ParseResult& out);
  void parse_composition(const std::string& original, BlockSpec& block, SourcePos pos);
  void parse_children(pugi::xml_node parent, BlockSpec& block, bool required);
  void parse_constraint(pugi::xml_node node, BlockSpec& block, bool required);
  void parse_behaviour(pugi::xml_node node, Vocabulary vocabulary, BlockSpec& block, bool required);

  // The type of behaviour an element stands for, and whether it is a RealActor face/body element;
  // nullopt when this realizer does not know it.
  static std::optional<std::pair<BehaviourType, bool>> behaviour_kind(pugi::xml_node node);

  // Description types whose content this realizer can realise: a behaviour in the RealActor dialect or
  // in BML itself. Anything else (MURML, ...) falls back to the core behaviour, as BML 1.0 prescribes.
  static bool supported_description_type(std::string_view type);

  // The highest-priority <description> that is supported and holds a behaviour we know (the first
  // such one on equal priority); an empty node when there is none.
  static pugi::xml_node chosen_description(pugi::xml_node node);

  // Realises the description's behaviour instead of the core one. It keeps the core element's id and
  // its sync references (BML 1.0: they carry over); its own sync attributes come first.
  void use_description(pugi::xml_node content, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id);
  void read_attributes(pugi::xml_node node, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id);
  void read_content(pugi::xml_node node, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id);
  static std::string trimmed(std::string_view s);
  void read_speech_text(pugi::xml_node text, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id);

  std::string_view text_;
  std::string_view source_;
};
}  // namespace dubravka::realizer::bml
