#pragma once
// The session builder's parts: the visitors' walks and the camera videos (session_builder_video.cpp),
// the microphone tracks (session_builder_audio.cpp), the ground truth and expected.json
// (session_builder_truth.cpp).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "session_scenario.hpp"

namespace dubravka::kiosk::builder {

// Where a visitor is at time t: feet (camera x, z in metres), body and head angles; nullopt off stage.
struct Placement {
  glm::vec2 feet{0.0f};
  float body_yaw_deg = 0, head_yaw_deg = 0, head_pitch_deg = 0;
};
std::optional<Placement> place(const scenario::Scenario& s, const scenario::Visitor& v, double t);

// When each user (and each observer after joining) is in its area: the moments its head crosses into
// and out of the area's rectangle in a camera that has that area.
struct Presence {
  std::string visitor, area;
  double arrival = -1, departure = -1;  // -1: not within the session
};
std::vector<Presence> presence(const scenario::Scenario& s);

// Writes one mp4 per camera (camera_<id>.mp4); throws std::runtime_error when it cannot.
void write_videos(const scenario::Scenario& s, const std::filesystem::path& dir);

// A spoken line as placed in the tracks.
struct SpokenLine {
  std::string visitor, area;  // area: "" for a passer
  double start = 0, end = 0;  // where the voice is, from the first to the last audible sample
  std::string text;
};
// Writes mic_left.wav and mic_right.wav; returns the lines with their measured times.
std::vector<SpokenLine> write_microphones(const scenario::Scenario& s, const std::filesystem::path& dir);

// expected.json: situations from the ground truth, actions from the scenario with anchors resolved.
// Throws InputError for an action whose anchor names no visitor, line or event.
nlohmann::ordered_json expectations(const scenario::Scenario& s, const std::vector<Presence>& presence,
                                    const std::vector<SpokenLine>& lines);

}  // namespace dubravka::kiosk::builder
