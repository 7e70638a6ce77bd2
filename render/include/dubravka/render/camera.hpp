#pragma once
// A perspective camera and the kiosk's framing presets (full body, upper body, face close-up), computed from
// a character's posed skeleton and rest bounds.
#include <optional>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "dubravka/core/pose.hpp"
#include "dubravka/render/model.hpp"

namespace dubravka::render {

struct Camera {
  glm::vec3 position{0.0f, 1.5f, 3.0f};
  glm::vec3 target{0.0f, 1.5f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_deg = 30.0f;  // vertical field of view
  float near_clip = 0.05f;
  float far_clip = 200.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
};

enum class Framing { FullBody, UpperBody, Face };

// "full", "upper", "face" (also "full-body", "upper-body", "closeup").
std::optional<Framing> parse_framing(std::string_view name);
std::string_view framing_name(Framing f);

// A camera in front of the character (on its +z side, following its root rotation) that fits the framed
// region in the image height.
Camera frame_character(const Model& model, const CharacterPose& pose, Framing framing, float aspect);

}  // namespace dubravka::render
