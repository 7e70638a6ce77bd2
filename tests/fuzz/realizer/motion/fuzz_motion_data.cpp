// Rig profiles and gesture lexicons come from files: whatever the bytes, parsing either succeeds or throws
// RigError; it never crashes. A parsed rig also maps a pose.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dubravka/core/paths.hpp"
#include "dubravka/realizer/motion/gesture.hpp"
#include "dubravka/realizer/motion/rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dubravka::realizer::motion;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::filesystem::path glb = dubravka::shared_assets_dir() / "characters" / "dubravka" / "dubravka.glb";
  try {
    Rig rig = Rig::from_profile_text(text, dubravka::project_dir() / "assets" / "rigs", "fuzz.json", glb);
    StandardPose pose;
    pose[Joint::Head] = rot_y(20);
    pose.channels[au_channel(12)] = 0.5f;
    dubravka::CharacterPose out;
    rig.to_character_pose(pose, 0, out);
  } catch (const RigError&) {
  }
  try {
    GestureLexicon lexicon = GestureLexicon::parse(text, "fuzz.json");
    (void)lexicon.find("beat");
  } catch (const RigError&) {
  }
  return 0;
}
