#include "dubravka/core/behaviour_messages.hpp"

#include <stdexcept>

namespace dubravka {

NLOHMANN_JSON_SERIALIZE_ENUM(BmlPriority, {{BmlPriority::Normal, "normal"},
                                           {BmlPriority::Merge, "merge"},
                                           {BmlPriority::Interrupt, "interrupt"}})

void to_json(nlohmann::json& j, const BmlRequest& r) {
  j = {{"character", r.character}, {"xml", r.xml}, {"priority", r.priority}};
}
void from_json(const nlohmann::json& j, BmlRequest& r) {
  r.character = j.value("character", "dubravka");
  j.at("xml").get_to(r.xml);
  const auto p = j.value("priority", std::string("normal"));
  if (p != "normal" && p != "merge" && p != "interrupt") throw std::invalid_argument("unknown BML priority '" + p + "'");
  r.priority = nlohmann::json(p).get<BmlPriority>();
}

void to_json(nlohmann::json& j, const Utterance& u) {
  j = {{"text", u.text}, {"addressee", u.addressee}, {"state", u.state}, {"bml_id", u.bml_id}};
}
void from_json(const nlohmann::json& j, Utterance& u) {
  j.at("text").get_to(u.text);
  j.at("addressee").get_to(u.addressee);
  u.state = j.value("state", "");
  u.bml_id = j.value("bml_id", "");
}

void to_json(nlohmann::json& j, const RealizerFeedback& f) {
  j = {{"kind", f.kind}, {"block", f.block}, {"id", f.id}, {"xml", f.xml}};
}
void from_json(const nlohmann::json& j, RealizerFeedback& f) {
  j.at("kind").get_to(f.kind);
  f.block = j.value("block", "");
  f.id = j.value("id", "");
  f.xml = j.value("xml", "");
}

}  // namespace dubravka
