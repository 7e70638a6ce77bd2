#pragma once
// Live capture with PortAudio: a device chosen by (part of) its name, one of its channels. Two
// microphones may be two devices or two channels of one device: sources naming the same device
// share one stream. The device runs at 16 kHz when it can, else at its own rate, resampled.
//
// A device that is missing, cannot be opened or stops delivering audio (nothing for `timeout`)
// raises SourceError with the reason; Capture reports it on the bus and retries.
#include <memory>
#include <string>
#include <vector>

#include "dubravka/asr/audio_source.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::asr {

struct PortAudioOptions {
  std::string device = "default";  // case-insensitive part of the device name; "default": the default input
  int channel = 0;                 // which of the device's channels
  Duration block = std::chrono::milliseconds(20);
  Duration timeout = std::chrono::seconds(1);  // no audio for this long: the device has failed
};

struct InputDevice {
  int index = 0;
  std::string name;
  int channels = 0;
  double default_rate = 0;
  bool is_default = false;
};

// The input devices PortAudio sees; empty (and `error` set) when PortAudio cannot start.
std::vector<InputDevice> list_input_devices(std::string* error = nullptr);

class PortAudioSource final : public AudioSource {
 public:
  PortAudioSource(SourceSpec spec, PortAudioOptions options, Clock& clock);
  ~PortAudioSource() override;
  void open() override;
  std::optional<AudioChunk> read() override;
  void close() override;

  struct Device;

 private:
  PortAudioOptions options_;
  Clock& clock_;
  std::shared_ptr<Device> device_;
  std::unique_ptr<StreamResampler> resampler_;
  TimePoint start_{};
  std::int64_t next_sample_ = 0;
};

}  // namespace dubravka::asr
