#pragma once
// Levels of detail for a character's primitives: coarser triangle lists over the same vertices, so skinning
// and morph targets apply unchanged. Made with meshoptimizer on the rest-pose world positions, so each level's
// error is in metres and the renderer can pick the coarsest one whose error stays under a pixel.
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "dubravka/render/model.hpp"

namespace dubravka::render {

// Coarser levels of `p` (finest first), for the rest-pose world positions of its vertices. Triangles that touch
// a vertex moved by a morph target are kept as they are (the face must still form every viseme and action unit);
// the rest is simplified with that seam locked. Then up to two coarser levels marked shadow_only simplify the
// morphing part too, for the shadow map. Unless `keep_order` (blended materials: their look depends on the
// drawing order), each level is reordered for the vertex cache.
std::vector<Lod> build_lods(const Primitive& p, std::span<const glm::vec3> world_positions, bool keep_order);

// The same triangles reordered for the post-transform vertex cache (a no-op for blended primitives).
std::vector<std::uint32_t> cache_ordered(const Primitive& p, const Material* material);

}  // namespace dubravka::render
