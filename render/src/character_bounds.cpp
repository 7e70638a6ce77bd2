#include "character_bounds.hpp"

#include <algorithm>

#include "dubravka/render/rig.hpp"
#include "ground_footprint.hpp"

namespace dubravka::render {
namespace {

bool posed_box(const CharacterInstance& inst, std::vector<glm::vec3>& lo, std::vector<glm::vec3>& hi) {
  const Model& m = *inst.model;
  constexpr float kMargin = 0.03f;  // skinning blends between joints a little beyond each one's own box
  glm::vec3 a(1e30f), b(-1e30f);
  bool any = false;
  for (std::size_t n = 0; n < m.joint_boxes.size() && n < inst.world.size(); ++n) {
    const Model::JointBox& box = m.joint_boxes[n];
    if (box.empty()) continue;
    for (int c = 0; c < 8; ++c) {
      glm::vec3 w(inst.world[n] * glm::vec4(box_corner(box.min, box.max, c), 1.0f));
      a = glm::min(a, w);
      b = glm::max(b, w);
    }
    any = true;
  }
  if (!any) return false;
  lo.push_back(a - glm::vec3(kMargin));
  hi.push_back(b + glm::vec3(kMargin));
  return true;
}

glm::vec3 rest_centre(const CharacterInstance& inst) {
  const Model& m = *inst.model;
  return glm::vec3(root_matrix(inst.pose) * glm::vec4(0.5f * (m.rest_min + m.rest_max), 1));
}

}  // namespace

void character_boxes(const std::vector<CharacterInstance>& instances, std::vector<glm::vec3>& lo, std::vector<glm::vec3>& hi) {
  for (const auto& inst : instances) {
    if (!inst.visible) continue;
    if (posed_box(inst, lo, hi)) continue;
    glm::mat4 root = root_matrix(inst.pose);
    const Model& m = *inst.model;
    glm::vec3 a(1e30f), b(-1e30f);
    for (int c = 0; c < 8; ++c) {
      glm::vec3 w(root * glm::vec4(box_corner(m.rest_min, m.rest_max, c), 1));
      a = glm::min(a, w);
      b = glm::max(b, w);
    }
    lo.push_back(a);
    hi.push_back(b);
  }
}

bool bounding_sphere(const std::vector<glm::vec3>& los, const std::vector<glm::vec3>& his, glm::vec3& centre, float& radius) {
  if (los.empty()) return false;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (std::size_t i = 0; i < los.size(); ++i) {
    lo = glm::min(lo, los[i]);
    hi = glm::max(hi, his[i]);
  }
  centre = 0.5f * (lo + hi);
  radius = std::max(0.5f * glm::length(hi - lo), 0.05f);
  return true;
}

glm::vec3 terrace_centre(const std::vector<CharacterInstance>& instances) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  bool any = false;
  for (const auto& inst : instances) {
    if (!inst.visible) continue;
    glm::vec3 c = rest_centre(inst);
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
    any = true;
  }
  if (!any) return glm::vec3(0.0f);
  return glm::vec3(0.5f * (lo.x + hi.x), 0.0f, 0.5f * (lo.z + hi.z));
}

std::vector<glm::vec4> contact_shadows(const std::vector<CharacterInstance>& instances) {
  std::vector<glm::vec4> contacts;
  for (const auto& inst : instances) {
    if (!inst.visible || contacts.size() == 4) continue;
    glm::vec3 c = rest_centre(inst);
    float h = inst.model->rest_max.y - inst.model->rest_min.y;
    contacts.emplace_back(c.x, c.z, 0.16f * h, 0.12f * h);
  }
  return contacts;
}

}  // namespace dubravka::render
