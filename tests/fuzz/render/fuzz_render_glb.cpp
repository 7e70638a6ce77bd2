// Arbitrary bytes through the glb loader: a LoadError is fine, anything else (crash, sanitizer report,
// another exception) is a bug. The loaded model must be consistent enough to evaluate a pose on.
#include <cstdint>
#include <span>

#include "dubravka/render/model.hpp"
#include "dubravka/render/rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dubravka::render;
  try {
    Model m = load_model_from_memory(std::span<const std::uint8_t>(data, size), "fuzz.glb");
    dubravka::CharacterPose pose;
    for (const auto& [name, where] : m.morph_index) set_morph(pose, name, 0.5f);
    std::vector<glm::mat4> world;
    world_transforms(m, pose, world);
    std::vector<std::vector<float>> weights;
    morph_weights(m, pose, weights);
  } catch (const LoadError&) {
  }
  return 0;
}
