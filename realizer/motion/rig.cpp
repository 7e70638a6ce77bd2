#include "dubravka/realizer/motion/rig.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dubravka/core/paths.hpp"

namespace dubravka::realizer::motion {
namespace {

using nlohmann::json;

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(path.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint32_t u32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as is every machine we build for
}

// The JSON document of a .glb (its first chunk) or of a .gltf text file.
json gltf_json(const std::filesystem::path& path) {
  std::string bytes = read_all(path);
  std::string text;
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
    if (bytes.size() < 20) throw RigError(path.string() + ": truncated GLB header");
    std::uint32_t length = u32(bytes, 12);
    if (u32(bytes, 16) != 0x4E4F534Au || 20ull + length > bytes.size())
      throw RigError(path.string() + ": the GLB's first chunk is not a complete JSON chunk");
    text = bytes.substr(20, length);
  } else {
    text = std::move(bytes);
  }
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw RigError(path.string() + ": the glTF JSON does not parse");
  return j;
}

glm::vec3 vec3_of(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw RigError(where + ": expected [x, y, z]");
  return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

glm::quat euler_degrees(const glm::vec3& e) { return rot_z(e.z) * rot_y(e.y) * rot_x(e.x); }

// The standard direction of a limb in the T-pose, for "auto" rest corrections.
std::optional<glm::vec3> standard_direction(Joint j) {
  switch (j) {
    case Joint::LeftShoulder: case Joint::LeftUpperArm: case Joint::LeftForeArm: case Joint::LeftHand:
      return glm::vec3(1, 0, 0);
    case Joint::RightShoulder: case Joint::RightUpperArm: case Joint::RightForeArm: case Joint::RightHand:
      return glm::vec3(-1, 0, 0);
    case Joint::LeftUpLeg: case Joint::LeftLeg: case Joint::RightUpLeg: case Joint::RightLeg:
      return glm::vec3(0, -1, 0);
    case Joint::Spine: case Joint::Spine1: case Joint::Spine2: case Joint::Neck: return glm::vec3(0, 1, 0);
    default: return std::nullopt;
  }
}

// The standard child that gives a joint's bone direction.
Joint bone_child(Joint j) {
  switch (j) {
    case Joint::LeftShoulder: return Joint::LeftUpperArm;
    case Joint::LeftUpperArm: return Joint::LeftForeArm;
    case Joint::LeftForeArm: return Joint::LeftHand;
    case Joint::LeftHand: return Joint::LeftMiddle1;
    case Joint::RightShoulder: return Joint::RightUpperArm;
    case Joint::RightUpperArm: return Joint::RightForeArm;
    case Joint::RightForeArm: return Joint::RightHand;
    case Joint::RightHand: return Joint::RightMiddle1;
    case Joint::LeftUpLeg: return Joint::LeftLeg;
    case Joint::LeftLeg: return Joint::LeftFoot;
    case Joint::RightUpLeg: return Joint::RightLeg;
    case Joint::RightLeg: return Joint::RightFoot;
    case Joint::Spine: return Joint::Spine1;
    case Joint::Spine1: return Joint::Spine2;
    case Joint::Spine2: return Joint::Neck;
    case Joint::Neck: return Joint::Head;
    default: return Joint::Count;
  }
}

glm::quat swing(const glm::vec3& from, const glm::vec3& to) {
  glm::vec3 a = glm::normalize(from), b = glm::normalize(to);
  float c = glm::dot(a, b);
  if (c > 0.999999f) return glm::quat(1, 0, 0, 0);
  glm::vec3 axis = glm::cross(a, b);
  if (glm::length(axis) < 1e-6f) axis = std::abs(a.x) < 0.9f ? glm::cross(a, glm::vec3(1, 0, 0)) : glm::cross(a, glm::vec3(0, 1, 0));
  return glm::angleAxis(std::acos(std::clamp(c, -1.0f, 1.0f)), glm::normalize(axis));
}

}  // namespace

std::filesystem::path Rig::profile_path(const std::string& name_or_path) {
  std::filesystem::path p(name_or_path);
  if (p.has_extension() || p.has_parent_path()) return p;
  return project_dir() / "assets" / "rigs" / (name_or_path + ".json");
}

Rig Rig::load(const std::filesystem::path& profile) {
  return from_profile_text(read_all(profile), profile.parent_path(), profile.string());
}

Rig Rig::from_profile_text(std::string_view text, const std::filesystem::path& base_dir, const std::string& source,
                           const std::filesystem::path& glb_override) {
  try {
    return parse(text, base_dir, source, glb_override);
  } catch (const nlohmann::json::exception& e) {
    throw RigError(source + ": " + e.what());
  }
}

Rig Rig::parse(std::string_view text, const std::filesystem::path& base_dir, const std::string& source,
               const std::filesystem::path& glb_override) {
  json p = json::parse(text, nullptr, false);
  if (p.is_discarded() || !p.is_object()) throw RigError(source + ": not a JSON object");
  Rig rig;
  rig.character_ = p.value("character", std::string());
  if (rig.character_.empty()) throw RigError(source + ": \"character\" (the character id) is missing");

  std::filesystem::path glb = glb_override;
  if (glb.empty()) {
    if (!p.contains("gltf") || !p["gltf"].is_string()) throw RigError(source + ": \"gltf\" (the character file) is missing");
    glb = p["gltf"].get<std::string>();
    if (glb.is_relative()) {
      std::filesystem::path local = base_dir / glb;
      glb = std::filesystem::exists(local) ? local : shared_assets_dir() / glb;
    }
  }
  json g;
  try {
    g = gltf_json(glb);
  } catch (const RigError& e) {
    throw RigError(source + ": " + e.what());
  }
  const json& nodes = g.contains("nodes") && g["nodes"].is_array() ? g["nodes"] : json::array();
  if (nodes.empty()) throw RigError(glb.string() + ": no nodes");
  rig.nodes_.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const json& n = nodes[i];
    if (!n.is_object()) throw RigError(glb.string() + ": node " + std::to_string(i) + " is not an object");
    GltfNode& node = rig.nodes_[i];
    node.name = n.value("name", std::string());
    if (n.contains("translation")) node.translation = vec3_of(n["translation"], glb.string() + ": node " + node.name);
    if (n.contains("scale")) node.scale = vec3_of(n["scale"], glb.string() + ": node " + node.name);
    if (n.contains("rotation")) {
      const json& r = n["rotation"];
      if (!r.is_array() || r.size() != 4) throw RigError(glb.string() + ": node " + node.name + ": bad rotation");
      node.rotation = glm::normalize(glm::quat(r[3].get<float>(), r[0].get<float>(), r[1].get<float>(), r[2].get<float>()));
    }
    if (n.contains("children") && n["children"].is_array())
      for (const json& c : n["children"]) {
        if (!c.is_number_integer() || c.get<long long>() < 0 || c.get<std::size_t>() >= nodes.size())
          throw RigError(glb.string() + ": node " + node.name + " has a bad child index");
        std::size_t ci = c.get<std::size_t>();
        if (ci == i || rig.nodes_[ci].parent >= 0) throw RigError(glb.string() + ": node hierarchy is not a tree");
        rig.nodes_[ci].parent = static_cast<int>(i);
      }
  }
  if (g.contains("skins") && g["skins"].is_array())
    for (const json& s : g["skins"])
      if (s.is_object() && s.contains("joints") && s["joints"].is_array())
        for (const json& j : s["joints"])
          if (j.is_number_integer() && j.get<long long>() >= 0 && j.get<std::size_t>() < nodes.size())
            rig.nodes_[j.get<std::size_t>()].skin_joint = true;
  if (g.contains("meshes") && g["meshes"].is_array())
    for (const json& m : g["meshes"]) {
      if (!m.is_object() || !m.contains("extras") || !m["extras"].is_object()) continue;
      const json& names = m["extras"].value("targetNames", json::array());
      for (const json& n : names)
        if (n.is_string() && std::find(rig.morph_names_.begin(), rig.morph_names_.end(), n.get<std::string>()) == rig.morph_names_.end())
          rig.morph_names_.push_back(n.get<std::string>());
    }

