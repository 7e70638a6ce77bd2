#pragma once
// The kiosk's scene: the project's Dubrovnik backdrop (assets/backdrops/dubrovnik.jpg, painted by
// render/tools/paint_backdrop.cpp) as a panorama behind the guide.
#include <filesystem>

#include "dubravka/render/renderer.hpp"

namespace dubravka::render {

std::filesystem::path kiosk_backdrop_path();  // project_dir()/assets/backdrops/dubrovnik.jpg
// The backdrop, or an empty one (procedural sky and sea) when the image is missing.
Backdrop kiosk_backdrop();

}  // namespace dubravka::render
