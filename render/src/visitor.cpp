#include "dubravka/render/visitor.hpp"

#include <cmath>
#include <map>
#include <mutex>

#include <glm/gtc/matrix_transform.hpp>

#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/rig.hpp"

namespace dubravka::render {

struct VisitorRenderer::Impl {
  std::unique_ptr<OffscreenRenderer> offscreen;
  std::map<std::filesystem::path, std::shared_ptr<const Model>> models;
  std::map<std::filesystem::path, std::vector<int>> instances;  // character -> renderer ids (one per use)
  cv::Mat plain_background;
  cv::Size plain_size;

  std::shared_ptr<const Model> model(const std::filesystem::path& path) {
    auto it = models.find(path);
    if (it != models.end()) return it->second;
    auto m = std::make_shared<const Model>(load_model(path));
    models.emplace(path, m);
    return m;
  }

  // A neutral room: light grey wall over a darker floor, soft vertical gradient.
  const cv::Mat& plain(cv::Size size) {
    if (plain_size == size && !plain_background.empty()) return plain_background;
    plain_background.create(size, CV_8UC3);
    for (int y = 0; y < size.height; ++y) {
      float t = float(y) / float(std::max(size.height - 1, 1));
      cv::Vec3b c = t < 0.62f ? cv::Vec3b(uchar(170 - 25 * t), uchar(172 - 25 * t), uchar(168 - 20 * t))
                              : cv::Vec3b(uchar(110 - 30 * (t - 0.62f)), uchar(112 - 30 * (t - 0.62f)), uchar(118 - 30 * (t - 0.62f)));
      plain_background.row(y).setTo(c);
    }
    plain_size = size;
    return plain_background;
  }

