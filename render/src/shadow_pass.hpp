#pragma once
// The key light's shadow map: an orthographic view fitted to the characters' boxes as the light sees them (a
// standing figure is narrow from the front, so the texels go to the casters), the casters drawn depth only.
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "lit_program.hpp"

namespace dubravka::render {

class ShadowPass {
 public:
  explicit ShadowPass(int size);  // texels a side
  ~ShadowPass();
  ShadowPass(const ShadowPass&) = delete;
  ShadowPass& operator=(const ShadowPass&) = delete;

  // Fits the map to the boxes (inside the sphere `centre`, `radius`) seen from `towards_light` and draws
  // the casters into it: `casters(light_view_proj, texel_m)` with the map's texel size in metres. Leaves the
  // map's framebuffer bound.
  ShadowMapView draw(const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max, glm::vec3 centre,
                     float radius, glm::vec3 towards_light,
                     const std::function<void(const glm::mat4& light_view_proj, float texel_m)>& casters);
  // What the lit programs sample when there are no shadows this frame.
  ShadowMapView off() const;

 private:
  int size_;
  GLuint fbo_ = 0, texture_ = 0;
};

}  // namespace dubravka::render
