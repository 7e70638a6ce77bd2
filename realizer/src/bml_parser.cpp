#include "dubravka/realizer/bml_parser.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include <pugixml.hpp>

#include "bml_parser_impl.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/realizer/behaviour_model.hpp"
#include "dubravka/realizer/sync_ref.hpp"
#include "realactor_dialect.hpp"
#include "xml_names.hpp"

namespace dubravka::realizer {

std::string_view type_name(BehaviourType type) {
  switch (type) {
    case BehaviourType::Speech: return "speech";
    case BehaviourType::Gesture: return "gesture";
    case BehaviourType::Pointing: return "pointing";
    case BehaviourType::Head: return "head";
    case BehaviourType::HeadDirectionShift: return "headDirectionShift";
    case BehaviourType::Gaze: return "gaze";
    case BehaviourType::GazeShift: return "gazeShift";
    case BehaviourType::Face: return "face";
    case BehaviourType::FaceLexeme: return "faceLexeme";
    case BehaviourType::FaceShift: return "faceShift";
    case BehaviourType::FaceFacs: return "faceFacs";
    case BehaviourType::Posture: return "posture";
    case BehaviourType::PostureShift: return "postureShift";
    case BehaviourType::Locomotion: return "locomotion";
    case BehaviourType::Wait: return "wait";
    case BehaviourType::Emit: return "emit";
    case BehaviourType::Interrupt: return "interrupt";
    case BehaviourType::Activate: return "activate";
  }
  return "?";
}

std::string BehaviourSpec::attribute(const std::string& name, const std::string& fallback) const {
  auto it = attributes.find(name);
  return it == attributes.end() ? fallback : it->second;
}

double BehaviourSpec::number(const std::string& name, double fallback) const {
  auto it = attributes.find(name);
  if (it == attributes.end()) return fallback;
  return parse_number(it->second).value_or(fallback);
}

namespace bml {

const std::map<std::string_view, BehaviourType>& core_behaviours() {
  static const std::map<std::string_view, BehaviourType> map = {
      {"speech", BehaviourType::Speech},
      {"gesture", BehaviourType::Gesture},
      {"pointing", BehaviourType::Pointing},
      {"head", BehaviourType::Head},
      {"headDirectionShift", BehaviourType::HeadDirectionShift},
      {"gaze", BehaviourType::Gaze},
      {"gazeShift", BehaviourType::GazeShift},
      {"face", BehaviourType::Face},
      {"faceLexeme", BehaviourType::FaceLexeme},
      {"faceShift", BehaviourType::FaceShift},
      {"faceFacs", BehaviourType::FaceFacs},
      {"posture", BehaviourType::Posture},
      {"postureShift", BehaviourType::PostureShift},
      {"locomotion", BehaviourType::Locomotion},
      {"wait", BehaviourType::Wait},
      {"emit", BehaviourType::Emit},  // RealActor
  };
  return map;
}

ParseResult Parser::run() {
  ParseResult out;
  pugi::xml_document doc;
  pugi::xml_parse_result r = doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!r) {
    auto [line, column] = line_column_at(text_, static_cast<std::size_t>(std::max<std::ptrdiff_t>(r.offset, 0)));
    out.malformed = true;
    out.warnings.push_back({std::string(source_), std::string(warning::kParsingFailure),
                            where({line, column}) + "not well-formed XML: " + r.description(), {line, column}});
    return out;
  }
  pugi::xml_node root = doc.document_element();
  std::string_view local = root ? split_qname(root.name()).local : std::string_view{};
  if (local == "bml") {
    parse_block(root, out);
  } else if (local == "act") {
    collect_blocks(root, out);
  } else {
    out.warnings.push_back({std::string(source_), std::string(warning::kParsingFailure),
                            where(position_of(text_, root)) + "the root element must be <bml> or <act>", position_of(text_, root)});
  }
  return out;
}

std::string Parser::where(SourcePos p) const {
  std::string s(source_);
  if (p.line > 0) s += ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
  return s + ": ";
}

void Parser::warn(std::vector<Warning>& to, std::string id, std::string_view type, SourcePos pos, const std::string& text) {
  to.push_back({std::move(id), std::string(type), where(pos) + text, pos});
}

// RealActor: <act> holds <bml> blocks, possibly inside wrappers such as <ra:animation>.
void Parser::collect_blocks(pugi::xml_node node, ParseResult& out) {
  for (pugi::xml_node child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    if (split_qname(child.name()).local == "bml") parse_block(child, out);
    else collect_blocks(child, out);
  }
}

void Parser::parse_block(pugi::xml_node node, ParseResult& out) {
  SourcePos pos = position_of(text_, node);
  BlockSpec block;
  block.pos = pos;
  block.id = node.attribute("id").value();
  if (block.id.empty()) {
    warn(out.warnings, std::string(source_), warning::kParsingFailure, pos, "<bml> block without an id: ignored");
    return;
  }
  for (const BlockSpec& b : out.blocks) {
    if (b.id == block.id) {
      warn(out.warnings, block.id, warning::kParsingFailure, pos, "a second block with id '" + block.id + "': ignored");
      return;
    }
  }
  block.character = node.attribute("characterId").value();
  parse_composition(node.attribute("composition").value(), block, pos);
  for (pugi::xml_attribute a : node.attributes()) {
    std::string_view name = a.name();
    if (is_namespace_declaration(a.name()) || name == "id" || name == "characterId" || name == "composition") continue;
    std::string_view bmla = attribute_vocabulary(node, a.name()) == Vocabulary::Bmla ? split_qname(a.name()).local : "";
    if (bmla == "interrupt" || bmla == "onStart" || bmla == "chunkAfter") {
      std::vector<std::string>& to = bmla == "interrupt" ? block.interrupts : bmla == "onStart" ? block.on_start : block.chunk_after;
      std::string list = a.value();
      for (std::size_t from = 0; from < list.size();) {
        std::size_t end = list.find_first_of(" \t\n,", from);
        if (end == std::string::npos) end = list.size();
        if (end > from) to.push_back(list.substr(from, end - from));
        from = end + 1;
      }
      continue;
    }
    if (bmla == "preplan") {
      block.preplan = std::string_view(a.value()) == "true";
      continue;
    }
    warn(block.warnings, block.id, warning::kCustomAttributeNotSupported, pos,
         "block attribute " + std::string(name) + "=\"" + a.value() + "\" is kept but not supported");
  }
  parse_children(node, block, false);
  out.blocks.push_back(std::move(block));
}

void Parser::parse_composition(const std::string& original, BlockSpec& block, SourcePos pos) {
  std::string text = original;
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (text.empty() || text == "MERGE" || text == "APPEND" || text == "REPLACE") {
    block.composition = text.empty() ? "MERGE" : text;
    return;
  }
  // AsapRealizer's APPEND-AFTER(bml1,bml2): start when those blocks have ended. Ids keep their case.
  if (text.rfind("APPEND-AFTER(", 0) == 0 && text.back() == ')') {
    block.composition = "APPEND-AFTER";
    std::string list = original.substr(13, original.size() - 14);
    std::size_t from = 0;
    while (from <= list.size()) {
      std::size_t comma = list.find(',', from);
      std::string id = trimmed(list.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
      if (!id.empty()) block.append_after.push_back(id);
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    return;
  }
  warn(block.warnings, block.id, warning::kParsingFailure, pos, "unknown composition '" + original + "': using MERGE");
  block.composition = "MERGE";
}

void Parser::parse_children(pugi::xml_node parent, BlockSpec& block, bool required) {
  for (pugi::xml_node child : parent.children()) {
    if (child.type() != pugi::node_element) continue;
    std::string_view local = split_qname(child.name()).local;
    Vocabulary vocabulary = element_vocabulary(child);
    if (vocabulary == Vocabulary::Core && local == "required") {
      parse_children(child, block, true);
    } else if (vocabulary == Vocabulary::Core && local == "constraint") {
      parse_constraint(child, block, required);
    } else {
      parse_behaviour(child, vocabulary, block, required);
    }
  }
}

void Parser::parse_constraint(pugi::xml_node node, BlockSpec& block, bool required) {
  std::string id = node.attribute("id").value();
  for (pugi::xml_node child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    SourcePos pos = position_of(text_, child);
    std::string_view local = split_qname(child.name()).local;
    ConstraintSpec c;
    c.id = id;
    c.required = required;
    c.pos = pos;
    if (local == "synchronize") c.kind = ConstraintKind::Synchronize;
    else if (local == "before") c.kind = ConstraintKind::Before;
    else if (local == "after") c.kind = ConstraintKind::After;
    else {
      warn(block.warnings, block.id, warning::kParsingFailure, pos, "<" + std::string(child.name()) + "> in a constraint: ignored");
      continue;
    }
    if (c.kind != ConstraintKind::Synchronize) {
      c.ref = child.attribute("ref").value();
      if (c.ref.empty()) {
        warn(block.warnings, block.id, warning::kParsingFailure, pos, "<" + std::string(local) + "> without ref: ignored");
        continue;
      }
    }
    for (pugi::xml_node sync : child.children()) {
      if (sync.type() != pugi::node_element) continue;
      std::string ref = sync.attribute("ref").value();
      if (split_qname(sync.name()).local != "sync" || ref.empty()) {
        warn(block.warnings, block.id, warning::kParsingFailure, position_of(text_, sync),
             "expected <sync ref=\"...\"/> in <" + std::string(local) + ">");
        continue;
      }
      c.refs.push_back(ref);
    }
    std::size_t minimum = c.kind == ConstraintKind::Synchronize ? 2 : 1;
    if (c.refs.size() < minimum) {
      warn(block.warnings, block.id, warning::kParsingFailure, pos, "<" + std::string(local) + "> needs at least " +
           std::to_string(minimum) + " <sync ref>: ignored");
      continue;
    }
    block.constraints.push_back(std::move(c));
  }
}

void Parser::parse_behaviour(pugi::xml_node node, Vocabulary vocabulary, BlockSpec& block, bool required) {
  SourcePos pos = position_of(text_, node);
  std::string_view local = split_qname(node.name()).local;
  std::string id = node.attribute("id").value();
  std::string full_id = block.id + ":" + (id.empty() ? std::string(node.name()) : id);
  BehaviourSpec spec;
  bool realactor_element = false;
  if (vocabulary == Vocabulary::Core && core_behaviours().count(local)) {
    spec.type = core_behaviours().at(local);
  } else if (vocabulary == Vocabulary::RealActor && (local == "face" || local == "body")) {
    spec.type = local == "body" ? BehaviourType::Gesture : BehaviourType::FaceLexeme;
    realactor_element = true;
  } else if (vocabulary == Vocabulary::Bmla && local == "interrupt") {
    spec.type = BehaviourType::Interrupt;
  } else if (vocabulary == Vocabulary::Bmla && local == "activate") {
    spec.type = BehaviourType::Activate;
  } else {
    bool core = vocabulary == Vocabulary::Core;
    warn(block.warnings, full_id, core ? warning::kBehaviourTypeNotSupported : warning::kCustomBehaviourNotSupported, pos,
         "<" + std::string(node.name()) + "> is " + (core ? "not a BML 1.0 behaviour" : "a behaviour this realizer does not support") +
         ": ignored");
    return;
  }
  if (id.empty()) {
    warn(block.warnings, full_id, warning::kParsingFailure, pos, "<" + std::string(node.name()) + "> without an id: ignored");
    return;
  }
  for (const BehaviourSpec& other : block.behaviours) {
    if (other.id == id) {
      warn(block.warnings, full_id, warning::kParsingFailure, pos, "a second behaviour with id '" + id + "': ignored");
      return;
    }
  }
  spec.element = node.name();
  spec.id = id;
  spec.required = required;
  spec.pos = pos;
  read_attributes(node, spec, block, full_id);
  read_content(node, spec, block, full_id);
  normalise_realactor(spec, realactor_element);
  if (pugi::xml_node alternative = chosen_description(node)) use_description(alternative, spec, block, full_id);
  // RealActor's <emit> is timed by whichever sync attribute it carries ("start" or "stroke").
  if (spec.type == BehaviourType::Emit) {
    for (auto& [name, ref] : spec.syncs) name = "start";
    if (spec.syncs.size() > 1) spec.syncs.resize(1);
  }
  block.behaviours.push_back(std::move(spec));
}

}  // namespace bml

ParseResult parse_bml(std::string_view xml, std::string_view source) {
  bml::Parser parser(xml, source);
  return parser.run();
}

}  // namespace dubravka::realizer
