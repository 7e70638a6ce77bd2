#pragma once
// Where the characters are this frame, for the passes that fit to them: the shadow map, the terrace and its
// redrawn footprint, and FXAA's rectangle.
#include <vector>

#include <glm/glm.hpp>

#include "character_gpu.hpp"

namespace dubravka::render {

// Each visible character's world box as posed: its joints' reach boxes (after update()), or for a rigid
// model its rest bounds placed by its root.
void character_boxes(const std::vector<CharacterInstance>& instances, std::vector<glm::vec3>& lo, std::vector<glm::vec3>& hi);

// The sphere around all the boxes; false when there are none.
bool bounding_sphere(const std::vector<glm::vec3>& lo, const std::vector<glm::vec3>& hi, glm::vec3& centre, float& radius);

// The middle of the characters' footprints as their roots place them (it moves only when they walk, so the
// background cache lasts while they gesture).
glm::vec3 terrace_centre(const std::vector<CharacterInstance>& instances);

// Each visible character's contact shadow on the terrace: xz centre, xz radii (at most four).
std::vector<glm::vec4> contact_shadows(const std::vector<CharacterInstance>& instances);

}  // namespace dubravka::render
