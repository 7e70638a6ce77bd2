#pragma once
// What both playback back ends share: parsing the size and framing, loading the character, the scene.
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "dubravka/render/camera.hpp"
#include "dubravka/render/model.hpp"
#include "dubravka/render/renderer.hpp"
#include "play_session.hpp"

namespace dubravka::app {

struct PlayScene {
  cv::Size size;
  render::Framing framing = render::Framing::FullBody;
  std::shared_ptr<const render::Model> model;
};

// Throws std::runtime_error with a message for the user (bad --size or --framing, unloadable character).
PlayScene prepare_scene(const Realization& r, const PlaybackArgs& a);
// Adds the character, the kiosk backdrop and lighting to `renderer`, framed on the first pose; its id.
int stage(render::Renderer& renderer, const PlayScene& scene, const Realization& r, float aspect);

}  // namespace dubravka::app
