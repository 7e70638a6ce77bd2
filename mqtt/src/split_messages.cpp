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

MessageRegistry split_registry() {
  MessageRegistry r = MessageRegistry::with_core_types();
  r.add<ClockTick>();
  r.add<SplitStep>();
  r.add<SplitControl>();
  r.add<AgentPcm>();
  return r;
}

}  // namespace dubravka::mqtt
