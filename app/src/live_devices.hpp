#pragma once
// The live cameras and microphones of a kiosk configuration, opened on one bus and clock: shared by
// `dubravka run` (which perceives and answers) and `dubravka record` (which stores what they deliver).
#include <memory>
#include <string>
#include <vector>

#include "dubravka/asr/capture.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/perception/camera.hpp"

namespace dubravka::app {

// The device options of `run` and `record` (--camera, --mic, --areas) as a configuration.
struct DeviceArgs {
  std::vector<std::string> cameras;  // camera specs (see perception::make_source)
  std::vector<std::string> mics;     // "left=DEVICE[:CHANNEL]", "left=file:mic.wav", "left=loop:mic.wav"
  std::string areas;                 // user areas of the first camera
};
// False and `error` for a bad option.
bool devices_from_args(const DeviceArgs& args, kiosk::KioskConfig& config, std::string& error);

class LiveDevices {
 public:
  // Throws std::exception naming the camera or microphone that cannot be set up.
  LiveDevices(const kiosk::KioskConfig& config, Bus& bus, Clock& clock);
  ~LiveDevices();
  void start();
  void stop();  // stops and joins the cameras and microphones

  const std::vector<CameraSpec>& cameras() const { return cameras_; }
  const std::vector<MicrophoneSpec>& microphones() const { return microphones_; }

 private:
  std::vector<CameraSpec> cameras_;
  std::vector<MicrophoneSpec> microphones_;
  std::vector<std::unique_ptr<perception::CameraRunner>> runners_;
  std::unique_ptr<asr::Capture> capture_;
  bool stopped_ = false;
};

}  // namespace dubravka::app
