#pragma once
// Gestures: a data-driven lexicon (assets/gestures/lexicon.json, >= 52 types: beats, deictics, emblems,
// iconic and metaphoric gestures, adaptors) whose entries give, for each type, its BML phase points, the
// hand location at stroke start (relative to a body anchor, in arm lengths, so it fits any rig), hand
// shape, palm and finger directions, the stroke movement (direction, amplitude, trajectory, cycles), body
// involvement (bow, shrug) and named variations. BML attributes (handLocation, palmOrientation,
// handShape, movementDirection, trajectory, amplitude, power, repetition, variant) override the entry, so
// unknown lexemes are synthesised procedurally from them. Arms reach the positions by IK on each rig,
// hands are kept out of the body capsules, and the stroke is warped onto the planner's sync points:
// the hand's peak velocity falls on `stroke` (and on each `stroke:N`). Pointing aims the index finger
// along the ray from the shoulder to a named target, a point or a direction.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/realizer/motion/gaze.hpp"
#include "dubravka/realizer/motion/ik.hpp"
#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/realizer/motion/timeline.hpp"

namespace dubravka::realizer::motion {

// Finger curl (degrees) of thumb, index, middle, ring, little finger.
using HandShape = std::array<float, 5>;
std::optional<HandShape> hand_shape(std::string_view name);  // OPENHAND, FIST, INDEXFINGER, THUMB, FINGER-RING, CUP, PURSE, ...

struct HandPlacement {
  std::string anchor = "shoulder";  // shoulder, chest, belly, head, mouth, forehead, ear, hips, other_arm, other_shoulder, heart
  glm::vec3 offset{0.0f};           // arm lengths; x outward from this hand's side, y up, z forward
  std::string shape = "RELAXED";
  std::string palm = "INWARD";      // UP, DOWN, FORWARD, BACKWARD, INWARD, OUTWARD (combinations: "UP FORWARD")
  std::string fingers = "FORWARD";
};

struct GestureVariation {
  std::string name;
  float amplitude = 1.0f;      // stroke size factor
  glm::vec3 shift{0.0f};       // added to the location (arm lengths, same axes)
  std::string hands;           // overrides the entry's hands when not empty
  int cycles = 0;              // overrides when > 0
};

struct GestureType {
  std::string name;
  std::vector<std::string> aliases;
  std::string category;        // beat, deictic, emblem, iconic, metaphoric, adaptor
  std::string hands = "right"; // right, left, both
  std::string two_handed = "mirror";  // mirror, parallel, alternate
  // BML phase points, seconds from start: ready, strokeStart, stroke, strokeEnd, relax, end.
  std::array<double, 6> phases{0.35, 0.45, 0.6, 0.9, 1.2, 1.5};
  HandPlacement pose;
  std::optional<HandPlacement> other;  // the second hand's placement when it differs (not mirrored)
  std::string stroke_direction = "DOWN";
  float amplitude = 0.1f;      // arm lengths
  std::string trajectory = "STRAIGHT";  // straight, curved, circular, wave, zigzag, none
  int cycles = 1;
  float spine = 0, shoulders = 0, head = 0;  // degrees at the stroke: bow, shrug, head pitch
  std::vector<GestureVariation> variations;
};

class GestureLexicon {
 public:
  // Throws RigError (file, entry and reason) on a bad file.
  static GestureLexicon load(const std::filesystem::path& path);
  static GestureLexicon parse(std::string_view json_text, const std::string& source);
  static std::filesystem::path default_path();  // <project>/assets/gestures/lexicon.json

  // By name or alias, ignoring case; nullptr when unknown.
  const GestureType* find(std::string_view lexeme) const;
  const std::vector<GestureType>& types() const { return types_; }

 private:
  static GestureLexicon parse_unchecked(std::string_view json_text, const std::string& source);
  std::vector<GestureType> types_;
  std::map<std::string, std::size_t> by_name_;
};

class GestureController {
 public:
  GestureController(const Rig& rig, const GestureLexicon& lexicon, const GazeTargets& targets)
      : rig_(rig), lexicon_(lexicon), targets_(targets) {}
  // Gestures and pointing in `live` take over the arms of `pose` (which holds posture and idle) with their
  // weight, and add their body involvement.
  void evaluate(double t, std::vector<Behaviour*>& live, const glm::vec3& root_position, const glm::quat& root_rotation,
                StandardPose& pose);
  // The wrist target a hand aimed at last frame (character space), for tests.
  std::optional<glm::vec3> last_target(Side side) const { return has_target_[side == Side::Left ? 0 : 1] ? std::optional(target_[side == Side::Left ? 0 : 1]) : std::nullopt; }

 private:
  struct Plan;
  const Rig& rig_;
  const GestureLexicon& lexicon_;
  const GazeTargets& targets_;
  std::array<glm::vec3, 2> target_{};
  std::array<bool, 2> has_target_{};
};

// The planner's gesture durations from this lexicon (by lexeme or alias; pointing uses "point"). The
// lexicon must outlive the lookup.
GesturePhaseLookup lexicon_phases(const GestureLexicon& lexicon);

// Resolves the entry, variation and hands a gesture behaviour will use (exposed for tests and tools).
struct GestureChoice {
  const GestureType* type = nullptr;
  GestureType effective;  // the entry with the variation and BML attributes applied
  bool left = false, right = true;
};
GestureChoice choose_gesture(const GestureLexicon& lexicon, const Behaviour& b);

}  // namespace dubravka::realizer::motion
