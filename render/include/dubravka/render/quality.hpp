#pragma once
// Quality presets of the renderer. Full is the renderer's defaults. Fast is for real-time drawing on a CPU
// rasteriser (Mesa's llvmpipe), where a frame's cost is the number of small triangles shaded and the pixels
// lit: the scene at half the output size, coarser levels of detail, and no shadow map (the soft contact
// shadows under the characters stay). Auto is Fast on a software rasteriser and Full on a GPU.
#include <optional>
#include <string>
#include <string_view>

#include "dubravka/render/renderer.hpp"

namespace dubravka::render {

enum class Quality { Auto, Full, Fast };

// "auto", "full" or "fast"; nullopt for anything else.
std::optional<Quality> parse_quality(std::string_view name);
std::string_view quality_name(Quality q);

// Whether a GL_RENDERER string names a CPU rasteriser (llvmpipe, softpipe, swrast).
bool is_software_rasterizer(std::string_view gl_renderer);
// The same for the current OpenGL context, and that context's GL_RENDERER.
bool current_context_is_software();
std::string current_renderer_name();

// `q` resolved for the current context: Auto becomes Fast on a software rasteriser, Full otherwise.
Quality resolve_quality(Quality q);

// Frames drawn offscreen (a video) do not race the clock: there Auto means Full.
Quality offline_quality(std::string_view name);
// In a window, a name resolved for the current context (unknown names are Auto).
Quality window_quality(std::string_view name);

// `base` with the preset applied (Auto is resolved for the current context first). Fast only lowers what
// `base` asks for: a smaller render scale or a coarser level of detail given in `base` stays.
RendererOptions with_quality(RendererOptions base, Quality q);

}  // namespace dubravka::render
