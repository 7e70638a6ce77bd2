#include "shadow_pass.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "gl_texture.hpp"
#include "ground_footprint.hpp"

namespace dubravka::render {

ShadowPass::ShadowPass(int size) : size_(size) {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size_, size_, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
  set_unmipmapped_clamped_sampling(GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, texture_, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &texture_);
    throw std::runtime_error("render: the shadow map framebuffer is incomplete");
  }
}

ShadowPass::~ShadowPass() {
  glDeleteFramebuffers(1, &fbo_);
  glDeleteTextures(1, &texture_);
}

ShadowMapView ShadowPass::off() const { return {texture_, glm::mat4(1.0f), false, size_}; }

ShadowMapView ShadowPass::draw(const std::vector<glm::vec3>& box_min, const std::vector<glm::vec3>& box_max,
                               glm::vec3 centre, float radius, glm::vec3 towards_light,
                               const std::function<void(const glm::mat4&, float)>& casters) {
  glm::vec3 key = glm::normalize(towards_light);
  glm::vec3 up = std::abs(key.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  glm::mat4 lview = glm::lookAt(centre + key * (radius * 4.0f), centre, up);
  // The depth range reaches far behind the casters, for the receivers.
  glm::vec3 llo(1e30f), lhi(-1e30f);
  for (std::size_t i = 0; i < box_min.size(); ++i)
    for (int c = 0; c < 8; ++c) {
      glm::vec3 l(lview * glm::vec4(box_corner(box_min[i], box_max[i], c), 1.0f));
      llo = glm::min(llo, l);
      lhi = glm::max(lhi, l);
    }
  float margin = 0.02f * radius;
  glm::mat4 lproj = glm::ortho(llo.x - margin, lhi.x + margin, llo.y - margin, lhi.y + margin,
                               std::max(-lhi.z - margin, 0.01f), -llo.z + radius * 4.0f);
  float extent_m = std::max(lhi.x - llo.x, lhi.y - llo.y) + 2.0f * margin;
  glm::mat4 light_vp = lproj * lview;
  glm::mat4 bias = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, size_, size_);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  casters(light_vp, extent_m / float(size_));
  glDisable(GL_POLYGON_OFFSET_FILL);
  return {texture_, bias * light_vp, true, size_};
}

}  // namespace dubravka::render
