#pragma once
// The kiosk's input stages on the bus: one perception pipeline per camera (motion in the user areas,
// faces, attention, fused users) and the ASR pipeline over the microphones (voice activity, speaker,
// recognition with the grammar the dialogue publishes). They turn input.camera.frame and
// input.audio.block into the input.* messages the dialogue reads, whether the frames and samples come
// from live devices or from a recorded session.
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct KioskInputOptions {
  bool perception = true;
  bool faces = true;  // false: motion only (no landmark model; attention then stays "agent")
  bool asr = true;
  // Replays: frames and utterances are processed on the replaying thread, so every run of a session
  // gives the same messages at the same session times. Live: queued perception, ASR on worker threads.
  bool deterministic = true;
  // The recognizer's thresholds as NAME=VALUE (a configuration's "recognizer"); none: the defaults.
  std::vector<std::string> recognizer_settings;
};

struct KioskInputStats {
  std::int64_t frames = 0;        // camera frames analysed
  int utterances = 0, recognized = 0, unrecognized = 0, collisions = 0;
};

class KioskInputs {
 public:
  // The cameras (with their user areas) and microphones (with their areas) of a session or of the
  // live configuration. Throws std::runtime_error when a model cannot be loaded.
  KioskInputs(Bus& bus, Clock& clock, const std::vector<CameraSpec>& cameras,
              const std::vector<MicrophoneSpec>& microphones, KioskInputOptions options = {});
  ~KioskInputs();
  KioskInputs(const KioskInputs&) = delete;
  KioskInputs& operator=(const KioskInputs&) = delete;

  // End of input: closes open utterances and waits until everything is recognized and published.
  void finish();
  KioskInputStats stats() const;

  struct Stages;

 private:
  std::unique_ptr<Stages> stages_;
};

}  // namespace dubravka::kiosk
