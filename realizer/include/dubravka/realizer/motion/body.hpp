#pragma once
// The body under everything else: the relaxed standing pose, posture and postureShift (lean forward or
// back, weight shift, slump, upright), idle behaviour driven by the emotional state, and locomotion.
//
// Idle (thesis 3.4, improved): the emotional state is a point on the activation-evaluation disc, and every
// idle parameter is a continuous function of it (not four regions): breathing rate and depth, head and
// shoulder height, slump, the speed and size of small head drifts and weight shifts, blink rate.
// Locomotion walks to a target point with a procedural cycle (1 s per stride, thesis 3.5): the root moves
// with a smooth speed profile, each foot is planted in world space while it bears weight and swings to
// its next plant, and leg IK reaches the plants, so feet do not slide; at the end the character turns to
// the facing direction.
#include <array>
#include <optional>
#include <vector>

#include "dubravka/realizer/motion/face.hpp"
#include "dubravka/realizer/motion/gaze.hpp"
#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/realizer/motion/timeline.hpp"

namespace dubravka::realizer::motion {

struct PostureParams {
  float lean = 0;      // spine pitch, degrees (forward +)
  float head = 0;      // head pitch, degrees (down +)
  float shoulders = 0; // clavicle raise, degrees
  float weight = 0;    // -1 on the right foot .. +1 on the left foot
  PostureParams& operator+=(const PostureParams& o);
};
PostureParams operator*(const PostureParams& p, float k);
// Named postures: LEAN_FORWARD, LEAN_BACK, WEIGHT_LEFT, WEIGHT_RIGHT, SLUMP, UPRIGHT, NEUTRAL (and aliases).
std::optional<PostureParams> posture_named(std::string_view name);

class PostureController {
 public:
  explicit PostureController(const Rig& rig) : rig_(rig) {}
  // Writes the relaxed stand plus posture behaviours; returns the weight shift for the legs.
  PostureParams evaluate(double t, std::vector<Behaviour*>& live, StandardPose& pose);

 private:
  const Rig& rig_;
  PostureParams shift_from_, shift_to_;
  double shift_start_ = 0, shift_end_ = 0;
};

struct Emotion {
  float activation = 0, evaluation = 0;  // each -1..1; the disc's radius is the intensity
};

class IdleController {
 public:
  IdleController(const Rig& rig, FaceController& face) : rig_(rig), face_(face) {}
  void set_emotion(Emotion e) { emotion_ = e; }
  Emotion emotion() const { return emotion_; }
  // Adds breathing, drifts and posture of the mood; schedules blinks. Returns the weight-shift part.
  PostureParams evaluate(double t, StandardPose& pose);
  // Blinks per minute and breaths per minute at the current emotion (continuous over the disc).
  float blink_rate() const;
  float breathing_rate() const;

 private:
  const Rig& rig_;
  FaceController& face_;
  Emotion emotion_;
  double last_t_ = -1;
  double breath_phase_ = 0, drift_phase_ = 0, shift_phase_ = 0;
  double next_blink_ = 1.2;
  std::uint32_t random_ = 0x9e3779b9u;
  float next_random();
};

class LocomotionController {
 public:
  LocomotionController(const Rig& rig, const GazeTargets& targets) : rig_(rig), targets_(targets) {}
  // Places the root and the legs; `weight` shifts the pelvis over one foot while the feet stay planted.
  void evaluate(double t, std::vector<Behaviour*>& live, const PostureParams& weight, StandardPose& pose);
  glm::vec3 position() const { return position_; }
  float heading() const { return heading_; }  // degrees about +y; 0 faces +z
  void place(const glm::vec3& position, float heading_degrees);
  // World positions of the two feet (ground point under each ankle).
  std::array<glm::vec3, 2> feet() const { return feet_; }

 private:
  struct Walk {
    std::uint64_t serial = 0;
    glm::vec3 from{0.0f}, to{0.0f};
    float from_heading = 0, walk_heading = 0, end_heading = 0;
    double start = 0, ready = 0, relax = 0, end = 0;
    int steps = 0;
    std::array<glm::vec3, 2> plant_from{}, plant_to{};
    int step = -1;
  };
  glm::vec3 walk_position(const Walk& w, double t) const;
  float walk_heading(const Walk& w, double t) const;
  glm::vec3 foot_home(Side side, const glm::vec3& root, float heading) const;
  void begin(Behaviour& b, double t);

  const Rig& rig_;
  const GazeTargets& targets_;
  glm::vec3 position_{0.0f};
  float heading_ = 0;
  std::array<glm::vec3, 2> feet_{};
  bool feet_placed_ = false;
  std::optional<Walk> walk_;
  // After a walk cut short: she turns on the spot to the heading the walk would have ended with.
  struct Settle {
    double start = 0;
    float from = 0, to = 0;
  };
  std::optional<Settle> settle_;
};

}  // namespace dubravka::realizer::motion
