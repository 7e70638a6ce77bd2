#include "lit_program.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/type_ptr.hpp>

namespace dubravka::render {

void use_lit_program(GlProgram& p, const Lighting& lighting, glm::vec3 camera_position, const glm::mat4& view_proj,
                     const ShadowMapView& shadow) {
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, shadow.texture);
  glUseProgram(p.id());
  float level = std::max(lighting.level, 0.0f);
  glm::vec3 key = glm::normalize(lighting.key_direction);
  // Fill from the camera's other side, rim from behind the character.
  glm::vec3 fill = glm::normalize(glm::vec3(-key.x * 0.8f, 0.25f, std::abs(key.z) + 0.3f));
  glm::vec3 rim = glm::normalize(glm::vec3(-key.x * 0.6f, 0.55f, -0.9f));
  glUniform3fv(p["u_camera_pos"], 1, glm::value_ptr(camera_position));
  glUniform3fv(p["u_key_dir"], 1, glm::value_ptr(key));
  glm::vec3 kc = lighting.key_color * lighting.key * level;
  glUniform3fv(p["u_key_color"], 1, glm::value_ptr(kc));
  glUniform3fv(p["u_fill_dir"], 1, glm::value_ptr(fill));
  glm::vec3 fc = glm::vec3(0.85f, 0.9f, 1.0f) * lighting.fill * level;
  glUniform3fv(p["u_fill_color"], 1, glm::value_ptr(fc));
  glUniform3fv(p["u_rim_dir"], 1, glm::value_ptr(rim));
  glm::vec3 rc = glm::vec3(1.0f, 0.95f, 0.9f) * lighting.rim * level;
  glUniform3fv(p["u_rim_color"], 1, glm::value_ptr(rc));
  glm::vec3 sky = glm::vec3(0.55f, 0.65f, 0.8f) * lighting.ambient * level;
  glm::vec3 bounce = glm::vec3(0.45f, 0.38f, 0.3f) * lighting.ambient * level;
  glUniform3fv(p["u_sky_color"], 1, glm::value_ptr(sky));
  glUniform3fv(p["u_bounce_color"], 1, glm::value_ptr(bounce));
  glUniform1f(p["u_exposure"], lighting.exposure);
  glUniformMatrix4fv(p["u_shadow_matrix"], 1, GL_FALSE, glm::value_ptr(shadow.matrix));
  glUniform1i(p["u_shadow_on"], shadow.on ? 1 : 0);
  glm::vec2 texel(1.0f / float(shadow.size));
  glUniform2fv(p["u_shadow_texel"], 1, glm::value_ptr(texel));
  glUniform1i(p["u_shadow_map"], 2);
  glUniformMatrix4fv(p["u_view_proj"], 1, GL_FALSE, glm::value_ptr(view_proj));
}

}  // namespace dubravka::render
