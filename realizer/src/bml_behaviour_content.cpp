// One behaviour element's content: its kind (core BML or the RealActor dialect), the <description>
// that replaces it, its attributes, and speech text with its <sync> marks.
#include <algorithm>
#include <cctype>
#include <set>

#include "bml_parser_impl.hpp"
#include "dubravka/core/diagnostic.hpp"
#include "dubravka/realizer/behaviour_model.hpp"
#include "dubravka/realizer/sync_ref.hpp"
#include "xml_names.hpp"

namespace dubravka::realizer::bml {

// The type of behaviour an element stands for, and whether it is a RealActor face/body element;
// nullopt when this realizer does not know it.
std::optional<std::pair<BehaviourType, bool>> Parser::behaviour_kind(pugi::xml_node node) {
  std::string_view local = split_qname(node.name()).local;
  Vocabulary vocabulary = element_vocabulary(node);
  if (vocabulary == Vocabulary::Core && core_behaviours().count(local)) return std::pair{core_behaviours().at(local), false};
  if (vocabulary == Vocabulary::RealActor && (local == "face" || local == "body"))
    return std::pair{local == "body" ? BehaviourType::Gesture : BehaviourType::FaceLexeme, true};
  return std::nullopt;
}

// Description types whose content this realizer can realise: a behaviour in the RealActor dialect or
// in BML itself. Anything else (MURML, ...) falls back to the core behaviour, as BML 1.0 prescribes.
bool Parser::supported_description_type(std::string_view type) {
  std::string t(type);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t.find("realactor") != std::string::npos || t == "application/bml+xml" ||
         t.find("bml-initiative.org/bml") != std::string::npos;
}

// The highest-priority <description> that is supported and holds a behaviour we know (the first
// such one on equal priority); an empty node when there is none.
pugi::xml_node Parser::chosen_description(pugi::xml_node node) {
  pugi::xml_node best;
  double best_priority = 0;
  for (pugi::xml_node d : node.children()) {
    if (d.type() != pugi::node_element || split_qname(d.name()).local != "description") continue;
    if (!supported_description_type(d.attribute("type").value())) continue;
    pugi::xml_node content = d.find_child([](pugi::xml_node n) { return n.type() == pugi::node_element; });
    if (!content || !behaviour_kind(content)) continue;
    double priority = parse_number(d.attribute("priority").value()).value_or(0);
    if (!best || priority > best_priority) {
      best = content;
      best_priority = priority;
    }
  }
  return best;
}

// Realises the description's behaviour instead of the core one. It keeps the core element's id and
// its sync references (BML 1.0: they carry over); its own sync attributes come first.
void Parser::use_description(pugi::xml_node content, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id) {
  auto [type, realactor_element] = *behaviour_kind(content);
  BehaviourSpec alt;
  alt.type = type;
  alt.element = content.name();
  alt.id = spec.id;
  alt.required = spec.required;
  alt.pos = position_of(text_, content);
  read_attributes(content, alt, block, full_id);
  read_content(content, alt, block, full_id);
  normalise_realactor(alt, realactor_element);
  for (const auto& sync : spec.syncs) {
    bool own = std::any_of(alt.syncs.begin(), alt.syncs.end(), [&](const auto& s) { return s.first == sync.first; });
    if (!own && is_sync_point_name(alt.type, sync.first)) alt.syncs.push_back(sync);
  }
  alt.descriptions = spec.descriptions;
  alt.description_used = std::string(content.parent().attribute("type").value());
  spec = std::move(alt);
}

void Parser::read_attributes(pugi::xml_node node, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id) {
  for (pugi::xml_attribute a : node.attributes()) {
    std::string name = a.name();
    if (is_namespace_declaration(a.name()) || name == "id") continue;
    if (attribute_vocabulary(node, a.name()) != Vocabulary::Core) {
      spec.custom_attributes[name] = a.value();
      warn(block.warnings, full_id, warning::kCustomAttributeNotSupported, spec.pos,
           "attribute " + name + "=\"" + a.value() + "\" is kept but not supported");
      continue;
    }
    bool sync = spec.type == BehaviourType::Emit ? is_sync_point_name(BehaviourType::Gesture, name)
                                                 : is_sync_point_name(spec.type, name);
    if (sync) spec.syncs.emplace_back(name, a.value());
    else spec.attributes[name] = a.value();
  }
}

void Parser::read_content(pugi::xml_node node, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id) {
  for (pugi::xml_node child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    std::string_view local = split_qname(child.name()).local;
    if (local == "description") {
      // Richer alternatives: parse_behaviour picks one (chosen_description) or keeps the core behaviour.
      spec.descriptions.push_back(child.attribute("type").value());
    } else if (spec.type == BehaviourType::Speech && local == "text") {
      read_speech_text(child, spec, block, full_id);
    } else if (spec.type == BehaviourType::Speech && local == "file") {
      spec.audio_file = child.attribute("ref").value();
      read_content(child, spec, block, full_id);
    } else if (spec.type == BehaviourType::Emit && local == "event") {
      spec.event_id = child.attribute("id").value();
      spec.event_text = trimmed(child.text().get());
    } else if (local == "stance") {
      spec.attributes["stance"] = child.attribute("type").value();
    } else if (local == "pose") {
      spec.attributes[std::string("pose:") + child.attribute("part").value()] = child.attribute("lexeme").value();
    } else if (element_vocabulary(child) == Vocabulary::Core && spec.type != BehaviourType::Interrupt &&
               spec.type != BehaviourType::Activate) {
      warn(block.warnings, full_id, warning::kParsingFailure, position_of(text_, child),
           "<" + std::string(child.name()) + "> inside <" + spec.element + ">: ignored");
    }
  }
}

std::string Parser::trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

void Parser::read_speech_text(pugi::xml_node text, BehaviourSpec& spec, BlockSpec& block, const std::string& full_id) {
  for (pugi::xml_node n : text.children()) {
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
      std::string_view v = n.value();
      std::size_t i = 0;
      while (i < v.size()) {
        while (i < v.size() && std::isspace(static_cast<unsigned char>(v[i]))) ++i;
        std::size_t start = i;
        while (i < v.size() && !std::isspace(static_cast<unsigned char>(v[i]))) ++i;
        if (i > start) spec.words.emplace_back(v.substr(start, i - start));
      }
    } else if (n.type() == pugi::node_element && split_qname(n.name()).local == "sync") {
      SpeechMark mark;
      mark.id = n.attribute("id").value();
      mark.word_index = spec.words.size();
      if (pugi::xml_attribute t = n.attribute("time")) mark.time = parse_number(t.value());
      bool clash = mark.id == "start" || mark.id == "end";
      for (const SpeechMark& m : spec.marks) clash = clash || m.id == mark.id;
      if (mark.id.empty() || clash) {
        warn(block.warnings, full_id, warning::kParsingFailure, position_of(text_, n),
             mark.id.empty() ? "<sync> without an id in speech text: ignored" : "sync id '" + mark.id + "' used twice: ignored");
        continue;
      }
      spec.marks.push_back(std::move(mark));
    } else if (n.type() == pugi::node_element) {
      read_speech_text(n, spec, block, full_id);  // e.g. emphasis markup: keep its words
    }
  }
}

}  // namespace dubravka::realizer::bml
