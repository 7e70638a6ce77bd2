#pragma once
// The uniforms every lit program (the terrace, the characters) shares: camera, the three lights and the sky,
// exposure, and the key light's shadow map (shaders.hpp: kLighting).
#include <glm/glm.hpp>

#include "dubravka/render/renderer.hpp"
#include "gl_program.hpp"

namespace dubravka::render {

// This frame's shadow map as the lit programs sample it.
struct ShadowMapView {
  GLuint texture = 0;
  glm::mat4 matrix{1.0f};  // world -> shadow map texture coordinates and depth
  bool on = false;
  int size = 1024;         // texels a side
};

// Makes `p` current with the camera, the lights and the shadow map (texture unit 2) bound.
void use_lit_program(GlProgram& p, const Lighting& lighting, glm::vec3 camera_position, const glm::mat4& view_proj,
                     const ShadowMapView& shadow);

}  // namespace dubravka::render
