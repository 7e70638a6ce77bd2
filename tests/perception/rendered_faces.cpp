#include "rendered_faces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "dubravka/core/paths.hpp"
#include "dubravka/render/visitor.hpp"

namespace dubravka::perception::test {
namespace fs = std::filesystem;

namespace {
constexpr double kRad = std::numbers::pi / 180.0;
constexpr float kCameraHeight = 1.6f;  // about the characters' eye height: the camera sits on the kiosk's screen
}  // namespace

std::vector<fs::path> visitor_characters() {
  std::vector<fs::path> out;
  const fs::path dir = shared_assets_dir() / "characters/visitors";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".glb") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

cv::Mat background_plate(const std::string& name) {
  if (name == "plain") return {};
  fs::path file;
  if (name == "dubrovnik") file = project_dir() / "assets/backdrops/dubrovnik.jpg";
  else if (name == "photo") file = "/usr/share/doc/opencv-doc/examples/data/building.jpg";
  else throw std::runtime_error("unknown background '" + name + "' (plain, dubrovnik, photo)");
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("cannot read the background " + file.string());
  return m;
}

LabelledImage render_labelled_face(render::VisitorRenderer& renderer, const RenderCondition& c, const cv::Mat& plate,
                                   double head_yaw, double head_pitch, bool* in_view) {
  render::VisitorScene scene;
  scene.size = c.size;
  scene.lighting = static_cast<float>(c.lighting);
  scene.background = plate;
  // The camera at the origin looks level along -z; its vertical field of view matches the horizontal
  // one perception assumes.
  const double aspect = static_cast<double>(c.size.height) / c.size.width;
  scene.camera.fov_y_deg = static_cast<float>(2 * std::atan(std::tan(c.horizontal_fov / 2 * kRad) * aspect) / kRad);
  scene.camera.position = {0.0f, kCameraHeight, 0.0f};
  scene.camera.target = {0.0f, kCameraHeight, -1.0f};
  const double x = c.distance * std::tan(c.bearing * kRad);
  render::VisitorPlacement v;
  v.character = c.character;
  v.position = {static_cast<float>(x), 0.0f, static_cast<float>(-c.distance)};
  // Body towards the camera (0 faces +z): the head's turn is then the turn from the camera ray.
  v.body_yaw_deg = static_cast<float>(std::atan2(-x, c.distance) / kRad);
  v.head_yaw_deg = static_cast<float>(head_yaw);
  v.head_pitch_deg = static_cast<float>(head_pitch);
  scene.visitors.push_back(v);
  const render::VisitorTruth truth = render::visitor_truth(scene).at(0);
  LabelledImage li;
  li.image = renderer.render(scene);
  li.yaw = truth.yaw_to_camera_deg;
  li.pitch = truth.pitch_to_camera_deg;
  char cond[200];
  std::snprintf(cond, sizeof cond, "char=%s;bg=%s;d=%.1f;light=%.1f;bearing=%+.0f", c.character.stem().string().c_str(),
                c.background.c_str(), c.distance, c.lighting, c.bearing);
  li.condition = cond;
  if (in_view)
    *in_view = truth.in_front && truth.eyes_pixel.x >= 0 && truth.eyes_pixel.y >= 0 && truth.eyes_pixel.x < c.size.width &&
               truth.eyes_pixel.y < c.size.height;
  return li;
}

}  // namespace dubravka::perception::test
