#include "dubravka/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "dubravka/render/rig.hpp"

namespace dubravka::render {

glm::mat4 Camera::view() const { return glm::lookAt(position, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y_deg), std::max(aspect, 1e-3f), near_clip, far_clip);
}

std::optional<Framing> parse_framing(std::string_view name) {
  if (name == "full" || name == "full-body" || name == "fullbody") return Framing::FullBody;
  if (name == "upper" || name == "upper-body" || name == "upperbody") return Framing::UpperBody;
  if (name == "face" || name == "closeup" || name == "close-up") return Framing::Face;
  return std::nullopt;
}

std::string_view framing_name(Framing f) {
  switch (f) {
    case Framing::FullBody: return "full";
    case Framing::UpperBody: return "upper";
    case Framing::Face: return "face";
  }
  return "full";
}

Camera frame_character(const Model& model, const CharacterPose& pose, Framing framing, float aspect) {
  glm::mat4 root = root_matrix(pose);
  glm::vec3 lo = model.rest_min, hi = model.rest_max;
  float height = std::max(hi.y - lo.y, 0.1f);
  glm::vec3 centre = 0.5f * (lo + hi);
  std::vector<glm::mat4> world;
  world_transforms(model, pose, world);
  auto node_pos = [&](std::string_view name) -> std::optional<glm::vec3> {
    int n = model.find_node(name);
    if (n < 0) return std::nullopt;
    // In character space: undo the root.
    return glm::vec3(glm::inverse(root) * world[n] * glm::vec4(0, 0, 0, 1));
  };

  float y0 = lo.y, y1 = hi.y, fov = 30.0f;
  glm::vec3 focus = centre;
  switch (framing) {
    case Framing::FullBody:
      y0 = lo.y - 0.03f * height;
      y1 = hi.y + 0.04f * height;
      fov = 30.0f;
      break;
    case Framing::UpperBody:
      y0 = lo.y + 0.56f * height;
      y1 = hi.y + 0.03f * height;
      fov = 25.0f;
      if (auto neck = node_pos("Neck")) focus.x = neck->x, focus.z = neck->z;
      break;
    case Framing::Face: {
      float face = 0.165f * height;  // chin to crown, about 0.28 m on a 1.7 m person
      y1 = hi.y + 0.015f * height;
      y0 = y1 - face - 0.03f * height;
      fov = 18.0f;
      if (auto head = node_pos("Head")) {
        focus.x = head->x, focus.z = head->z + 0.04f * height;
      }
      auto l = node_pos("LeftEye"), r = node_pos("RightEye");
      if (l && r) {
        float eyes = 0.5f * (l->y + r->y);
        // Eyes a little above the middle of the frame.
        y0 = eyes - 0.12f * height;
        y1 = eyes + 0.085f * height;
        focus.x = 0.5f * (l->x + r->x);
        focus.z = 0.5f * (l->z + r->z);
      }
      break;
    }
  }
  float region = y1 - y0;
  float half = glm::radians(fov) * 0.5f;
  float distance = 0.5f * region / std::tan(half);
  // Landscape frames fit the height; a narrow portrait frame must also fit the shoulders.
  if (aspect < 0.6f) distance /= std::max(aspect / 0.6f, 0.3f);
  glm::vec3 target(focus.x, 0.5f * (y0 + y1), focus.z);
  glm::vec3 eye = target + glm::vec3(0, 0, distance);
  if (framing == Framing::FullBody) {
    // Slightly above the middle, looking down a little, as a kiosk camera at chest height would.
    eye.y += 0.08f * height;
  }
  Camera cam;
  cam.fov_y_deg = fov;
  cam.position = glm::vec3(root * glm::vec4(eye, 1));
  cam.target = glm::vec3(root * glm::vec4(target, 1));
  cam.near_clip = std::max(0.02f, distance * 0.1f);
  cam.far_clip = 200.0f;
  return cam;
}

}  // namespace dubravka::render
