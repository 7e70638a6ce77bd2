// `dubravka render` (issue 6): draws a glTF character offscreen (EGL, no X server) or in a window.
//   dubravka render GLB [--poses FILE.jsonl] --out OUT.mp4|DIR|FRAME.png|PATTERN%05d.png [--framing full|upper|face]
//   dubravka render GLB --window [--fullscreen] [--poses FILE.jsonl] [--loop]
//   dubravka render visitor GLB --yaw DEG --pitch DEG --out FILE.png [--camera X,Y,Z --look-at X,Y,Z ...]
//   dubravka render info GLB
// Poses are JSON lines of dubravka::CharacterPose (core/pose.hpp), or bus messages carrying one as payload.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/render/context.hpp"
#include "dubravka/render/frame_writer.hpp"
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/quality.hpp"
#include "dubravka/render/rig.hpp"
#include "dubravka/render/scene.hpp"
#include "dubravka/render/visitor.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::render;

struct RenderArgs {
  std::string glb;
  std::string poses;
  std::string out;
  std::string size = "1280x720";
  std::string framing = "full";
  std::string backdrop;  // image path, "none" for the procedural sky; default the project's
  std::string character;
  std::string audio;
  double fps = 25;
  bool resample = false;
  bool window = false;
  bool fullscreen = false;
  bool no_vsync = false;
  bool loop = false;
  int frames = -1;  // window: stop after this many frames
  int msaa = 0;
  float render_scale = 1.0f;
  std::string quality = "auto";
  float lighting = 1.0f;
};

struct VisitorArgs {
  std::string glb;
  std::string out;
  std::string size = "640x480";
  std::string camera = "0,1.6,2.5";
  std::string look_at = "0,1.6,0";
  std::string background;
  float fov = 45;
  float yaw = 0, pitch = 0, body_yaw = 0;
  float lighting = 1.0f;
  bool floor = false;
};

bool parse_size(const std::string& s, cv::Size& out) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192) return false;
  out = {w, h};
  return true;
}

bool parse_vec3(const std::string& s, glm::vec3& out) {
  std::istringstream in(s);
  char c1 = 0, c2 = 0;
  if (!(in >> out.x >> c1 >> out.y >> c2 >> out.z) || c1 != ',' || c2 != ',') return false;
  return std::isfinite(out.x + out.y + out.z);
}

// Reads poses; every bad line is reported with its number and skipped.
std::vector<CharacterPose> read_poses(const std::string& path, const std::string& character, int& bad) {
  std::vector<CharacterPose> poses;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  int number = 0;
  bad = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      nlohmann::json j = nlohmann::json::parse(line);
      if (j.contains("payload") && j.contains("type")) {
        if (j.at("type") != CharacterPose::kType) continue;
        j = j.at("payload");
      }
      CharacterPose p = j.get<CharacterPose>();
      if (!character.empty() && p.character != character) continue;
      poses.push_back(std::move(p));
    } catch (const std::exception& e) {
      spdlog::warn("{}:{}: not a pose: {}", path, number, e.what());
      ++bad;
    }
  }
  return poses;
}

// The pose in force at time t (the last one not after t).
const CharacterPose& pose_at(const std::vector<CharacterPose>& poses, double t) {
  auto it = std::upper_bound(poses.begin(), poses.end(), t, [](double v, const CharacterPose& p) { return v < p.time; });
  return it == poses.begin() ? poses.front() : *(it - 1);
}

Backdrop choose_backdrop(const std::string& arg) {
  if (arg == "none") return Backdrop{};
  if (arg.empty()) return kiosk_backdrop();
  Backdrop b = kiosk_backdrop();
  b.image = cv::imread(arg, cv::IMREAD_COLOR);
  if (b.image.empty()) throw std::runtime_error("cannot read the backdrop image " + arg);
  return b;
}

