#include "view_stage.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/render/rig.hpp"
#include "dubravka/render/scene.hpp"

namespace dubravka::kiosk {
namespace {

// The glTF file a rig profile names: relative to the profile's folder, else to the shared assets.
std::filesystem::path character_file(const std::string& rig) {
  const std::filesystem::path profile = realizer::motion::Rig::profile_path(rig);
  std::ifstream in(profile);
  nlohmann::json j = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
  if (j.is_discarded() || !j.is_object() || !j.contains("gltf") || !j["gltf"].is_string())
    throw std::runtime_error(profile.string() + ": cannot read the rig profile's \"gltf\" character file");
  std::filesystem::path file = j["gltf"].get<std::string>();
  if (file.is_absolute()) return file;
  if (std::filesystem::exists(profile.parent_path() / file)) return profile.parent_path() / file;
  return shared_assets_dir() / file;
}

}  // namespace

cv::Size parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w < 64 || h < 64 || w > 8192 || h > 8192)
    throw std::invalid_argument("bad view size '" + text + "' (WIDTHxHEIGHT, 64 to 8192)");
  return {w, h};
}

Stage::Stage(render::Renderer& renderer, const ViewOptions& options, float aspect)
    : renderer_(renderer), aspect_(aspect), framing_(*render::parse_framing(options.framing)) {
  model_ = std::make_shared<const render::Model>(render::load_model(character_file(options.rig).string()));
  id_ = renderer.add_character(model_);
  renderer.set_backdrop(render::kiosk_backdrop());
  renderer.set_lighting(render::Lighting{});
  const CharacterPose rest = render::relaxed_pose(*model_);
  renderer.set_pose(id_, rest);
  renderer.set_camera(render::frame_character(*model_, rest, framing_, aspect_));
}

void Stage::show(const CharacterPose& pose) {
  if (!framed_) {
    base_ = render::frame_character(*model_, pose, framing_, aspect_);
    base_root_ = {pose.root_position.x, 0.0f, pose.root_position.z};
    renderer_.set_camera(base_);
    framed_ = true;
  }
  // The camera follows her over the floor (she walks toward a visitor and back), keeping its direction:
  // the backdrop stays where it is and only a walk redraws the terrace.
  const glm::vec3 shift = glm::vec3(pose.root_position.x, 0.0f, pose.root_position.z) - base_root_;
  if (glm::length(shift - shift_) > 1e-3f) {
    shift_ = shift;
    render::Camera camera = base_;
    camera.position += shift;
    camera.target += shift;
    renderer_.set_camera(camera);
  }
  renderer_.set_pose(id_, pose);
}

Subscription subscribe_poses(Bus& bus, std::function<void(const Message&, const CharacterPose&)> handler) {
  SubscribeOptions o;
  o.name = "kiosk view";
  o.delivery = Delivery::Inline;  // a copy under a lock: never holds the publisher up
  return bus.subscribe(std::string(types::kPose), [h = std::move(handler)](const Message& m) {
    if (const auto* p = m.get<CharacterPose>()) h(m, *p);
  }, o);
}


}  // namespace dubravka::kiosk
