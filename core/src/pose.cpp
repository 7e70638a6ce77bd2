#include "dubravka/core/pose.hpp"

namespace dubravka {

void to_json(nlohmann::json& j, const Vec3& v) { j = nlohmann::json::array({v.x, v.y, v.z}); }
void from_json(const nlohmann::json& j, Vec3& v) {
  v = {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}
void to_json(nlohmann::json& j, const Quat& q) { j = nlohmann::json::array({q.w, q.x, q.y, q.z}); }
void from_json(const nlohmann::json& j, Quat& q) {
  q = {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>(), j.at(3).get<float>()};
}

// Compact form, one object per kind: {"joints": {"Head": [w,x,y,z]}, "morphs": {"mouthSmile": 0.4}}.
void to_json(nlohmann::json& j, const CharacterPose& p) {
  auto joints = nlohmann::json::object();
  for (const auto& r : p.joints) joints[r.node] = r.rotation;
  auto morphs = nlohmann::json::object();
  for (const auto& m : p.morphs) morphs[m.target] = m.weight;
  auto channels = nlohmann::json::object();
  for (const auto& c : p.channels) channels[c.channel] = c.weight;
  j = {{"character", p.character}, {"time", p.time},     {"root_position", p.root_position},
       {"root_rotation", p.root_rotation}, {"joints", joints}, {"morphs", morphs}, {"channels", channels}};
}
void from_json(const nlohmann::json& j, CharacterPose& p) {
  p.character = j.value("character", "");
  p.time = j.value("time", 0.0);
  if (j.contains("root_position")) j.at("root_position").get_to(p.root_position);
  if (j.contains("root_rotation")) j.at("root_rotation").get_to(p.root_rotation);
  p.joints.clear();
  p.morphs.clear();
  p.channels.clear();
  if (j.contains("joints"))
    for (const auto& [name, q] : j.at("joints").items()) p.joints.push_back({name, q.get<Quat>()});
  if (j.contains("morphs"))
    for (const auto& [name, w] : j.at("morphs").items()) p.morphs.push_back({name, w.get<float>()});
  if (j.contains("channels"))
    for (const auto& [name, w] : j.at("channels").items()) p.channels.push_back({name, w.get<float>()});
}

}  // namespace dubravka
