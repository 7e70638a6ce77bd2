// What a configuration would open (`dubravka run --check-config`) and what of it is missing on this
// machine right now.
#include <sstream>
#include <unistd.h>

#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/kiosk/config.hpp"
#include "dubravka/perception/camera.hpp"

namespace dubravka::kiosk {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string at(const KioskConfig& config, int line) {
  return config.file.empty() ? std::string() : config.file.string() + ":" + std::to_string(line) + ": ";
}

// Creating a file is the only sure test that a folder can be written (permissions, read-only mounts).
bool writable_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return false;
  return ::access(dir.c_str(), W_OK | X_OK) == 0;
}

}  // namespace

std::vector<std::string> check_machine(const KioskConfig& config) {
  std::vector<std::string> problems;
  std::error_code ec;
  for (const auto& c : config.cameras) {
    const auto video = perception::video_file_of(c.source);
    std::string device = c.source.starts_with("v4l2:") ? c.source.substr(5) : c.source;
    if (!video.empty() && !std::filesystem::is_regular_file(video, ec))
      problems.push_back(at(config, c.line) + "camera " + c.id + ": no such video file " + video.string());
    else if (device.starts_with("/dev/") && !std::filesystem::exists(device, ec))
      problems.push_back(at(config, c.line) + "camera " + c.id + ": " + device + " is not there now (unplugged?); the kiosk retries it");
  }
  bool need_sound = false;
  for (const auto& m : config.microphones) {
    if (!m.file.empty() && !std::filesystem::is_regular_file(m.file, ec))
      problems.push_back(at(config, m.line) + "microphone " + m.area + ": no such audio file " + m.file.string());
    need_sound = need_sound || m.file.empty();
  }
  if (need_sound) {
    std::string error;
    const auto devices = asr::list_input_devices(&error);
    for (const auto& m : config.microphones) {
      if (!m.file.empty()) continue;
      const asr::InputDevice* found = nullptr;
      for (const auto& d : devices)
        if ((m.device == "default" && d.is_default) || (m.device != "default" && lower(d.name).find(lower(m.device)) != std::string::npos)) {
          found = &d;
          break;
        }
      if (!found)
        problems.push_back(at(config, m.line) + "microphone " + m.area + ": no input device matching '" + m.device + "' now" +
                           (error.empty() ? "" : " (" + error + ")") + "; the kiosk retries it");
      else if (m.channel >= found->channels)
        problems.push_back(at(config, m.line) + "microphone " + m.area + ": '" + found->name + "' has " + std::to_string(found->channels) +
                           " channel(s), channel " + std::to_string(m.channel) + " asked for");
    }
  }
  if (!std::filesystem::is_regular_file(config.script, ec)) problems.push_back("script " + config.script.string() + " does not exist");
  if (!config.log_folder.empty() && !writable_folder(config.log_folder))
    problems.push_back("log folder " + config.log_folder.string() + " does not exist or cannot be written");
  if (config.record && !writable_folder(config.record_folder))
    problems.push_back("recording folder " + config.record_folder.string() + " does not exist or cannot be written");
  return problems;
}

std::string describe(const KioskConfig& config) {
  std::ostringstream out;
  if (!config.file.empty()) out << "configuration " << config.file.string() << "\n";
  for (const auto& c : config.cameras) {
    out << "camera " << c.id << ": " << c.source;
    if (perception::video_file_of(c.source).empty()) out << " at " << c.width << "x" << c.height << ", " << c.fps << " frames/s";
    else out << (c.source.starts_with("loop:") ? " (a video file as a camera, at its own rate, looping)" : " (a video file as a camera, at its own rate)");
    out << "; areas";
    if (c.areas.empty()) out << " left and right halves";
    for (const auto& a : c.areas) out << " " << a.name << " [" << a.rect.x << ", " << a.rect.y << ", " << a.rect.width << ", " << a.rect.height << "]";
    out << "\n";
  }
  for (const auto& m : config.microphones) {
    out << "microphone " << m.area << ": ";
    if (!m.file.empty()) out << "audio file " << m.file.string() << (m.loop ? " (looping)" : "") << " in real time";
    else out << "device '" << m.device << "' channel " << m.channel;
    out << "\n";
  }
  out << "loudspeaker: " << (config.loudspeaker ? (config.loudspeaker_device.empty() ? "the default output" : "'" + config.loudspeaker_device + "'") : "off") << "\n";
  out << "screen: " << config.screen;
  if (config.screen == "window") out << " " << config.size;
  const bool numbered = config.monitor.find_first_not_of("0123456789") == std::string::npos;
  const std::string monitor = config.monitor == "primary" ? "the primary monitor"
                              : numbered                  ? "monitor " + config.monitor
                                                          : "monitor '" + config.monitor + "'";
  if (config.screen != "none") out << " on " << monitor << (config.inset ? ", camera inset" : "")
                                 << (config.health_overlay ? ", health overlay" : "");
  out << "\n";
  out << "character: " << config.character << ", voice " << config.voice << "\n";
  out << "script: " << config.script.string() << " (watched: a changed script takes over when nobody is mid-sentence)\n";
  out << "event logs: " << (config.log_folder.empty() ? "none" : config.log_folder.string() + "/kiosk-<start time>-events.jsonl") << "\n";
  out << "recording: ";
  if (config.record) out << "on, into " << config.record_folder.string() << ", " << config.record_max_minutes << " min per recording";
  else out << "off (nothing is stored)";
  out << "\n";
  out << "health: every " << config.health_interval_s << " s\n";
  out << "recognizer: ";
  if (config.recognizer_settings.empty()) out << "the defaults";
  for (std::size_t i = 0; i < config.recognizer_settings.size(); ++i) out << (i ? ", " : "") << config.recognizer_settings[i];
  out << "\n";
  return out.str();
}

}  // namespace dubravka::kiosk
