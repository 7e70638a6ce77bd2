#pragma once
// `dubravka play`, step 1: a BML file realized ahead of time on a virtual clock (as `bml realize` does:
// exact speech timing, the speech player's lips in the motion engine's face layer) into what playback
// needs: one character pose per frame, the speech audio on the same time base, and when each behaviour ran.
// Playing it back is then only a matter of a time cursor, so pause, stop and replay are exact.
#include <stdexcept>
#include <string>
#include <vector>

#include "dubravka/core/pose.hpp"
#include "dubravka/realizer/speech/audio.hpp"

namespace dubravka::app {

struct PlayOptions {
  double fps = 25;
  std::string rig = "dubravka";  // rig profile: a name in assets/rigs or a path
  std::string voice = "en+f3";
  double tail = 1.0;  // seconds after the last event, so decays settle
};

// One behaviour as it ran: from the first frame it was active to the last (global seconds).
struct BehaviourSpan {
  std::string block, id, type;
  double start = 0, end = 0;
};

struct Realization {
  std::string source;                    // the BML file
  std::string character_file;            // the rig's glTF file
  double fps = 25;
  std::vector<CharacterPose> poses;      // frame i shows time i / fps
  std::vector<BehaviourSpan> spans;      // in order of first appearance
  realizer::speech::AudioBuffer audio;   // from global time 0 (empty samples: nothing was said)
  std::vector<std::string> warnings;     // realizer warnings and speech problems, for the user
  std::size_t feedback_count = 0;
  double duration() const { return poses.empty() ? 0.0 : double(poses.size() - 1) / fps; }
};

class PlayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws PlayError naming the file and the reason: unreadable, not well-formed, no BML block, no rig.
Realization realize_for_playback(const std::string& bml_file, const PlayOptions& options);

}  // namespace dubravka::app
