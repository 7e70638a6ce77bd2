#include "dubravka/realizer/feedback.hpp"

#include <cmath>
#include <cstdio>

#include "dubravka/core/xml_text.hpp"

namespace dubravka::realizer {
namespace {

constexpr std::string_view kNs = " xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\"";

std::string attr(std::string_view name, std::string_view value) {
  return " " + std::string(name) + "=\"" + xml_escape(value) + "\"";
}

std::string character_attr(const std::string& character) {
  return character.empty() ? std::string() : attr("characterId", character);
}

}  // namespace

std::string format_seconds(double t) {
  if (std::abs(t) < 0.0005) t = 0;  // no "-0.000"
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

Feedback block_progress(const std::string& block, bool start, double global_time, const std::string& character) {
  Feedback f{"blockProgress", block, block + (start ? ":start" : ":end"), global_time, {}};
  f.xml = "<blockProgress" + std::string(kNs) + attr("id", f.id) + attr("globalTime", format_seconds(global_time)) +
          character_attr(character) + "/>";
  return f;
}

Feedback sync_point_progress(const std::string& block, const std::string& behaviour, const std::string& sync,
                             double local_time, double global_time, const std::string& character) {
  Feedback f{"syncPointProgress", block, block + ":" + behaviour + ":" + sync, global_time, {}};
  f.xml = "<syncPointProgress" + std::string(kNs) + attr("id", f.id) + attr("time", format_seconds(local_time)) +
          attr("globalTime", format_seconds(global_time)) + character_attr(character) + "/>";
  return f;
}

Feedback warning_feedback(const std::string& block, const Warning& warning, double global_time, const std::string& character) {
  Feedback f{"warningFeedback", block, warning.id.empty() ? block : warning.id, global_time, {}};
  f.xml = "<warningFeedback" + std::string(kNs) + attr("id", f.id) + attr("type", warning.type) + character_attr(character) + ">" +
          xml_escape(warning.text) + "</warningFeedback>";
  return f;
}

Feedback prediction_feedback(const PlannedBlock& block, double global_start, double global_time, const std::string& character) {
  Feedback f{"predictionFeedback", block.id(), block.id(), global_time, {}};
  std::string xml = "<predictionFeedback" + std::string(kNs) + character_attr(character) + ">";
  xml += "<bml" + attr("id", block.id()) + attr("globalStart", format_seconds(global_start)) +
         attr("globalEnd", format_seconds(global_start + block.duration)) + "/>";
  for (const PlannedBehaviour& b : block.behaviours) {
    std::string element(type_name(b.type()));
    xml += "<" + element + attr("id", block.id() + ":" + b.id());
    bool speech = b.type() == BehaviourType::Speech;
    for (const PlannedSync& s : b.syncs) {
      if (!s.reported || (speech && s.name != "start" && s.name != "end")) continue;
      xml += attr(s.name, format_seconds(global_start + s.time));
    }
    if (!speech) {
      xml += "/>";
      continue;
    }
    xml += "><text>";
    for (const PlannedSync& s : b.syncs)
      if (s.name != "start" && s.name != "end") xml += "<sync" + attr("id", s.name) + attr("ref", format_seconds(global_start + s.time)) + "/>";
    xml += "</text></" + element + ">";
  }
  f.xml = xml + "</predictionFeedback>";
  return f;
}

Feedback emit_event(const std::string& block, const BehaviourSpec& emit, double global_time, const std::string& character) {
  Feedback f{"emit", block, block + ":" + emit.id, global_time, {}};
  f.xml = "<emit" + attr("id", f.id) + (emit.event_id.empty() ? "" : attr("event", emit.event_id)) +
          attr("globalTime", format_seconds(global_time)) + character_attr(character) + ">" + xml_escape(emit.event_text) + "</emit>";
  return f;
}

}  // namespace dubravka::realizer
