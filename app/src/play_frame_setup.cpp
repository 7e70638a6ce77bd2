#include "play_frame_setup.hpp"

#include <sstream>
#include <stdexcept>

#include "dubravka/render/scene.hpp"

namespace dubravka::app {

PlayScene prepare_scene(const Realization& r, const PlaybackArgs& a) {
  PlayScene s;
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(a.size);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w < 64 || h < 64 || w > 8192 || h > 8192)
    throw std::runtime_error("bad --size " + a.size + " (WIDTHxHEIGHT, 64 to 8192)");
  s.size = {w, h};
  auto framing = render::parse_framing(a.framing);
  if (!framing) throw std::runtime_error("bad --framing " + a.framing + " (full, upper or face)");
  s.framing = *framing;
  if (r.poses.empty()) throw std::runtime_error(r.source + ": nothing to play (no frames)");
  const std::string file = a.character.empty() ? r.character_file : a.character;
  s.model = std::make_shared<const render::Model>(render::load_model(file));  // LoadError names the file
  return s;
}

int stage(render::Renderer& renderer, const PlayScene& scene, const Realization& r, float aspect) {
  int id = renderer.add_character(scene.model);
  renderer.set_backdrop(render::kiosk_backdrop());
  renderer.set_lighting(render::Lighting{});
  // A kiosk camera frames the first pose and stays put.
  renderer.set_camera(render::frame_character(*scene.model, r.poses.front(), scene.framing, aspect));
  renderer.set_pose(id, r.poses.front());
  return id;
}

}  // namespace dubravka::app
