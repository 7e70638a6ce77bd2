#pragma once
// The kiosk's configuration file (`dubravka run --config kiosk.json`, config/kiosk.example.json):
// cameras and their user areas, microphones by device name and channel, the loudspeaker, the screen,
// the character, voice and script, the log folder, the recording policy, the health interval and the
// recognizer's thresholds.
// Every field is checked and every problem named with the file, the line and the reason; a field the
// kiosk does not know is refused (a misspelt key would otherwise be silently ignored for months).
// Devices are named by what stays the same across reboots (a /dev/v4l/by-id link, a sound card's
// name), never by a number the system hands out in the order it finds them.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

inline constexpr std::string_view kConfigFormat = "dubravka-kiosk";

struct CameraConfig {
  std::string id;      // "front" for the first unless given
  std::string source;  // as `dubravka run --camera` takes it: v4l2:/dev/v4l/by-id/..., libcamera:<id>, file:, loop:
  int width = 640, height = 480;  // asked of a device; a file's own size is used for files
  double fps = 30;
  std::vector<UserArea> areas;    // empty: the left and right halves
  std::string areas_spec;         // --areas text instead, read against the camera's real size
  int line = 0;
};

struct MicrophoneConfig {
  std::string area;            // the user area it serves: its id too
  std::string device = "default";  // a part of the sound card's name (PortAudio), or "default"
  int channel = 0;
  std::filesystem::path file;  // a WAV file standing in for the device (demos, tests)
  bool loop = false;
  int line = 0;
};

struct KioskConfig {
  std::filesystem::path file;  // where it was read from ("" for one made from command-line options)
  std::vector<CameraConfig> cameras;
  std::vector<MicrophoneConfig> microphones;
  bool loudspeaker = true;
  std::string loudspeaker_device;  // "" the default output; else a part of its name
  std::string screen = "window";   // window, fullscreen, or none (no picture)
  std::string monitor = "primary"; // fullscreen: primary, N (1: the primary), or a part of its name (GLFW's)
  std::string size = "1280x720";   // the window's size when not fullscreen
  bool inset = false;              // the camera inset in the corner
  bool health_overlay = false;     // the latest kiosk.health drawn over the picture (bottom left)
  std::string character = "dubravka";  // the rig profile (assets/rigs/<name>.json) moved and drawn
  std::string voice = "en+f3";
  std::filesystem::path script;    // default scripts/dubrovnik.aiml of the project
  std::filesystem::path log_folder;  // event logs, one file per run; "" none
  bool record = false;             // store what the cameras and microphones deliver (opt-in)
  std::filesystem::path record_folder;
  double record_max_minutes = 60;  // one recording's length at most
  double health_interval_s = 5;    // a health message this often
  // "recognizer": {"NAME": number, ...}: asr::set_recognizer_option's names (asr/README.md), for a
  // kiosk tuned to its room, checked when the file is read; as NAME=VALUE in the file's order. A name
  // not given keeps the recognizer's default.
  std::vector<std::string> recognizer_settings;
};

// Parses configuration text; `file` names it in problems and anchors relative paths (its folder).
// Throws InputError with every problem found.
KioskConfig parse_kiosk_config(std::string_view text, const std::filesystem::path& file);
// Reads and parses a configuration file. Throws InputError (an unreadable file is one problem).
KioskConfig load_kiosk_config(const std::filesystem::path& file);

// A monitor as the configuration and --monitor take it: "primary", a number from 1, or a name (not blank).
bool valid_monitor(const std::string& monitor);

// Problems that concern this machine rather than the file (a camera link that is not there now, a log
// folder that cannot be written): reported by --check-config; the kiosk still starts and retries.
std::vector<std::string> check_machine(const KioskConfig& config);

// What the kiosk would open, one line per device or setting, for `dubravka run --check-config`.
std::string describe(const KioskConfig& config);

}  // namespace dubravka::kiosk
