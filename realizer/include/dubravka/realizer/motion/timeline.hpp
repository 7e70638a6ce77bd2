#pragma once
// What the motion controllers know of one scheduled behaviour: its type, attributes and sync points in
// global seconds (from Realizer::active_behaviours()), plus a fade-out when it was cut short, so that an
// interrupted behaviour blends away instead of popping.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "dubravka/realizer/bml_document.hpp"
#include "dubravka/realizer/planner.hpp"

namespace dubravka::realizer::motion {

inline constexpr double kInterruptFade = 0.3;  // seconds an interrupted behaviour takes to blend out

struct Behaviour {
  std::string key;  // "block:id"
  std::uint64_t serial = 0;  // unique per engine, never reused
  BehaviourType type = BehaviourType::Wait;
  std::map<std::string, std::string> attributes;
  std::vector<PlannedSync> syncs;  // global seconds
  double cut = -1;                 // >= 0: interrupted at this time, fading out
  // Controller state captured when the behaviour first runs (e.g. where the gaze was).
  bool begun = false;
  bool seen = false;  // listed by the realizer this frame (the engine's bookkeeping)
  glm::vec4 from{0.0f};
  glm::vec4 to{0.0f};

  double sync(std::string_view name, double fallback) const;
  bool has_sync(std::string_view name) const;
  double start() const { return sync("start", 0); }
  double end() const;
  // Attribute by name, ignoring case ("offsetAngle" and RealActor's "offsetangle").
  std::string attr(std::string_view name, std::string_view fallback = {}) const;
  std::string upper_attr(std::string_view name, std::string_view fallback = {}) const;
  double number(std::string_view name, double fallback) const;
  // 1 while it runs; after an interruption, falls smoothly to 0 over kInterruptFade.
  float weight(double t) const;
  bool finished(double t) const { return cut >= 0 ? t >= cut + kInterruptFade : t > end(); }
};

// Easing curves on [0, 1].
float smoothstep01(float x);
float min_jerk(float x);  // 10x^3 - 15x^4 + 6x^5: human point-to-point movement
float clamp01(float x);
// Position of t in [a, b] as 0..1 (0 before, 1 after).
float progress(double t, double a, double b);
// Piecewise smooth interpolation through (time, value) keys (monotone cubic Hermite, zero slope at ends).
float keyed(const std::vector<std::pair<double, float>>& keys, double t);

// Parses "x;y;z", "x y z" or "x,y,z"; false when it is not three numbers.
bool parse_vec3(std::string_view text, glm::vec3& out);
std::string upper(std::string_view s);

}  // namespace dubravka::realizer::motion
