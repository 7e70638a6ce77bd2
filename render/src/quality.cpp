#include "dubravka/render/quality.hpp"

#include <algorithm>
#include <cctype>

#include <epoxy/gl.h>

namespace dubravka::render {
namespace {

// Fast's settings, measured in bench/README.md (issue 6): at 1280x720 on llvmpipe with two cores the
// scene at half size and one pixel of level-of-detail error halve the triangles shaded (llvmpipe shades a
// 4x4 block for each, however small); a shadow map costs as much again, even at 512² and darkening only
// the ground (57 instead of 77 frames/s).
constexpr float kFastRenderScale = 0.5f;
constexpr float kFastLodPixelError = 1.0f;

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

}  // namespace

std::optional<Quality> parse_quality(std::string_view name) {
  const std::string n = lower(name);
  if (n == "auto") return Quality::Auto;
  if (n == "full") return Quality::Full;
  if (n == "fast") return Quality::Fast;
  return std::nullopt;
}

std::string_view quality_name(Quality q) {
  switch (q) {
    case Quality::Full: return "full";
    case Quality::Fast: return "fast";
    default: return "auto";
  }
}

bool is_software_rasterizer(std::string_view gl_renderer) {
  const std::string r = lower(gl_renderer);
  return r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
         r.find("swrast") != std::string::npos || r.find("software") != std::string::npos;
}

std::string current_renderer_name() {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

bool current_context_is_software() { return is_software_rasterizer(current_renderer_name()); }

Quality offline_quality(std::string_view name) {
  const Quality q = parse_quality(name).value_or(Quality::Auto);
  return q == Quality::Auto ? Quality::Full : q;
}

Quality window_quality(std::string_view name) { return resolve_quality(parse_quality(name).value_or(Quality::Auto)); }

Quality resolve_quality(Quality q) {
  if (q != Quality::Auto) return q;
  return current_context_is_software() ? Quality::Fast : Quality::Full;
}

RendererOptions with_quality(RendererOptions base, Quality q) {
  if (resolve_quality(q) != Quality::Fast) return base;
  base.render_scale = std::min(base.render_scale, kFastRenderScale);
  base.lod_pixel_error = std::max(base.lod_pixel_error, kFastLodPixelError);
  base.shadow_map = false;
  return base;
}

}  // namespace dubravka::render
