#include "dubravka/core/perception_messages.hpp"

namespace dubravka {

void to_json(nlohmann::json& j, const MotionArea& m) {
  j = {{"camera", m.camera}, {"area", m.area}, {"present", m.present}, {"event", m.event}, {"activity", m.activity}, {"extent", m.extent}, {"cut", m.cut}};
}
void from_json(const nlohmann::json& j, MotionArea& m) {
  m.camera = j.value("camera", "");
  j.at("area").get_to(m.area);
  j.at("present").get_to(m.present);
  m.event = j.value("event", "");
  m.activity = j.value("activity", 0.0);
  m.extent = j.value("extent", 0.0);
  m.cut = j.value("cut", false);
}

void to_json(nlohmann::json& j, const FaceOrientation& f) {
  j = {{"camera", f.camera}, {"track", f.track},   {"area", f.area},     {"x", f.x},
       {"y", f.y},           {"width", f.width},   {"height", f.height}, {"yaw", f.yaw},
       {"pitch", f.pitch},   {"roll", f.roll},     {"frontal", f.frontal},
       {"attention", f.attention}, {"confidence", f.confidence}};
}
void from_json(const nlohmann::json& j, FaceOrientation& f) {
  f.camera = j.value("camera", "");
  f.track = j.value("track", 0);
  f.area = j.value("area", "");
  f.x = j.value("x", 0);
  f.y = j.value("y", 0);
  f.width = j.value("width", 0);
  f.height = j.value("height", 0);
  f.yaw = j.value("yaw", 0.0);
  f.pitch = j.value("pitch", 0.0);
  f.roll = j.value("roll", 0.0);
  f.frontal = j.value("frontal", false);
  f.attention = j.value("attention", "");
  f.confidence = j.value("confidence", 0.0);
}

void to_json(nlohmann::json& j, const UserState& u) {
  j = {{"area", u.area}, {"present", u.present}, {"attention", u.attention}, {"track", u.track}, {"observer", u.observer}};
}
void from_json(const nlohmann::json& j, UserState& u) {
  j.at("area").get_to(u.area);
  j.at("present").get_to(u.present);
  u.attention = j.value("attention", "");
  u.track = j.value("track", -1);
  u.observer = j.value("observer", false);
}
void to_json(nlohmann::json& j, const Users& u) {
  j = {{"count", u.count}, {"users", u.users}, {"event", u.event}, {"area", u.area}};
}
void from_json(const nlohmann::json& j, Users& u) {
  j.at("count").get_to(u.count);
  u.users = j.value("users", std::vector<UserState>{});
  u.event = j.value("event", "");
  u.area = j.value("area", "");
}

}  // namespace dubravka