  // Topological order (parents first); a cycle leaves nodes unvisited.
  {
    std::vector<std::vector<int>> children(rig.nodes_.size());
    std::vector<int> roots;
    for (std::size_t i = 0; i < rig.nodes_.size(); ++i) {
      if (rig.nodes_[i].parent < 0) roots.push_back(static_cast<int>(i));
      else children[rig.nodes_[i].parent].push_back(static_cast<int>(i));
    }
    std::vector<int> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      int n = stack.back();
      stack.pop_back();
      rig.order_.push_back(n);
      for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back(*it);
    }
    if (rig.order_.size() != rig.nodes_.size()) throw RigError(glb.string() + ": node hierarchy has a cycle");
  }

  // Standard joints: the node of that name, preferring skin joints (names may repeat on mesh nodes).
  rig.std_node_.fill(-1);
  if (!p.contains("joints") || !p["joints"].is_object()) throw RigError(source + ": \"joints\" (standard joint -> node) is missing");
  for (const auto& [std_name, node_name] : p["joints"].items()) {
    auto joint = joint_by_name(std_name);
    if (!joint) throw RigError(source + ": \"" + std_name + "\" is not a standard joint");
    if (!node_name.is_string()) throw RigError(source + ": joint " + std_name + ": the node name must be a string");
    int found = -1;
    for (std::size_t i = 0; i < rig.nodes_.size(); ++i)
      if (rig.nodes_[i].name == node_name.get<std::string>() && (found < 0 || (rig.nodes_[i].skin_joint && !rig.nodes_[found].skin_joint)))
        found = static_cast<int>(i);
    if (found < 0) throw RigError(source + ": joint " + std_name + ": no node named \"" + node_name.get<std::string>() + "\" in " + glb.string());
    rig.std_node_[index(*joint)] = found;
  }
  for (Joint required : {Joint::Hips, Joint::Spine, Joint::Head, Joint::LeftUpperArm, Joint::LeftForeArm, Joint::LeftHand,
                         Joint::RightUpperArm, Joint::RightForeArm, Joint::RightHand})
    if (!rig.has(required)) throw RigError(source + ": the standard joint " + std::string(joint_name(required)) + " must be mapped");

  if (p.contains("followers")) {
    if (!p["followers"].is_object()) throw RigError(source + ": \"followers\" must be an object");
    for (const auto& [std_name, list] : p["followers"].items()) {
      auto joint = joint_by_name(std_name);
      if (!joint || !list.is_array()) throw RigError(source + ": followers: \"" + std_name + "\" must be a standard joint with a list of nodes");
      for (const json& n : list) {
        int found = -1;
        for (std::size_t i = 0; i < rig.nodes_.size(); ++i)
          if (n.is_string() && rig.nodes_[i].name == n.get<std::string>()) found = static_cast<int>(i);
        if (found < 0) throw RigError(source + ": followers of " + std_name + ": no such node " + n.dump());
        rig.followers_.emplace_back(found, *joint);
      }
    }
  }
  // Rest-pose corrections, applied from the root down so that a corrected limb carries its children.
  rig.compute_rest_globals();
  if (p.contains("rest_correction")) {
    if (!p["rest_correction"].is_object()) throw RigError(source + ": \"rest_correction\" must be an object");
    std::vector<std::pair<Joint, json>> corrections;
    for (const auto& [std_name, value] : p["rest_correction"].items()) {
      auto joint = joint_by_name(std_name);
      if (!joint || !rig.has(*joint)) throw RigError(source + ": rest_correction: \"" + std_name + "\" is not a mapped standard joint");
      corrections.emplace_back(*joint, value);
    }
    std::sort(corrections.begin(), corrections.end(), [](auto& a, auto& b) { return a.first < b.first; });
    for (auto& [joint, value] : corrections) {
      int n = rig.node_of(joint);
      glm::quat delta(1, 0, 0, 0);
      if (value.is_string() && value.get<std::string>() == "auto") {
        auto dir = standard_direction(joint);
        Joint child = bone_child(joint);
        if (!dir || child == Joint::Count || !rig.has(child))
          throw RigError(source + ": rest_correction " + std::string(joint_name(joint)) + ": \"auto\" needs a limb joint with a mapped child");
        delta = swing(rig.rest_pos_[rig.node_of(child)] - rig.rest_pos_[n], *dir);
      } else {
        delta = euler_degrees(vec3_of(value, source + ": rest_correction " + std::string(joint_name(joint))));
      }
      int parent = rig.nodes_[n].parent;
      glm::quat parent_rot = parent >= 0 ? rig.rest_rot_[parent] : glm::quat(1, 0, 0, 0);
      rig.nodes_[n].rotation = glm::normalize(glm::inverse(parent_rot) * delta * rig.rest_rot_[n]);
      rig.compute_rest_globals();
    }
  }

  // Face channels.
  rig.morph_terms_.assign(rig.morph_names_.size(), {});
  if (p.contains("channels")) {
    if (!p["channels"].is_object()) throw RigError(source + ": \"channels\" must be an object");
    for (const auto& [channel_name_text, terms] : p["channels"].items()) {
      auto channel = channel_by_name(channel_name_text);
      if (!channel) throw RigError(source + ": \"" + channel_name_text + "\" is not a standard face channel (AU<n> or a viseme)");
      if (!terms.is_array()) throw RigError(source + ": channel " + channel_name_text + ": expected a list of terms");
      for (const json& t : terms) {
        if (!t.is_object()) throw RigError(source + ": channel " + channel_name_text + ": a term must be an object");
        float weight = t.value("weight", 1.0f);
        if (t.contains("morph")) {
          std::string morph = t["morph"].is_string() ? t["morph"].get<std::string>() : std::string();
          auto it = std::find(rig.morph_names_.begin(), rig.morph_names_.end(), morph);
          if (it == rig.morph_names_.end())
            throw RigError(source + ": channel " + channel_name_text + ": no morph target \"" + morph + "\" in " + glb.string());
          rig.morph_terms_[static_cast<std::size_t>(it - rig.morph_names_.begin())].push_back({*channel, weight});
        } else if (t.contains("node")) {
          std::string node = t["node"].is_string() ? t["node"].get<std::string>() : std::string();
          int found = -1;
          for (std::size_t i = 0; i < rig.nodes_.size(); ++i)
            if (rig.nodes_[i].name == node) found = static_cast<int>(i);
          if (found < 0) throw RigError(source + ": channel " + channel_name_text + ": no node \"" + node + "\"");
          glm::vec3 e = t.contains("rotation") ? vec3_of(t["rotation"], source + ": channel " + channel_name_text) : glm::vec3(0);
          rig.node_terms_.push_back({found, *channel, euler_degrees(e * weight)});
        } else {
          throw RigError(source + ": channel " + channel_name_text + ": a term needs \"morph\" or \"node\"");
        }
        rig.channel_mapped_[*channel] = true;
      }
    }
  }

  if (p.contains("eye_centre")) rig.eye_offset_ = vec3_of(p["eye_centre"], source + ": eye_centre");
  rig.finish(source);

  if (p.contains("stand")) {
    const json& st = p["stand"];
    if (!st.is_object()) throw RigError(source + ": \"stand\" must be an object");
    rig.arm_down_ = std::clamp(st.value("arm_down", rig.arm_down_), 0.0f, 90.0f);
    rig.elbow_bend_ = std::clamp(st.value("elbow", rig.elbow_bend_), 0.0f, 90.0f);
  }
  if (p.contains("hand_radius") && p["hand_radius"].is_number()) rig.measures_.hand_radius = p["hand_radius"].get<float>();
  if (p.contains("capsules")) {
    if (!p["capsules"].is_array()) throw RigError(source + ": \"capsules\" must be a list");
    for (const json& c : p["capsules"]) {
      if (!c.is_object()) throw RigError(source + ": a capsule must be an object");
      Capsule cap;
      cap.name = c.value("name", std::string("capsule"));
      auto a = joint_by_name(c.value("from", std::string()));
      auto b = joint_by_name(c.value("to", c.value("from", std::string())));
      if (!a || !b) throw RigError(source + ": capsule " + cap.name + ": \"from\"/\"to\" must be standard joints");
      cap.a = *a;
      cap.b = *b;
      if (c.contains("from_offset")) cap.offset_a = vec3_of(c["from_offset"], source + ": capsule " + cap.name);
      if (c.contains("to_offset")) cap.offset_b = vec3_of(c["to_offset"], source + ": capsule " + cap.name);
      cap.radius = c.value("radius", 0.1f);
      if (!(cap.radius > 0)) throw RigError(source + ": capsule " + cap.name + ": radius must be positive");
      rig.capsules_.push_back(cap);
    }
  }
  return rig;
}

}  // namespace dubravka::realizer::motion
