#pragma once
// A recorded session made from scratch: two drawn visitors walk into the left and right user areas,
// speak (a voiced test signal, louder in their own microphone) and leave. The ground truth goes into
// expected.json. Deterministic: the same options give byte-identical media.
#include <filesystem>

#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct SyntheticSessionOptions {
  int width = 320;
  int height = 240;
  double fps = 10;
  double seconds = 24;
  unsigned seed = 7;
};

// Writes session.json, camera_front.mp4, mic_left.wav, mic_right.wav and expected.json into `dir`.
Session write_synthetic_session(const std::filesystem::path& dir, const SyntheticSessionOptions& options = {});

}  // namespace dubravka::kiosk