  cv::Mat render(const VisitorScene& scene) {
    if (scene.size.width <= 0 || scene.size.height <= 0) throw std::invalid_argument("render_visitors: bad image size");
    if (!offscreen) {
      RendererOptions opts;
      opts.shadow_map_size = 1024;
      offscreen = std::make_unique<OffscreenRenderer>(scene.size, opts);
    }
    offscreen->resize(scene.size);
    offscreen->context().make_current();
    Renderer& r = offscreen->renderer();
    // Hide everything, then pose one instance per placement (instances are made on first need and reused).
    std::map<std::filesystem::path, std::size_t> used;
    for (auto& [path, ids] : instances)
      for (int id : ids) r.set_visible(id, false);
    for (const auto& v : scene.visitors) {
      auto m = model(v.character);
      auto& ids = instances[v.character];
      std::size_t k = used[v.character]++;
      if (k >= ids.size()) ids.push_back(r.add_character(m));
      int id = ids[k];
      CharacterPose pose = relaxed_pose(*m, v.character.stem().string());
      turn_head(*m, pose, v.head_yaw_deg, v.head_pitch_deg);
      pose.root_position = Vec3{v.position.x, v.position.y, v.position.z};
      pose.root_rotation = from_glm(axis_angle({0, 1, 0}, v.body_yaw_deg));
      r.set_pose(id, pose);
      r.set_visible(id, true);
    }
    Camera cam;
    cam.position = scene.camera.position;
    cam.target = scene.camera.target;
    cam.fov_y_deg = scene.camera.fov_y_deg;
    cam.near_clip = 0.05f;
    cam.far_clip = 100.0f;
    r.set_camera(cam);
    Lighting light;
    light.level = scene.lighting;
    // Indoor light from above the camera, symmetric about its view (a head turned left and one turned right
    // are lit alike).
    glm::vec3 forward = glm::normalize(scene.camera.target - scene.camera.position);
    glm::vec3 key = -forward * 0.8f + glm::vec3(0, 1.1f, 0);
    light.key_direction = glm::length(key) > 1e-3f ? glm::normalize(key) : glm::vec3(0, 1, 0);
    r.set_lighting(light);
    Backdrop b;
    b.mode = BackdropMode::Screen;
    b.image = scene.background.empty() ? plain(scene.size) : scene.background;
    r.set_backdrop(b);
    SceneOptions s;
    s.ground = scene.floor;
    s.ground_radius = 6.0f;
    r.set_scene(s);
    cv::Mat out = offscreen->render();
    offscreen->context().release_current();
    return out;
  }
};

std::vector<VisitorTruth> visitor_truth(const VisitorScene& scene) {
  static std::mutex mutex;
  static std::map<std::filesystem::path, std::shared_ptr<const Model>> cache;
  std::vector<VisitorTruth> out;
  Camera cam;
  cam.position = scene.camera.position;
  cam.target = scene.camera.target;
  cam.fov_y_deg = scene.camera.fov_y_deg;
  glm::mat4 vp = cam.projection(float(scene.size.width) / float(std::max(scene.size.height, 1))) * cam.view();
  auto project = [&](const glm::vec3& p, bool& front) {
    glm::vec4 c = vp * glm::vec4(p, 1.0f);
    front = c.w > 1e-4f;
    float w = front ? c.w : 1e-4f;
    return cv::Point2f((c.x / w * 0.5f + 0.5f) * float(scene.size.width), (0.5f - c.y / w * 0.5f) * float(scene.size.height));
  };
  for (const auto& v : scene.visitors) {
    std::shared_ptr<const Model> m;
    {
      std::lock_guard lock(mutex);
      auto it = cache.find(v.character);
      if (it == cache.end()) it = cache.emplace(v.character, std::make_shared<const Model>(load_model(v.character, {false}))).first;
      m = it->second;
    }
    CharacterPose pose = relaxed_pose(*m);
    turn_head(*m, pose, v.head_yaw_deg, v.head_pitch_deg);
    pose.root_position = Vec3{v.position.x, v.position.y, v.position.z};
    pose.root_rotation = from_glm(axis_angle({0, 1, 0}, v.body_yaw_deg));
    std::vector<glm::mat4> world;
    world_transforms(*m, pose, world);
    VisitorTruth t;
    int head = m->find_node("Head"), le = m->find_node("LeftEye"), re = m->find_node("RightEye");
    glm::vec3 head_pos = head >= 0 ? glm::vec3(world[head][3]) : v.position + glm::vec3(0, 1.6f, 0);
    glm::vec3 eyes = (le >= 0 && re >= 0) ? 0.5f * (glm::vec3(world[le][3]) + glm::vec3(world[re][3])) : head_pos;
    bool f1 = false, f2 = false;
    t.head_pixel = project(head_pos, f1);
    t.eyes_pixel = project(eyes, f2);
    t.in_front = f1 && f2;
    // The head's facing: +z turned by the body yaw, then the head's yaw and pitch.
    glm::vec3 face = axis_angle({0, 1, 0}, v.body_yaw_deg + v.head_yaw_deg) * (axis_angle({-1, 0, 0}, v.head_pitch_deg) * glm::vec3(0, 0, 1));
    glm::vec3 to_cam = glm::normalize(scene.camera.position - eyes);
    float yaw_face = std::atan2(face.x, face.z), yaw_cam = std::atan2(to_cam.x, to_cam.z);
    float d = glm::degrees(yaw_face - yaw_cam);
    while (d > 180.0f) d -= 360.0f;
    while (d < -180.0f) d += 360.0f;
    t.yaw_to_camera_deg = d;
    t.pitch_to_camera_deg = glm::degrees(std::asin(glm::clamp(face.y, -1.0f, 1.0f)) - std::asin(glm::clamp(to_cam.y, -1.0f, 1.0f)));
    out.push_back(t);
  }
  return out;
}

VisitorRenderer::VisitorRenderer() : impl_(std::make_unique<Impl>()) {}
VisitorRenderer::~VisitorRenderer() {
  if (impl_->offscreen) impl_->offscreen->context().make_current();
}
cv::Mat VisitorRenderer::render(const VisitorScene& scene) { return impl_->render(scene); }

cv::Mat render_visitors(const VisitorScene& scene) {
  static std::mutex mutex;
  static VisitorRenderer renderer;
  std::lock_guard lock(mutex);
  return renderer.render(scene);
}

cv::Mat render_visitor(const std::filesystem::path& character, const CameraPose& camera, float head_yaw_deg,
                       float head_pitch_deg, cv::Size size, float lighting, const cv::Mat& background) {
  VisitorScene scene;
  scene.visitors.push_back({character, glm::vec3(0.0f), 0.0f, head_yaw_deg, head_pitch_deg});
  scene.camera = camera;
  scene.size = size;
  scene.lighting = lighting;
  scene.background = background;
  return render_visitors(scene);
}

}  // namespace dubravka::render
