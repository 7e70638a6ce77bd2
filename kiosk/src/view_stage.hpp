#pragma once
// What the video and the window views share: the size option, the character in the kiosk scene, and the
// subscription to the pose stream.
#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/render/camera.hpp"
#include "dubravka/render/model.hpp"
#include "dubravka/render/renderer.hpp"

namespace dubravka::kiosk {

// "640x360" -> {640, 360}; std::invalid_argument naming the text otherwise.
cv::Size parse_size(const std::string& text);

// The character in the kiosk scene (backdrop, lighting), framed on the first pose it is shown; the camera
// then follows her root over the floor.
class Stage {
 public:
  // Throws render::LoadError or std::runtime_error naming the file (rig profile, glTF).
  Stage(render::Renderer& renderer, const ViewOptions& options, float aspect);
  void show(const CharacterPose& pose);

 private:
  render::Renderer& renderer_;
  float aspect_;
  render::Framing framing_;
  std::shared_ptr<const render::Model> model_;
  int id_ = 0;
  bool framed_ = false;
  render::Camera base_;  // framed on the first pose
  glm::vec3 base_root_{0.0f}, shift_{0.0f};
};

// realizer.pose messages, delivered inline (the handler should only copy under a lock).
Subscription subscribe_poses(Bus& bus, std::function<void(const Message&, const CharacterPose&)> handler);

}  // namespace dubravka::kiosk
