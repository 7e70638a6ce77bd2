#pragma once
// kiosk.health: how the running kiosk is, every few seconds (kiosk/health.hpp makes it): each camera's
// frame rate and state, each microphone's level and state, the recognizer, the realizer's queue, the
// pose stream's rate (what the view draws from), the frames drawn, memory, and the stages that have stalled or are
// in fault. Written to the event log like every message, so a month of logs says how the kiosk was.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace dubravka {

struct CameraHealth {
  std::string id;
  double fps = 0;          // frames over the last interval
  std::string state;       // "running", "failed: ...", "ended", "black", "stalled", "waiting"
  bool operator==(const CameraHealth&) const = default;
};

struct MicrophoneHealth {
  std::string id;
  double level_db = -120;  // RMS over the last interval, dBFS
  double clipped = 0;      // share of samples at full scale over the last interval
  std::string state;       // "running", "silent", "clipping", "failed: ...", "ended", "stalled", "waiting"
  bool operator==(const MicrophoneHealth&) const = default;
};

struct Health {
  static constexpr std::string_view kType = "kiosk.health";
  double interval_s = 0;
  std::vector<CameraHealth> cameras;
  std::vector<MicrophoneHealth> microphones;
  std::string recognizer;   // "idle", "hearing left", "idle, 2 utterance(s) decoded", "off"
  int realizer_queue = 0;   // BML blocks started and not ended
  double pose_fps = 0;      // realizer.pose messages per second (what the view draws)
  double render_fps = 0;    // frames the view drew per second (window or offscreen; 0: nothing draws)
  double rss_mb = 0;        // resident memory of the process
  std::vector<std::string> stalled;  // stages that have not moved when they should have, with why
  std::vector<std::string> faults;   // what is wrong now (a failed device, a refused script, ...)
  bool operator==(const Health&) const = default;
};
void to_json(nlohmann::json& j, const Health& h);
void from_json(const nlohmann::json& j, Health& h);

// kiosk.fault: a fault that is not a device's state (a refused script, an event log that cannot be
// written, an utterance the speech engine failed), when it starts and when it ends; health lists the
// ones in force.
struct Fault {
  static constexpr std::string_view kType = "kiosk.fault";
  std::string stage;   // "script", "event log", "speech", ...
  bool active = true;  // false: it has ended (recovered)
  std::string detail;
  bool operator==(const Fault&) const = default;
};
void to_json(nlohmann::json& j, const Fault& f);
void from_json(const nlohmann::json& j, Fault& f);

}  // namespace dubravka
