#pragma once
// Gaze (thesis 3.5, after Leigh and Zee): head-eyes saccades. The eyes' saccade lasts longer and moves
// faster the larger it is (main sequence, 21 ms + 2.2 ms/degree) and is placed so that it lands at the
// behaviour's ready time; beyond 15 degrees the head follows (slower, and it keeps turning after the
// eyes have landed while the eyes counter-rotate: the gaze stays on target); with influence TORSO/WAIST
// the spine takes part. Targets are named points in a registry the application keeps current
// (`user.left`, `user.right` from perception), "x;y;z" points, or directions (LEFT, RIGHT, UP, DOWN,
// UPLEFT, ...), plus offsetAngle / offsetDirection. gaze returns to the default after relax; gazeShift
// makes its target the new default. Large shifts bring a blink.
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "dubravka/realizer/motion/face.hpp"
#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/realizer/motion/timeline.hpp"

namespace dubravka::realizer::motion {

// Named points in world space (glTF axes, metres). Thread-safe: perception may update it while the
// animation thread reads it.
class GazeTargets {
 public:
  void set(const std::string& name, const glm::vec3& world_position);
  bool remove(const std::string& name);
  std::optional<glm::vec3> get(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, glm::vec3> points_;
};

// Eyes-in-head plus head-on-body makes the gaze; angles in degrees, yaw positive to the character's left,
// pitch positive down (the sign of rot_x).
struct GazeAngles {
  float yaw = 0, pitch = 0;
};

class GazeController {
 public:
  GazeController(const Rig& rig, const GazeTargets& targets, FaceController& face)
      : rig_(rig), targets_(targets), face_(face) {}

  // Writes eyes, neck, head (and spine when asked) for time t. `root` is the character's world placement.
  void evaluate(double t, std::vector<Behaviour*>& live, const glm::vec3& root_position, const glm::quat& root_rotation,
                StandardPose& pose);
  GazeAngles gaze() const { return gaze_; }  // where the eyes look (head + eyes), character space
  GazeAngles head() const { return head_; }  // the part the head (and torso) carries

 private:
  struct Target {
    std::string name;  // registry name, or empty
    bool has_point = false;
    glm::vec3 point{0.0f};
    GazeAngles fixed;  // direction when there is no point
    GazeAngles offset;
  };
  Target resolve(const Behaviour& b) const;
  GazeAngles angles_of(const Target& target, const glm::vec3& root_position, const glm::quat& root_rotation) const;

  const Rig& rig_;
  const GazeTargets& targets_;
  FaceController& face_;
  Target default_;
  GazeAngles gaze_, head_, torso_;
  double last_t_ = -1;
};

// The head's share of a gaze of `amplitude` degrees (the rest is the eyes').
float head_share(float amplitude, const std::string& influence);

}  // namespace dubravka::realizer::motion
