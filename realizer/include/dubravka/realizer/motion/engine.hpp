#pragma once
// The motion engine: turns the realizer's running behaviours into one pose per frame for one character.
//
// Each frame it reconciles its behaviours with Realizer::active_behaviours() (new ones are added; sync
// times follow pauses; one that vanishes before its end was interrupted and fades out over
// kInterruptFade) and runs the controllers in layers, each owning its body parts:
//   posture (relaxed stand, posture, postureShift)  <- idle (breathing, mood, drifts, blinks) added
//   locomotion (root, legs, arm swing)
//   gestures (arms, hands, fingers; body for bow/shrug) blended over the layers below by their weight
//   gaze (eyes, neck, head, torso), head (nod, shake, tilt, orientation) added on top
//   face (AU manager, expressions, external channels such as lip sync)
// and maps the standard pose onto the rig (glTF node rotations and morph weights).
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/pose.hpp"
#include "dubravka/realizer/motion/body.hpp"
#include "dubravka/realizer/motion/face.hpp"
#include "dubravka/realizer/motion/gaze.hpp"
#include "dubravka/realizer/motion/gesture.hpp"
#include "dubravka/realizer/motion/head.hpp"
#include "dubravka/realizer/motion/rig.hpp"
#include "dubravka/realizer/realizer.hpp"

namespace dubravka::realizer::motion {

class MotionEngine {
 public:
  // The rig, lexicon and targets must outlive the engine.
  MotionEngine(const Rig& rig, const GestureLexicon& lexicon, const GazeTargets& targets);

  // Advances to time t (global seconds, nondecreasing) with the behaviours running now.
  const StandardPose& update(double t, const std::vector<ActiveBehaviour>& active);
  const StandardPose& pose() const { return pose_; }
  double time() const { return time_; }
  // The rig's pose plus the channels "gaze.yaw_deg" and "gaze.pitch_deg": where the eyes look in world
  // coordinates (yaw 0 = +z, positive toward +x; pitch positive up), for measuring gaze from the stream.
  void to_character_pose(CharacterPose& out) const;

  void set_emotion(Emotion e) { idle_.set_emotion(e); }
  void set_channel_source(ChannelSource source) { face_.set_source(std::move(source)); }
  void place(const glm::vec3& position, float heading_degrees) { locomotion_.place(position, heading_degrees); }
  void set_idle(bool on) { idle_on_ = on; }

  const Rig& rig() const { return rig_; }
  FaceController& face() { return face_; }
  GazeController& gaze() { return gaze_; }
  HeadController& head() { return head_; }
  GestureController& gestures() { return gestures_; }
  LocomotionController& locomotion() { return locomotion_; }
  IdleController& idle() { return idle_; }
  std::size_t behaviour_count() const { return behaviours_.size(); }

 private:
  const Rig& rig_;
  FaceController face_;
  GazeController gaze_;
  HeadController head_;
  GestureController gestures_;
  PostureController posture_;
  IdleController idle_;
  LocomotionController locomotion_;
  std::map<std::string, std::unique_ptr<Behaviour>> behaviours_;
  std::vector<Behaviour*> live_;
  std::uint64_t next_serial_ = 1;
  StandardPose pose_;
  double time_ = 0;
  bool idle_on_ = true;
};

// `dubravka bml realize --pose-out FILE --fps N [--rig PROFILE]`: one JSON line per frame, the
// CharacterPose (realizer.pose, readable by its from_json) plus "standard": the standard joints' local
// rotations [w, x, y, z] and "rig": the profile's character.
class PoseRecorder {
 public:
  // Throws RigError when the rig profile, its character or the lexicon cannot be read; std::runtime_error
  // when the output cannot be opened.
  PoseRecorder(const std::string& rig, const std::filesystem::path& out, double fps);
  // With the lexicon the caller already loaded (the one its planner takes gesture durations from).
  PoseRecorder(const std::string& rig, std::shared_ptr<const GestureLexicon> lexicon, const std::filesystem::path& out, double fps);
  double frame_time() const { return frame_ / fps_; }  // global seconds of the next frame
  void record(const std::vector<ActiveBehaviour>& active);  // writes the next frame and advances
  GazeTargets& targets() { return targets_; }
  long frames() const { return frame_; }
  // External face channels (lip sync) merged into every frame.
  void set_channel_source(ChannelSource source) { engine_->set_channel_source(std::move(source)); }

 private:
  Rig rig_;
  std::shared_ptr<const GestureLexicon> lexicon_;
  GazeTargets targets_;
  std::unique_ptr<MotionEngine> engine_;
  std::ofstream out_;
  std::string path_;
  double fps_;
  long frame_ = 0;
  CharacterPose scratch_;
};

// Adds the standard points of the kiosk to a registry: "user" straight ahead, "user.left" and
// "user.right" (the visitors on the character's left and right), "camera"; eye height, 1.8 m away.
void add_default_targets(GazeTargets& targets);

}  // namespace dubravka::realizer::motion
