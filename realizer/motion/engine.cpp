#include "dubravka/realizer/motion/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace dubravka::realizer::motion {
namespace {

bool animated(BehaviourType type) {
  switch (type) {
    case BehaviourType::Gesture: case BehaviourType::Pointing: case BehaviourType::Head:
    case BehaviourType::HeadDirectionShift: case BehaviourType::Gaze: case BehaviourType::GazeShift:
    case BehaviourType::Face: case BehaviourType::FaceLexeme: case BehaviourType::FaceShift:
    case BehaviourType::FaceFacs: case BehaviourType::Posture: case BehaviourType::PostureShift:
    case BehaviourType::Locomotion: return true;
    default: return false;
  }
}

}  // namespace

MotionEngine::MotionEngine(const Rig& rig, const GestureLexicon& lexicon, const GazeTargets& targets)
    : rig_(rig),
      gaze_(rig, targets, face_),
      gestures_(rig, lexicon, targets),
      posture_(rig),
      idle_(rig, face_),
      locomotion_(rig, targets) {}

const StandardPose& MotionEngine::update(double t, const std::vector<ActiveBehaviour>& active) {
  time_ = t;
  for (auto& [key, b] : behaviours_) b->seen = false;
  for (const ActiveBehaviour& a : active) {
    if (!animated(a.type)) continue;
    std::string key = a.block + ":" + a.id;
    auto& slot = behaviours_[key];
    if (!slot) {
      slot = std::make_unique<Behaviour>();
      slot->key = key;
      slot->serial = next_serial_++;
      slot->type = a.type;
      slot->attributes = a.attributes;
    }
    if (slot->cut < 0) slot->syncs = a.syncs;  // pauses move the remaining sync points
    slot->seen = true;
  }
  for (auto& [key, b] : behaviours_)
    if (!b->seen && b->cut < 0 && t < b->end() - 1e-6) b->cut = t;  // stopped before its end
  live_.clear();
  for (auto& [key, b] : behaviours_) live_.push_back(b.get());
  std::sort(live_.begin(), live_.end(), [](Behaviour* a, Behaviour* b) { return a->serial < b->serial; });

  pose_ = StandardPose();
  PostureParams weight = posture_.evaluate(t, live_, pose_);
  if (idle_on_) weight += idle_.evaluate(t, pose_);
  locomotion_.evaluate(t, live_, weight, pose_);
  gestures_.evaluate(t, live_, pose_.root_position, pose_.root_rotation, pose_);
  gaze_.evaluate(t, live_, pose_.root_position, pose_.root_rotation, pose_);
  head_.evaluate(t, live_, pose_);
  face_.evaluate(t, live_, pose_.channels);

  for (auto it = behaviours_.begin(); it != behaviours_.end();) {
    if (it->second->finished(t) && !it->second->seen) it = behaviours_.erase(it);
    else ++it;
  }
  return pose_;
}

void MotionEngine::to_character_pose(CharacterPose& out) const {
  rig_.to_character_pose(pose_, time_, out);
  const glm::vec3 forward = pose_.root_rotation * glm::vec3(0.0f, 0.0f, 1.0f);
  const float heading = glm::degrees(std::atan2(forward.x, forward.z));
  const GazeAngles g = gaze_.gaze();  // character space: yaw toward her left (+x at rest), pitch down
  float yaw = heading + g.yaw;
  while (yaw > 180.0f) yaw -= 360.0f;
  while (yaw <= -180.0f) yaw += 360.0f;
  out.channels.push_back({"gaze.yaw_deg", yaw});
  out.channels.push_back({"gaze.pitch_deg", -g.pitch});
}

void add_default_targets(GazeTargets& targets) {
  targets.set("user", {0.0f, 1.65f, 1.8f});
  targets.set("user.left", {0.9f, 1.65f, 1.6f});
  targets.set("user.right", {-0.9f, 1.65f, 1.6f});
  targets.set("camera", {0.0f, 1.7f, 2.5f});
}

PoseRecorder::PoseRecorder(const std::string& rig, const std::filesystem::path& out, double fps)
    : PoseRecorder(rig, std::make_shared<const GestureLexicon>(GestureLexicon::load(GestureLexicon::default_path())), out, fps) {}

PoseRecorder::PoseRecorder(const std::string& rig, std::shared_ptr<const GestureLexicon> lexicon, const std::filesystem::path& out, double fps)
    : rig_(Rig::load(Rig::profile_path(rig))), lexicon_(std::move(lexicon)), path_(out.string()), fps_(fps > 0 ? fps : 30.0) {
  add_default_targets(targets_);
  engine_ = std::make_unique<MotionEngine>(rig_, *lexicon_, targets_);
  out_.open(out, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path_ + ": cannot open for writing");
}

void PoseRecorder::record(const std::vector<ActiveBehaviour>& active) {
  double t = frame_time();
  const StandardPose& pose = engine_->update(t, active);
  engine_->to_character_pose(scratch_);
  nlohmann::json line = scratch_;
  auto standard = nlohmann::json::object();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const glm::quat& q = pose.rotation[j];
    if (engine_->rig().has(static_cast<Joint>(j)))
      standard[std::string(joint_name(static_cast<Joint>(j)))] = nlohmann::json::array({q.w, q.x, q.y, q.z});
  }
  line["standard"] = std::move(standard);
  line["rig"] = engine_->rig().character();
  out_ << line.dump() << '\n';
  if (!out_) throw std::runtime_error(path_ + ": write failed");
  ++frame_;
}

}  // namespace dubravka::realizer::motion
