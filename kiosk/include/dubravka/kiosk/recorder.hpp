#pragma once
// Recording what the live cameras and microphones deliver as a recorded session (format version 1,
// docs/recording-format.md), so that a day's interactions can become test sessions. Opt-in only: it
// exists when `dubravka record` (or the configuration's recording policy) asks for it.
//
// The folder is created readable by its owner only (0700, files 0600) and never overwritten. Each
// camera is a raw MJPEG stream (<id>.mjpeg, concatenated JPEG frames, which FFmpeg reads) with a
// timestamps file (<id>.ts, one capture time per frame), each microphone a 16-bit WAV whose header
// is kept up to date. Frames and timestamp lines are appended together, so the files are a valid
// session after every frame: when a write fails (the disk is full) the half-written frame is cut off
// and the recording stops, leaving what was recorded so far usable.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct RecorderOptions {
  std::string name;              // the session's name (default: the folder's)
  std::string description = "recorded by dubravka record";
  int jpeg_quality = 90;
  Duration max_duration{};       // stop after this much (0: no limit)
};

struct RecordingResult {
  std::vector<std::int64_t> frames;   // per camera
  std::vector<std::int64_t> samples;  // per microphone
  double seconds = 0;                 // from the first item to the last
  bool stopped_early = false;         // the disk refused a write or the length limit was reached
  std::string reason;                 // why it stopped early
  std::filesystem::path dir;
};

class SessionRecorder {
 public:
  // Creates `dir` (0700) and starts listening for the cameras' frames and the microphones' audio.
  // Throws std::runtime_error when `dir` exists and is not empty, or cannot be created.
  SessionRecorder(Bus& bus, Clock& clock, std::filesystem::path dir, std::vector<CameraSpec> cameras,
                  std::vector<MicrophoneSpec> microphones, RecorderOptions options = {});
  ~SessionRecorder();
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // Stops, closes the files and writes session.json with the measured duration.
  RecordingResult finish();
  bool stopped() const;  // it stopped early (see RecordingResult::reason)

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::kiosk
