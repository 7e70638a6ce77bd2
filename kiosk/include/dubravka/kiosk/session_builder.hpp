#pragma once
// Builds a recorded session from a scenario file (docs/recording-format.md, "Building a session"): the
// shared visitor characters rendered walking into the user areas of one or two cameras against real
// background images, the two microphone tracks from espeak-ng voices or shared recordings with
// crosstalk, room noise and non-speech sounds, and expected.json with the situations from the ground
// truth and the agent's actions the scenario asks for. Deterministic: a scenario built twice gives
// byte-identical files.
#include <filesystem>

#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct SessionBuildOptions {
  // Keep camera videos already in `dir` (they depend only on the cameras and the visitors' walks and
  // turns): after a change to lines or sounds only, the rebuild skips the slow rendering.
  bool keep_videos = false;
};

// Writes session.json, camera_<id>.mp4 per camera, mic_left.wav, mic_right.wav and expected.json into
// `dir` (created). Throws InputError naming the scenario's file, line and reason for a bad scenario,
// std::runtime_error when a medium cannot be written.
Session build_session(const std::filesystem::path& scenario_file, const std::filesystem::path& dir,
                      const SessionBuildOptions& options = {});

}  // namespace dubravka::kiosk
