// Writes a test clip of rendered visitors (issue 7): two visitor characters walk in from the sides,
// stand in the left and right user areas looking at the kiosk, turn to each other, look back, and
// leave; the ground truth (when each visitor's head crosses into and out of its area, when they turn)
// goes into truth.json beside the clip.
//   perception_clip OUT_DIR [--fps F] [--size WxH]
// The bundled clip is tests/data/rendered_visitors/ (made with the defaults).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "dubravka/core/paths.hpp"
#include "dubravka/render/visitor.hpp"

using namespace dubravka;
namespace fs = std::filesystem;

namespace {

constexpr double kSeconds = 15;
constexpr double kDistance = 1.8;  // metres in front of the camera
constexpr float kWalkSpeed = 1.1f;  // m/s

// One visitor's script, in seconds.
struct Script {
  fs::path character;
  double side;            // -1 comes from and leaves to the image's left, +1 the right
  double stand_x;         // where they stand, metres (camera x)
  double enter, leave;    // starts walking in; starts walking out
  double turn_from, turn_to;  // head turned to the other visitor
};

double walk_time(const Script& s) { return (std::abs(s.side * 2.3 - s.stand_x)) / kWalkSpeed; }

// Where the visitor is and how they are turned at time t (false: not in the scene).
bool place(const Script& s, double t, render::VisitorPlacement& v) {
  const double start_x = s.side * 2.3;  // outside the 60-degree view at this distance
  const double w = walk_time(s);
  if (t < s.enter || t > s.leave + w) return false;
  double x = s.stand_x;
  float body = 0;  // facing the camera (+z)
  const float walking_in = static_cast<float>(s.side > 0 ? -90 : 90), walking_out = -walking_in;
  if (t < s.enter + w) {
    x = start_x + (s.stand_x - start_x) * (t - s.enter) / w;
    body = walking_in;
  } else if (t > s.leave) {
    x = s.stand_x + (start_x - s.stand_x) * (t - s.leave) / w;
    body = walking_out;
  }
  v.character = s.character;
  v.position = {static_cast<float>(x), 0.0f, static_cast<float>(-kDistance)};
  v.body_yaw_deg = body;
  // Standing: the body faces the camera; the head looks at the camera, or at the other visitor (who
  // stands towards the image's other side: + yaw turns to the visitor's left, the image's right).
  const bool turned = body == 0 && t >= s.turn_from && t < s.turn_to;
  v.head_yaw_deg = turned ? static_cast<float>(-s.side * 60) : 0.0f;
  v.head_pitch_deg = 0;
  return true;
}

render::VisitorScene scene_at(const std::vector<Script>& scripts, double t, cv::Size size, const cv::Mat& plate) {
  render::VisitorScene scene;
  scene.size = size;
  scene.background = plate;
  scene.camera.position = {0.0f, 1.6f, 0.0f};
  scene.camera.target = {0.0f, 1.6f, -1.0f};
  scene.camera.fov_y_deg = static_cast<float>(2 * std::atan(std::tan(30 * std::numbers::pi / 180) * size.height / size.width) *
                                              180 / std::numbers::pi);
  for (const auto& s : scripts) {
    render::VisitorPlacement v;
    if (place(s, t, v)) scene.visitors.push_back(v);
  }
  return scene;
}

// When the visitor's head is inside [x0, x1) of the image: the first and last such moment.
std::pair<double, double> crossing(const Script& s, cv::Size size, int x0, int x1) {
  double in = -1, out = -1;
  bool inside = false;
  for (double t = 0; t <= kSeconds; t += 0.002) {
    render::VisitorScene scene = scene_at({s}, t, size, {});
    bool now = false;
    if (!scene.visitors.empty()) {
      const auto truth = render::visitor_truth(scene).at(0);
      now = truth.in_front && truth.head_pixel.x >= x0 && truth.head_pixel.x < x1;
    }
    if (now && !inside) in = t;
    if (!now && inside) out = t;
    inside = now;
  }
  return {in, out};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: perception_clip OUT_DIR [--fps F] [--size WxH]\n";
    return 2;
  }
  const fs::path out = argv[1];
  double fps = 10;
  cv::Size size(640, 480);
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--fps") fps = std::atof(argv[i + 1]);
    else if (a == "--size" && std::sscanf(argv[i + 1], "%dx%d", &size.width, &size.height) == 2) {
    } else {
      std::cerr << "perception_clip: unknown option " << a << "\n";
      return 2;
    }
  }
  if (fps <= 0 || size.width < 64 || size.height < 48) {
    std::cerr << "perception_clip: bad --fps or --size\n";
    return 2;
  }
  const fs::path dir = shared_assets_dir() / "characters/visitors";
  const std::vector<Script> scripts = {
      {dir / "White_M_1_Casual.glb", -1, -0.55, 0.5, 11.0, 6.0, 8.0},
      {dir / "Asian_F_1_Casual.glb", +1, 0.55, 2.5, 12.0, 6.5, 8.5},
  };
  for (const auto& s : scripts)
    if (!fs::exists(s.character)) {
      std::cerr << "perception_clip: no character " << s.character << "\n";
      return 2;
    }
  const fs::path backdrop = project_dir() / "assets/backdrops/dubrovnik.jpg";
  const cv::Mat plate = cv::imread(backdrop.string(), cv::IMREAD_COLOR);
  if (plate.empty()) {
    std::cerr << "perception_clip: cannot read " << backdrop << "\n";
    return 2;
  }
  fs::create_directories(out);
  const fs::path video = out / "clip.mp4";
  cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, size);
  if (!writer.isOpened()) {
    std::cerr << "perception_clip: cannot write " << video << "\n";
    return 2;
  }
  render::VisitorRenderer renderer;
  const int frames = static_cast<int>(std::lround(kSeconds * fps));
  for (int i = 0; i < frames; ++i) writer.write(renderer.render(scene_at(scripts, i / fps, size, plate)));
  writer.release();

  nlohmann::json truth;
  truth["video"] = "clip.mp4";
  truth["fps"] = fps;
  truth["seconds"] = kSeconds;
  truth["areas"] = "halves";
  const char* areas[] = {"left", "right"};
  for (std::size_t k = 0; k < scripts.size(); ++k) {
    const int x0 = k == 0 ? 0 : size.width / 2, x1 = k == 0 ? size.width / 2 : size.width;
    const auto [in, gone] = crossing(scripts[k], size, x0, x1);
    truth["visitors"].push_back({{"area", areas[k]},
                                 {"character", scripts[k].character.filename().string()},
                                 {"arrival", std::round(in * 100) / 100},
                                 {"departure", std::round(gone * 100) / 100},
                                 {"turned_to_other", {scripts[k].turn_from, scripts[k].turn_to}}});
  }
  std::ofstream(out / "truth.json") << truth.dump(2) << "\n";
  std::printf("wrote %s (%d frames, %.0f fps, %dx%d, %ju bytes) and truth.json\n", video.string().c_str(), frames, fps, size.width,
              size.height, static_cast<std::uintmax_t>(fs::file_size(video)));
  return 0;
}
