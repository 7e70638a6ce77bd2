#include "dubravka/core/health_messages.hpp"

namespace dubravka {

void to_json(nlohmann::json& j, const Health& h) {
  j = {{"interval_s", h.interval_s}, {"recognizer", h.recognizer}, {"realizer_queue", h.realizer_queue},
       {"pose_fps", h.pose_fps}, {"render_fps", h.render_fps}, {"rss_mb", h.rss_mb}, {"stalled", h.stalled}, {"faults", h.faults}};
  j["cameras"] = nlohmann::json::array();
  for (const auto& c : h.cameras) j["cameras"].push_back({{"id", c.id}, {"fps", c.fps}, {"state", c.state}});
  j["microphones"] = nlohmann::json::array();
  for (const auto& m : h.microphones)
    j["microphones"].push_back({{"id", m.id}, {"level_db", m.level_db}, {"clipped", m.clipped}, {"state", m.state}});
}

void from_json(const nlohmann::json& j, Health& h) {
  h.interval_s = j.at("interval_s").get<double>();
  h.recognizer = j.value("recognizer", "");
  h.realizer_queue = j.value("realizer_queue", 0);
  h.pose_fps = j.value("pose_fps", 0.0);
  h.render_fps = j.value("render_fps", 0.0);
  h.rss_mb = j.value("rss_mb", 0.0);
  h.stalled = j.value("stalled", std::vector<std::string>{});
  h.faults = j.value("faults", std::vector<std::string>{});
  h.cameras.clear();
  for (const auto& c : j.value("cameras", nlohmann::json::array()))
    h.cameras.push_back({c.at("id").get<std::string>(), c.value("fps", 0.0), c.value("state", "")});
  h.microphones.clear();
  for (const auto& m : j.value("microphones", nlohmann::json::array()))
    h.microphones.push_back({m.at("id").get<std::string>(), m.value("level_db", -120.0), m.value("clipped", 0.0), m.value("state", "")});
}

void to_json(nlohmann::json& j, const Fault& f) { j = {{"stage", f.stage}, {"active", f.active}, {"detail", f.detail}}; }

void from_json(const nlohmann::json& j, Fault& f) {
  j.at("stage").get_to(f.stage);
  f.active = j.value("active", true);
  f.detail = j.value("detail", "");
}

}  // namespace dubravka
