// The gesture lexicon (assets/gestures/lexicon.json): gesture types with their phases, hand placements,
// shapes and variations, read and checked once; the named hand shapes.
#include "dubravka/realizer/motion/gesture.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dubravka/core/paths.hpp"

namespace dubravka::realizer::motion {
namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(path.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

glm::vec3 vec3_field(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw RigError(where + ": expected [x, y, z]");
  return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

std::string string_field(const json& j, const char* name, const std::string& fallback, const std::string& where) {
  if (!j.contains(name)) return fallback;
  if (!j[name].is_string()) throw RigError(where + ": \"" + name + "\" must be a string");
  return j[name].get<std::string>();
}

HandPlacement placement_of(const json& j, const HandPlacement& base, const std::string& where) {
  if (!j.is_object()) throw RigError(where + ": expected an object");
  HandPlacement p = base;
  p.anchor = string_field(j, "anchor", p.anchor, where);
  if (j.contains("offset")) p.offset = vec3_field(j["offset"], where + ".offset");
  p.shape = upper(string_field(j, "shape", p.shape, where));
  p.palm = upper(string_field(j, "palm", p.palm, where));
  p.fingers = upper(string_field(j, "fingers", p.fingers, where));
  if (!hand_shape(p.shape)) throw RigError(where + ": unknown hand shape \"" + p.shape + "\"");
  static const std::vector<std::string> anchors = {"shoulder", "chest", "belly", "head", "mouth", "forehead", "ear",
                                                   "hips", "other_arm", "other_shoulder", "heart", "chin"};
  if (std::find(anchors.begin(), anchors.end(), p.anchor) == anchors.end()) throw RigError(where + ": unknown anchor \"" + p.anchor + "\"");
  return p;
}

}  // namespace

std::optional<HandShape> hand_shape(std::string_view name) {
  static const std::map<std::string, HandShape> shapes = {
      {"OPENHAND", {5, 5, 5, 5, 5}},       {"OPEN", {5, 5, 5, 5, 5}},         {"FLAT", {0, 0, 0, 0, 0}},
      {"RELAXED", {15, 15, 22, 28, 34}},   {"FIST", {55, 90, 95, 95, 95}},    {"INDEXFINGER", {55, 2, 95, 95, 95}},
      {"INDEX", {55, 2, 95, 95, 95}},      {"THUMB", {0, 90, 95, 95, 95}},    {"FINGER-RING", {40, 55, 12, 12, 14}},
      {"RING", {40, 55, 12, 12, 14}},      {"CUP", {22, 35, 38, 40, 42}},     {"PURSE", {48, 58, 60, 60, 60}},
      {"CLAW", {30, 50, 55, 55, 55}},      {"VICTORY", {55, 2, 2, 95, 95}},   {"TWO", {55, 2, 2, 95, 95}},
      {"PHONE", {0, 90, 95, 95, 0}},
  };
  auto it = shapes.find(upper(name));
  if (it == shapes.end()) return std::nullopt;
  return it->second;
}

std::filesystem::path GestureLexicon::default_path() { return project_dir() / "assets" / "gestures" / "lexicon.json"; }

GestureLexicon GestureLexicon::load(const std::filesystem::path& path) { return parse(read_text(path), path.string()); }

GestureLexicon GestureLexicon::parse(std::string_view text, const std::string& source) {
  try {
    return parse_unchecked(text, source);
  } catch (const json::exception& e) {
    throw RigError(source + ": " + e.what());
  }
}

GestureLexicon GestureLexicon::parse_unchecked(std::string_view text, const std::string& source) {
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) throw RigError(source + ": not a JSON object");
  if (!doc.contains("gestures") || !doc["gestures"].is_array()) throw RigError(source + ": \"gestures\" (a list) is missing");
  GestureLexicon lex;
  for (std::size_t i = 0; i < doc["gestures"].size(); ++i) {
    const json& g = doc["gestures"][i];
    std::string where = source + ": gesture " + std::to_string(i + 1);
    if (!g.is_object()) throw RigError(where + ": expected an object");
    GestureType type;
    type.name = string_field(g, "name", "", where);
    if (type.name.empty()) throw RigError(where + ": \"name\" is missing");
    where += " (" + type.name + ")";
    if (g.contains("aliases")) {
      if (!g["aliases"].is_array()) throw RigError(where + ": \"aliases\" must be a list");
      for (const json& a : g["aliases"])
        if (a.is_string()) type.aliases.push_back(a.get<std::string>());
    }
    type.category = string_field(g, "category", "generic", where);
    type.hands = string_field(g, "hands", type.hands, where);
    if (type.hands != "right" && type.hands != "left" && type.hands != "both") throw RigError(where + ": \"hands\" must be right, left or both");
    type.two_handed = string_field(g, "two_handed", type.two_handed, where);
    if (g.contains("phases")) {
      const json& p = g["phases"];
      if (!p.is_array() || p.size() != 6) throw RigError(where + ": \"phases\" must list ready, strokeStart, stroke, strokeEnd, relax, end");
      double last = 0;
      for (std::size_t k = 0; k < 6; ++k) {
        if (!p[k].is_number()) throw RigError(where + ": phases must be numbers");
        type.phases[k] = p[k].get<double>();
        if (!(type.phases[k] >= last) || type.phases[k] > 60) throw RigError(where + ": phases must be nondecreasing seconds (at most 60)");
        last = type.phases[k];
      }
    }
    if (g.contains("pose")) type.pose = placement_of(g["pose"], type.pose, where + ".pose");
    if (g.contains("other")) type.other = placement_of(g["other"], type.pose, where + ".other");
    if (g.contains("stroke")) {
      const json& s = g["stroke"];
      if (!s.is_object()) throw RigError(where + ": \"stroke\" must be an object");
      type.stroke_direction = upper(string_field(s, "direction", type.stroke_direction, where + ".stroke"));
      type.trajectory = upper(string_field(s, "trajectory", type.trajectory, where + ".stroke"));
      if (s.contains("amplitude")) {
        if (!s["amplitude"].is_number()) throw RigError(where + ": stroke amplitude must be a number");
        type.amplitude = s["amplitude"].get<float>();
      }
      if (s.contains("cycles")) {
        if (!s["cycles"].is_number_integer()) throw RigError(where + ": stroke cycles must be an integer");
        type.cycles = std::clamp(s["cycles"].get<int>(), 1, 20);
      }
    }
    if (g.contains("body")) {
      const json& b = g["body"];
      if (!b.is_object()) throw RigError(where + ": \"body\" must be an object");
      type.spine = std::clamp(b.value("spine", 0.0f), -30.0f, 60.0f);
      type.shoulders = std::clamp(b.value("shoulders", 0.0f), -20.0f, 25.0f);
      type.head = std::clamp(b.value("head", 0.0f), -30.0f, 30.0f);
    }
    if (g.contains("variations")) {
      if (!g["variations"].is_array()) throw RigError(where + ": \"variations\" must be a list");
      for (const json& v : g["variations"]) {
        if (!v.is_object()) throw RigError(where + ": a variation must be an object");
        GestureVariation var;
        var.name = string_field(v, "name", "", where + ".variations");
        if (var.name.empty()) throw RigError(where + ": a variation needs a name");
        var.amplitude = std::clamp(v.value("amplitude", 1.0f), 0.0f, 3.0f);
        if (v.contains("shift")) var.shift = vec3_field(v["shift"], where + ": variation " + var.name);
        var.hands = string_field(v, "hands", "", where + ".variations");
        var.cycles = v.contains("cycles") && v["cycles"].is_number_integer() ? std::clamp(v["cycles"].get<int>(), 1, 20) : 0;
        type.variations.push_back(var);
      }
    }
    std::size_t at = lex.types_.size();
    for (const std::string& n : [&] { auto all = type.aliases; all.push_back(type.name); return all; }()) {
      std::string key = upper(n);
      if (lex.by_name_.count(key)) throw RigError(where + ": the name \"" + n + "\" is used twice");
      lex.by_name_[key] = at;
    }
    lex.types_.push_back(std::move(type));
  }
  return lex;
}

const GestureType* GestureLexicon::find(std::string_view lexeme) const {
  auto it = by_name_.find(upper(lexeme));
  return it == by_name_.end() ? nullptr : &types_[it->second];
}

GesturePhaseLookup lexicon_phases(const GestureLexicon& lexicon) {
  return [&lexicon](const BehaviourSpec& spec) -> std::optional<std::array<double, 6>> {
    const bool pointing = spec.type == BehaviourType::Pointing;
    const GestureType* type = lexicon.find(pointing ? std::string("POINT") : spec.attribute("lexeme"));
    if (!type) return std::nullopt;
    return type->phases;
  };
}
}  // namespace dubravka::realizer::motion
