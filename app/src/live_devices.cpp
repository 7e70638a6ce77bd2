#include "live_devices.hpp"

#include <tuple>

#include "dubravka/asr/audio_source.hpp"
#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/perception/user_areas.hpp"

namespace dubravka::app {
namespace {

// "left=USB Mic:1" -> microphone left, device "USB Mic", channel 1. "left=file:mic.wav" (or
// "loop:mic.wav") is a WAV file standing in for the device, delivered in real time.
bool parse_mic(const std::string& spec, kiosk::MicrophoneConfig& mic, std::string& error) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--mic '" + spec + "': expected AREA=DEVICE[:CHANNEL], e.g. left=default:0, or AREA=file:FILE.wav";
    return false;
  }
  mic.area = spec.substr(0, eq);
  std::string device = spec.substr(eq + 1);
  const auto colon = device.rfind(':');
  bool channel_given = false;
  if (colon != std::string::npos && colon + 1 < device.size() &&
      device.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    mic.channel = std::stoi(device.substr(colon + 1));
    channel_given = true;
    device = device.substr(0, colon);
  }
  for (std::string prefix : {"file:", "loop:"})
    if (device.rfind(prefix, 0) == 0) {
      mic.file = device.substr(prefix.size());
      mic.loop = prefix == "loop:";
      if (!channel_given) mic.channel = -1;  // a file's channels mixed
    }
  mic.device = device.empty() ? "default" : device;
  return true;
}

std::unique_ptr<asr::AudioSource> make_mic(const kiosk::MicrophoneConfig& mic, Clock& clock) {
  const asr::SourceSpec spec{mic.area, mic.area};
  if (!mic.file.empty()) return std::make_unique<asr::FileDeviceSource>(mic.file, spec, clock, mic.channel, mic.loop);
  asr::PortAudioOptions options;
  options.device = mic.device;
  options.channel = mic.channel;
  return std::make_unique<asr::PortAudioSource>(spec, options, clock);
}

}  // namespace

bool devices_from_args(const DeviceArgs& args, kiosk::KioskConfig& config, std::string& error) {
  for (std::size_t i = 0; i < args.cameras.size(); ++i) {
    kiosk::CameraConfig c;
    c.id = i == 0 ? "front" : "camera" + std::to_string(i);
    c.source = args.cameras[i];
    config.cameras.push_back(std::move(c));
  }
  std::vector<std::string> mic_specs = args.mics;
  if (mic_specs.empty()) mic_specs = {"left=default:0", "right=default:1"};
  for (const std::string& m : mic_specs) {
    kiosk::MicrophoneConfig mic;
    if (!parse_mic(m, mic, error)) return false;
    config.microphones.push_back(std::move(mic));
  }
  if (!config.cameras.empty()) config.cameras.front().areas_spec = args.areas;
  return true;
}

LiveDevices::LiveDevices(const kiosk::KioskConfig& config, Bus& bus, Clock& clock) {
  for (const kiosk::CameraConfig& c : config.cameras) {
    perception::DeviceOptions device;
    device.width = c.width;
    device.height = c.height;
    device.fps = c.fps;
    CameraSpec spec;
    spec.id = c.id;
    spec.width = c.width;
    spec.height = c.height;
    spec.fps = c.fps;
    // A video file stands in for a camera: delivered at its own rate on the clock, its areas in its size.
    perception::FileOptions file;
    file.pace = &clock;
    if (const auto video = perception::video_file_of(c.source); !video.empty())
      if (const auto size = perception::video_file_size(video)) std::tie(spec.width, spec.height) = *size;
    try {
      spec.areas = !c.areas.empty()         ? c.areas
                   : !c.areas_spec.empty() ? perception::parse_areas(c.areas_spec, spec.width, spec.height)
                                           : perception::default_areas(spec.width, spec.height);
      runners_.push_back(std::make_unique<perception::CameraRunner>(perception::make_source(c.source, c.id, clock, device, file), bus, clock));
    } catch (const std::exception& e) {
      throw std::runtime_error("camera '" + c.source + "': " + e.what());
    }
    cameras_.push_back(std::move(spec));
  }
  capture_ = std::make_unique<asr::Capture>(bus, clock);
  for (const kiosk::MicrophoneConfig& m : config.microphones) {
    MicrophoneSpec spec;
    spec.id = m.area;
    spec.area = m.area;
    microphones_.push_back(spec);
    capture_->add(make_mic(m, clock));
  }
}

LiveDevices::~LiveDevices() { stop(); }

void LiveDevices::start() {
  for (auto& r : runners_) r->start();
  capture_->start();
}

void LiveDevices::stop() {
  if (stopped_) return;
  stopped_ = true;
  for (auto& r : runners_) r->stop();
  capture_->stop();
  for (auto& r : runners_) r->join();
}

}  // namespace dubravka::app
