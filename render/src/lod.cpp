#include "lod.hpp"

#include <meshoptimizer.h>

namespace dubravka::render {
namespace {

// Error budgets tried, in metres: each level allows twice the deviation of the one before.
constexpr float kFirstError = 0.0005f;
constexpr int kLevels = 5;
// Levels for the shadow map only: budgets from 2 mm (a texel of a 1024² map over a standing figure), doubling.
constexpr float kShadowFirstError = 0.002f;
constexpr int kShadowLevels = 3;
// A level must drop at least this share of the previous level's triangles to be kept.
constexpr double kMinGain = 0.15;

// `indices` reordered for the post-transform vertex cache, unless `keep_order`.
void reorder_for_cache(std::vector<std::uint32_t>& indices, std::size_t vertices, bool keep_order) {
  if (keep_order) return;
  std::vector<std::uint32_t> ordered(indices.size());
  meshopt_optimizeVertexCache(ordered.data(), indices.data(), indices.size(), vertices);
  indices.swap(ordered);
}

}  // namespace

std::vector<std::uint32_t> cache_ordered(const Primitive& p, const Material* material) {
  std::vector<std::uint32_t> out = p.indices;
  // Blending depends on the order.
  reorder_for_cache(out, p.positions.size(), material && material->alpha_mode == AlphaMode::Blend);
  return out;
}

std::vector<Lod> build_lods(const Primitive& p, std::span<const glm::vec3> world, bool keep_order) {
  std::vector<Lod> lods;
  if (p.indices.size() < 3 * 64 || world.size() != p.positions.size()) return lods;
  std::vector<char> morphed(p.positions.size(), 0);
  for (const MorphTarget& t : p.targets)
    for (std::uint32_t v : t.vertices) morphed[v] = 1;
  std::vector<std::uint32_t> fixed, free;
  for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3) {
    const std::uint32_t* tri = &p.indices[i];
    bool moves = morphed[tri[0]] || morphed[tri[1]] || morphed[tri[2]];
    (moves ? fixed : free).insert((moves ? fixed : free).end(), tri, tri + 3);
  }
  if (free.size() < 3 * 64) return lods;
  // With the morphing part kept whole, the seam to it must not move: lock every border.
  unsigned options = fixed.empty() ? 0u : unsigned(meshopt_SimplifyLockBorder);
  float scale = meshopt_simplifyScale(&world[0].x, world.size(), sizeof(glm::vec3));
  if (!(scale > 0.0f)) return lods;
  // Each level simplifies the one before (far fewer triangles to work on); its error is bounded by the sum.
  std::size_t previous = p.indices.size();
  float budget = kFirstError, reached = 0.0f;
  std::vector<std::uint32_t> source = std::move(free);
  for (int level = 0; level < kLevels; ++level, budget *= 2.0f) {
    std::vector<std::uint32_t> simple(source.size());
    float error = 0.0f;
    simple.resize(meshopt_simplify(simple.data(), source.data(), source.size(), &world[0].x, world.size(),
                                   sizeof(glm::vec3), 0, (budget - reached) / scale, options, &error));
    std::size_t total = fixed.size() + simple.size();
    if (double(total) > double(previous) * (1.0 - kMinGain)) continue;
    reached += error * scale;
    source = simple;
    Lod lod;
    lod.indices = fixed;
    lod.indices.insert(lod.indices.end(), simple.begin(), simple.end());
    reorder_for_cache(lod.indices, p.positions.size(), keep_order);
    lod.error_m = reached;
    previous = total;
    lods.push_back(std::move(lod));
  }
  if (fixed.empty()) return lods;
  // For the shadow map, coarser levels that simplify the morphing part as well, nothing locked: the
  // shadow pass would otherwise draw the face's few thousand triangles at every distance.
  // They start from the finest level of at most kShadowFirstError / 2 (fewer triangles to work on).
  std::vector<std::uint32_t> all = p.indices;
  reached = 0.0f;
  for (const Lod& l : lods)
    if (l.error_m <= kShadowFirstError * 0.5f) {
      all = l.indices;
      reached = l.error_m;
    }
  previous = lods.empty() ? p.indices.size() : lods.back().indices.size();
  budget = kShadowFirstError;
  for (int level = 0; level < kShadowLevels; ++level, budget *= 2.0f) {
    std::vector<std::uint32_t> simple(all.size());
    float error = 0.0f;
    simple.resize(meshopt_simplify(simple.data(), all.data(), all.size(), &world[0].x, world.size(), sizeof(glm::vec3), 0,
                                   (budget - reached) / scale, 0, &error));
    if (double(simple.size()) > double(previous) * (1.0 - kMinGain)) continue;
    reached += error * scale;
    all = simple;
    Lod lod;
    lod.indices = std::move(simple);
    reorder_for_cache(lod.indices, p.positions.size(), keep_order);
    lod.error_m = reached;
    lod.shadow_only = true;
    previous = all.size();
    lods.push_back(std::move(lod));
  }
  return lods;
}

}  // namespace dubravka::render
