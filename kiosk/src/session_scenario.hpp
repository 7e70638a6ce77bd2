#pragma once
// A session builder's scenario (docs/recording-format.md, "Building a session"): cameras with their
// user areas and background plates, visitors with their walks, head turns and lines, room sounds, and
// the agent's expected actions. Parsed from JSON with every problem named by file and line.
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "dubravka/core/session.hpp"

namespace dubravka::kiosk::scenario {

struct Camera {
  std::string id;
  std::filesystem::path background;  // read at build time, never copied
  std::vector<UserArea> areas;
  glm::vec3 position{0.0f, 1.6f, 0.0f};
  float yaw_deg = 0;  // + turns the camera toward +x
};

struct Line {
  double at = 0;                     // seconds from the session start
  std::string text;                  // spoken by espeak-ng, or the transcript of `recording`
  std::filesystem::path recording;   // a shared real recording instead of synthesis
  std::string voice = "en-us";
  int rate = 160, pitch = 50;
  double gain_db = 0;
  int line = 0;  // in the scenario file
};

struct Turn {
  double from = 0, to = 0;
  std::string toward;  // "other" (the other visitor), "away", "down"
};

enum class Role { User, Observer, Passer };

struct Visitor {
  std::string id;
  std::filesystem::path character;
  Role role = Role::User;
  std::string area;            // user: the area stood in; observer: the area joined
  std::string from_side;       // "left" / "right": the image side walked in from (default: the area's)
  double enter = 0;            // starts walking in (passer: starts crossing)
  double leave = 1e9;          // starts walking out (passer: crossing ends)
  double join = -1;            // observer: steps forward into `area` at this time (< 0: never)
  std::vector<Turn> turns;
  std::vector<Line> lines;
  int line = 0;
};

struct Sound {
  std::string kind;            // cough, door, music, tone
  double at = 0, duration = 0;
  std::string near;            // "left", "right", "door" (far side of the room)
  double level_db = -20;       // peak level at 0.3 m
  double frequency = 1000;     // tone
};

struct Scenario {
  std::filesystem::path file;
  std::string name, description, start_time = "2026-12-14T10:00:00Z";
  double duration = 30, fps = 10;
  int width = 320, height = 240;
  unsigned seed = 1;
  bool heldout = false;
  double room_noise_db = -52;  // RMS of the room's own noise, dBFS
  double sensor_noise = 2;     // camera noise, grey levels (standard deviation)
  std::vector<Camera> cameras;
  std::vector<Visitor> visitors;
  std::vector<Sound> sounds;
  nlohmann::json actions = nlohmann::json::array();  // as written: windows may be anchored
  std::vector<int> action_lines;
};

// Throws InputError listing every problem (file, line, reason).
Scenario parse(std::string_view text, const std::filesystem::path& file);
Scenario load(const std::filesystem::path& file);

// Where a visitor's feet stand in an area (metres, camera x and z).
glm::vec2 stand_point(const std::string& area);

}  // namespace dubravka::kiosk::scenario
