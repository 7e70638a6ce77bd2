#include "dubravka/render/scene.hpp"

#include <opencv2/imgcodecs.hpp>

#include "dubravka/core/paths.hpp"

namespace dubravka::render {

std::filesystem::path kiosk_backdrop_path() { return project_dir() / "assets/backdrops/dubrovnik.jpg"; }

Backdrop kiosk_backdrop() {
  Backdrop b;
  b.mode = BackdropMode::Panorama;
  b.image = cv::imread(kiosk_backdrop_path().string(), cv::IMREAD_COLOR);
  b.horizontal_fov_deg = 110.0f;
  b.horizon = 0.62f;
  return b;
}

}  // namespace dubravka::render