int run_render(const RenderArgs& a) {
  cv::Size size;
  if (!parse_size(a.size, size)) {
    std::cerr << "dubravka render: bad --size " << a.size << " (WIDTHxHEIGHT)\n";
    return 2;
  }
  auto framing = parse_framing(a.framing);
  if (!framing) {
    std::cerr << "dubravka render: bad --framing " << a.framing << " (full, upper or face)\n";
    return 2;
  }
  if (!a.window && a.out.empty()) {
    std::cerr << "dubravka render: give --out (mp4, PNG folder, image or pattern) or --window\n";
    return 2;
  }
  std::shared_ptr<const Model> model;
  auto t0 = std::chrono::steady_clock::now();
  try {
    model = std::make_shared<const Model>(load_model(a.glb));
  } catch (const LoadError& e) {
    std::cerr << "dubravka render: " << e.what() << "\n";
    return 1;
  }
  double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : model->warnings) spdlog::warn("{}: {}", a.glb, w);
  spdlog::info("loaded {} in {:.0f} ms: {} vertices, {} triangles", a.glb, load_ms, model->vertex_count(), model->triangle_count());

  std::vector<CharacterPose> poses;
  if (!a.poses.empty()) {
    int bad = 0;
    try {
      poses = read_poses(a.poses, a.character, bad);
    } catch (const std::exception& e) {
      std::cerr << "dubravka render: " << e.what() << "\n";
      return 1;
    }
    if (poses.empty()) {
      std::cerr << "dubravka render: no poses in " << a.poses << (bad ? " (every line was bad)" : "") << "\n";
      return 1;
    }
  } else {
    poses.push_back(relaxed_pose(*model, std::filesystem::path(a.glb).stem().string()));
  }
  std::stable_sort(poses.begin(), poses.end(), [](const auto& x, const auto& y) { return x.time < y.time; });
  double fps = std::clamp(a.fps, 1.0, 240.0);
  // Frame i shows: pose i (default), or the pose in force at first + i / fps (--resample).
  std::size_t frame_count = poses.size();
  if (a.resample) frame_count = std::size_t(std::floor((poses.back().time - poses.front().time) * fps)) + 1;
  auto frame_pose = [&](std::size_t i) -> const CharacterPose& {
    return a.resample ? pose_at(poses, poses.front().time + double(i) / fps) : poses[i];
  };
  Lighting lighting;
  lighting.level = a.lighting;
  RendererOptions ropts;
  ropts.msaa_samples = a.msaa;
  ropts.render_scale = a.render_scale;

  try {
    Backdrop backdrop = choose_backdrop(a.backdrop);
    float aspect = float(size.width) / float(size.height);
    // The camera frames the first pose and stays put (a kiosk camera does not follow every sway).
    Camera camera = frame_character(*model, poses.front(), *framing, aspect);
    if (a.window) {
      WindowOptions wo;
      wo.width = size.width;
      wo.height = size.height;
      wo.fullscreen = a.fullscreen;
      wo.vsync = !a.no_vsync;
      wo.title = "Dubravka - " + std::filesystem::path(a.glb).filename().string();
      Window window(wo);
      window.on_key([&window](int key, int action) {
        if (action == 1 && (key == 256 /* Esc */ || key == 81 /* Q */)) window.request_close();
      });
      const Quality quality = window_quality(a.quality);
      std::cout << "drawing at " << quality_name(quality) << " quality on " << current_renderer_name() << "\n";
      Renderer renderer(with_quality(ropts, quality));
      int id = renderer.add_character(model);
      renderer.set_backdrop(backdrop);
      renderer.set_lighting(lighting);
      camera = frame_character(*model, poses.front(), *framing, float(window.framebuffer_width()) / float(std::max(1, window.framebuffer_height())));
      renderer.set_camera(camera);
      auto start = std::chrono::steady_clock::now();
      int drawn = 0;
      while (!window.should_close() && (a.frames < 0 || drawn < a.frames)) {
        double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::size_t i = std::size_t(t * fps);
        if (i >= frame_count) {
          if (a.loop) {
            start = std::chrono::steady_clock::now();
            i = 0;
          } else {
            i = frame_count - 1;
          }
        }
        renderer.set_pose(id, frame_pose(i));
        renderer.render(0, window.framebuffer_width(), window.framebuffer_height());
        window.swap_buffers();
        window.poll_events();
        ++drawn;
      }
      double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      spdlog::info("drew {} frames in the window", drawn);
      (void)seconds;
      return 0;
    }
    OffscreenRenderer off(size, ropts, offline_quality(a.quality));
    Renderer& renderer = off.renderer();
    int id = renderer.add_character(model);
    renderer.set_backdrop(backdrop);
    renderer.set_lighting(lighting);
    renderer.set_camera(camera);
    FrameWriter writer(a.out, fps, size);
    if (!writer.is_video() && frame_count > 1 && std::filesystem::path(a.out).extension() == ".png" &&
        a.out.find('%') == std::string::npos) {
      std::cerr << "dubravka render: " << frame_count << " frames do not fit the single image " << a.out
                << " (use a folder, a pattern such as frame%05d.png, or an mp4)\n";
      return 2;
    }
    double cpu_ms = 0;
    auto render_start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < frame_count; ++i) {
      renderer.set_pose(id, frame_pose(i));
      writer.write(off.render());
      cpu_ms += renderer.last_stats().cpu_ms;
    }
    writer.close();
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
    std::cout << "wrote " << writer.frames() << " frame" << (writer.frames() == 1 ? "" : "s") << " to " << writer.describe()
              << " (" << off.context().renderer_name() << ", " << std::fixed << std::setprecision(1)
              << (seconds > 0 ? double(frame_count) / seconds : 0.0) << " frames/s with readback)\n";
    if (!a.audio.empty()) {
      // OpenCV writes no audio track: the speech goes alongside the video, same name, its own extension.
      std::filesystem::path dest = std::filesystem::path(a.out).replace_extension(std::filesystem::path(a.audio).extension());
      std::filesystem::copy_file(a.audio, dest, std::filesystem::copy_options::overwrite_existing);
      std::cout << "audio alongside: " << dest.string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "dubravka render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

int run_visitor(const VisitorArgs& a) {
  cv::Size size;
  glm::vec3 cam, target;
  if (!parse_size(a.size, size)) {
    std::cerr << "dubravka render visitor: bad --size " << a.size << "\n";
    return 2;
  }
  if (!parse_vec3(a.camera, cam) || !parse_vec3(a.look_at, target)) {
    std::cerr << "dubravka render visitor: --camera and --look-at take X,Y,Z in metres\n";
    return 2;
  }
  try {
    VisitorScene scene;
    scene.size = size;
    scene.camera.position = cam;
    scene.camera.target = target;
    scene.camera.fov_y_deg = a.fov;
    scene.lighting = a.lighting;
    scene.floor = a.floor;
    if (!a.background.empty()) {
      scene.background = cv::imread(a.background, cv::IMREAD_COLOR);
      if (scene.background.empty()) throw std::runtime_error("cannot read the background " + a.background);
    }
    scene.visitors.push_back({a.glb, glm::vec3(0.0f), a.body_yaw, a.yaw, a.pitch});
    cv::Mat img = render_visitors(scene);
    if (!cv::imwrite(a.out, img)) throw std::runtime_error("cannot write " + a.out);
    std::cout << "wrote " << a.out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "dubravka render visitor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

int run_info(const std::string& glb) {
  try {
    auto t0 = std::chrono::steady_clock::now();
    Model m = load_model(glb);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << glb << ": loaded in " << std::fixed << std::setprecision(0) << ms << " ms\n"
              << "  " << m.nodes.size() << " nodes, " << m.meshes.size() << " meshes, " << m.skins.size() << " skins, "
              << m.materials.size() << " materials, " << m.images.size() << " images\n"
              << "  " << m.vertex_count() << " vertices, " << m.triangle_count() << " triangles\n"
              << std::setprecision(2) << "  rest bounds (" << m.rest_min.x << ", " << m.rest_min.y << ", " << m.rest_min.z
              << ") .. (" << m.rest_max.x << ", " << m.rest_max.y << ", " << m.rest_max.z << ") m\n";
    std::cout << "  joints:";
    std::vector<char> is_joint(m.nodes.size(), 0);
    for (const auto& s : m.skins)
      for (int j : s.joints) is_joint[j] = 1;
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (is_joint[i]) std::cout << " " << m.nodes[i].name;
    std::cout << "\n  morph targets:";
    std::vector<std::string> names;
    for (const auto& [name, where] : m.morph_index) names.push_back(name);
    std::sort(names.begin(), names.end());
    for (const auto& n : names) std::cout << " " << n;
    std::cout << "\n";
    for (const auto& w : m.warnings) std::cout << "  warning: " << w << "\n";
  } catch (const LoadError& e) {
    std::cerr << "dubravka render info: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_render_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand(
      "render", "Render a glTF character offscreen (PNG frames or mp4) or in a window, with poses from JSON lines");
  cmd->fallthrough();
  auto a = std::make_shared<RenderArgs>();
  cmd->add_option("glb", a->glb, "Character file (.glb or .gltf)");
  cmd->add_option("--poses", a->poses, "JSON lines of realizer.pose values (dubravka::CharacterPose); default a standing pose");
  cmd->add_option("--character", a->character, "Only the poses of this character id");
  cmd->add_option("--out", a->out, "OUT.mp4, a folder of PNGs, one FRAME.png, or a pattern like frames/f%05d.png");
  cmd->add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--framing", a->framing, "Camera preset: full, upper or face")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Frames per second of the video (and of --resample)")->capture_default_str();
  cmd->add_flag("--resample", a->resample, "Sample the poses at --fps by their time stamps instead of one frame per line");
  cmd->add_option("--backdrop", a->backdrop, "Backdrop image, or 'none' for the procedural sky (default: the project's Dubrovnik)");
  cmd->add_option("--lighting", a->lighting, "Light level (1 normal)")->capture_default_str();
  cmd->add_option("--quality", a->quality, "Drawing quality: auto (fast on a software rasteriser such as llvmpipe, full on a GPU), full, or fast (scene at half size, coarser detail, no shadow map); offscreen, auto means full")->check(CLI::IsMember({"auto", "full", "fast"}))->capture_default_str();
  cmd->add_option("--render-scale", a->render_scale, "Draw the scene at this fraction of the output size and scale it up (0.5: a quarter of the pixels; for software rendering such as llvmpipe)")->check(CLI::Range(0.1, 1.0))->capture_default_str();
  cmd->add_option("--msaa", a->msaa, "Multisample anti-aliasing samples (0: FXAA over the characters instead; 4 is smoother and much slower on llvmpipe)")->capture_default_str();
  cmd->add_option("--audio", a->audio, "Speech audio to put alongside the video (same name)");
  cmd->add_flag("--window", a->window, "Show in a window instead (Esc or Q closes)");
  cmd->add_flag("--fullscreen", a->fullscreen, "Window: fullscreen on the primary monitor (the kiosk)");
  cmd->add_flag("--no-vsync", a->no_vsync, "Window: do not wait for the display's refresh");
  cmd->add_flag("--loop", a->loop, "Window: play the poses over and over");
  cmd->add_option("--frames", a->frames, "Window: close after this many frames");

  CLI::App* visitor = cmd->add_subcommand("visitor", "Render a visitor character from a camera with a given head yaw and pitch (ground truth)");
  auto v = std::make_shared<VisitorArgs>();
  visitor->add_option("glb", v->glb, "Visitor character (.glb)")->required();
  visitor->add_option("--out", v->out, "Output image (PNG)")->required();
  visitor->add_option("--yaw", v->yaw, "Head yaw in degrees, + towards the visitor's left")->capture_default_str();
  visitor->add_option("--pitch", v->pitch, "Head pitch in degrees, + up")->capture_default_str();
  visitor->add_option("--body-yaw", v->body_yaw, "Body yaw in degrees (0 faces +z, towards the default camera)")->capture_default_str();
  visitor->add_option("--camera", v->camera, "Camera position X,Y,Z (metres)")->capture_default_str();
  visitor->add_option("--look-at", v->look_at, "Point the camera looks at X,Y,Z")->capture_default_str();
  visitor->add_option("--fov", v->fov, "Vertical field of view, degrees")->capture_default_str();
  visitor->add_option("--size", v->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  visitor->add_option("--lighting", v->lighting, "Light level (1 normal)")->capture_default_str();
  visitor->add_option("--background", v->background, "Background plate image (stretched to the frame)");
  visitor->add_flag("--floor", v->floor, "Draw the paved floor with shadows");
  visitor->callback([v, &exit_code] { exit_code = run_visitor(*v); });

  CLI::App* info = cmd->add_subcommand("info", "Load a character and list its nodes, joints and morph targets");
  auto info_glb = std::make_shared<std::string>();
  info->add_option("glb", *info_glb, "Character file")->required();
  info->callback([info_glb, &exit_code] { exit_code = run_info(*info_glb); });

  cmd->callback([cmd, a, &exit_code] {
    if (cmd->get_subcommands().size() > 0) return;  // visitor / info ran
    if (a->glb.empty()) {
      std::cerr << "dubravka render: give a character file (see --help)\n";
      exit_code = 2;
      return;
    }
    exit_code = run_render(*a);
  });
}

}  // namespace dubravka::app
