#include "dubravka/mqtt/split_messages.hpp"

namespace dubravka::mqtt {

void to_json(nlohmann::json& j, const ClockTick& t) { j = {{"from", t.from}}; }
void from_json(const nlohmann::json& j, ClockTick& t) { t.from = j.at("from").get<std::string>(); }

void to_json(nlohmann::json& j, const SplitStep& s) {
  j = {{"from", s.from}, {"n", s.n}, {"frame", s.frame}, {"round", s.round}, {"settled", s.settled}};
}
void from_json(const nlohmann::json& j, SplitStep& s) {
  s.from = j.at("from").get<std::string>();
  s.n = j.at("n").get<std::uint64_t>();
  s.frame = j.value("frame", false);
  s.round = j.value("round", 0);
  s.settled = j.value("settled", false);
}

void to_json(nlohmann::json& j, const SplitControl& c) { j = {{"from", c.from}, {"what", c.what}, {"detail", c.detail}}; }
void from_json(const nlohmann::json& j, SplitControl& c) {
  c.from = j.at("from").get<std::string>();
  c.what = j.at("what").get<std::string>();
  c.detail = j.value("detail", nlohmann::json::object());
}

void to_json(nlohmann::json& j, const AgentPcm& a) { j = {{"sample_rate", a.sample_rate}, {"samples", a.samples}}; }
void from_json(const nlohmann::json& j, AgentPcm& a) {
  a.sample_rate = j.at("sample_rate").get<int>();
  a.samples = j.at("samples").get<std::vector<std::int16_t>>();
}

void to_json(nlohmann::json& j, const ClockProbe& p) {
  j = {{"from", p.from}, {"to", p.to}, {"id", p.id}, {"sent_ns", p.sent_ns}, {"seen_ns", p.seen_ns}};
}
void from_json(const nlohmann::json& j, ClockProbe& p) {
  p.from = j.at("from").get<std::string>();
  p.to = j.value("to", std::string());
  p.id = j.at("id").get<std::uint64_t>();
  p.sent_ns = j.at("sent_ns").get<std::int64_t>();
  p.seen_ns = j.value("seen_ns", std::int64_t{0});
}

void to_json(nlohmann::json& j, const ClockSkew& c) {
  j = {{"from", c.from}, {"peers", nlohmann::json::object()}};
  for (const auto& [name, p] : c.peers) j["peers"][name] = {{"offset_ms", p.offset_ms}, {"rtt_ms", p.rtt_ms}};
}
void from_json(const nlohmann::json& j, ClockSkew& c) {
  c.from = j.at("from").get<std::string>();
  c.peers.clear();
  const nlohmann::json peers = j.value("peers", nlohmann::json::object());
  for (const auto& [name, p] : peers.items())
    c.peers[name] = {p.value("offset_ms", 0.0), p.value("rtt_ms", 0.0)};
}

void to_json(nlohmann::json& j, const DialogueSnapshot& d) {
  j = {{"run", d.run}, {"step", d.step}, {"round", d.round}, {"state", d.state}};
}
void from_json(const nlohmann::json& j, DialogueSnapshot& d) {
  d.run = j.at("run").get<std::string>();
  d.step = j.at("step").get<std::uint64_t>();
  d.round = j.value("round", 0);
  d.state = j.at("state").get<nlohmann::json::object_t>();  // a json type_error when it is not one
}

MessageRegistry split_registry() {
  MessageRegistry r = MessageRegistry::with_core_types();
  r.add<ClockTick>();
  r.add<SplitStep>();
  r.add<SplitControl>();
  r.add<AgentPcm>();
  r.add<ClockProbe>();
  r.add<ClockSkew>();
  r.add<DialogueSnapshot>();
  return r;
}

}  // namespace dubravka::mqtt
