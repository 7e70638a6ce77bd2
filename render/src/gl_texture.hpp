#pragma once
// 2D textures from decoded glTF images (mipmapped, the sampler's wrap and filter modes).
#include <cstdint>

#include <epoxy/gl.h>

#include "dubravka/render/model.hpp"

namespace dubravka::render {

GLuint make_texture(const Image& image, const Texture& sampler, bool srgb);
GLuint make_solid_texture(std::uint8_t r, std::uint8_t g, std::uint8_t b, bool srgb);  // 1x1
// The bound 2D texture, sampled without mipmaps: `filter` (GL_LINEAR or GL_NEAREST) both ways,
// clamped at the edges (render targets, the shadow map, text labels).
void set_unmipmapped_clamped_sampling(GLenum filter);

}  // namespace dubravka::render
