#include "dubravka/realizer/motion/gaze.hpp"

#include <algorithm>
#include <cmath>

namespace dubravka::realizer::motion {
namespace {

constexpr float kHeadThreshold = 15.0f;  // thesis: beyond +/-15 degrees the head follows
constexpr float kEyeYawLimit = 40.0f, kEyePitchLimit = 30.0f;
constexpr float kBlinkAmplitude = 25.0f;

float saccade_duration(float amplitude) { return 0.021f + 0.0022f * amplitude; }  // main sequence, s

GazeAngles direction_word(const std::string& word, float amount) {
  GazeAngles a;
  if (word.find("LEFT") != std::string::npos) a.yaw = amount;
  if (word.find("RIGHT") != std::string::npos) a.yaw = -amount;
  if (word.find("UP") != std::string::npos) a.pitch = -amount;
  if (word.find("DOWN") != std::string::npos) a.pitch = amount;
  return a;
}

float amplitude_between(const GazeAngles& a, const GazeAngles& b) { return std::hypot(a.yaw - b.yaw, a.pitch - b.pitch); }

GazeAngles lerp(const GazeAngles& a, const GazeAngles& b, float s) {
  return {a.yaw + (b.yaw - a.yaw) * s, a.pitch + (b.pitch - a.pitch) * s};
}

float follow(float angle, float threshold) {
  return angle > threshold ? angle - threshold : angle < -threshold ? angle + threshold : 0.0f;
}

}  // namespace

void GazeTargets::set(const std::string& name, const glm::vec3& p) {
  std::lock_guard lock(mutex_);
  points_[name] = p;
}
bool GazeTargets::remove(const std::string& name) {
  std::lock_guard lock(mutex_);
  return points_.erase(name) > 0;
}
std::optional<glm::vec3> GazeTargets::get(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = points_.find(name);
  if (it == points_.end()) return std::nullopt;
  return it->second;
}
std::vector<std::string> GazeTargets::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> n;
  for (auto& [k, v] : points_) n.push_back(k);
  return n;
}

float head_share(float amplitude, const std::string& influence) {
  if (influence == "EYES") return 0;
  return follow(amplitude, kHeadThreshold);
}

GazeController::Target GazeController::resolve(const Behaviour& b) const {
  Target target;
  std::string text = b.attr("target");
  glm::vec3 p;
  float offset = static_cast<float>(b.number("offsetAngle", 0));
  std::string offset_dir = b.upper_attr("offsetDirection", "RIGHT");
  if (parse_vec3(text, p)) {
    target.has_point = true;
    target.point = p;
  } else if (!text.empty() && (targets_.get(text) || text.find('.') != std::string::npos)) {
    target.name = text;  // may appear in the registry later
  } else {
    std::string word = upper(text);
    if (word == "LEFT" || word == "RIGHT" || word == "UP" || word == "DOWN" || word == "UPLEFT" || word == "UPRIGHT" ||
        word == "DOWNLEFT" || word == "DOWNRIGHT") {
      target.fixed = direction_word(word, offset != 0 ? std::abs(offset) : 20.0f);
      offset = 0;
    } else if (!text.empty()) {
      target.name = text;
    }
  }
  target.offset = direction_word(offset_dir, offset);
  return target;
}

GazeAngles GazeController::angles_of(const Target& target, const glm::vec3& root_position, const glm::quat& root_rotation) const {
  GazeAngles a = target.fixed;
  std::optional<glm::vec3> point;
  if (target.has_point) point = target.point;
  else if (!target.name.empty()) point = targets_.get(target.name);
  if (point) {
    glm::vec3 local = glm::inverse(root_rotation) * (*point - root_position);
    glm::vec3 v = local - (rig_.rest_position(Joint::Head) + rig_.eye_centre_offset());
    if (glm::length(v) > 1e-4f) {
      a.yaw = glm::degrees(std::atan2(v.x, v.z));
      a.pitch = -glm::degrees(std::atan2(v.y, std::hypot(v.x, v.z)));
    }
  }
  a.yaw += target.offset.yaw;
  a.pitch += target.offset.pitch;
  a.yaw = std::clamp(a.yaw, -150.0f, 150.0f);
  a.pitch = std::clamp(a.pitch, -60.0f, 60.0f);
  return a;
}

void GazeController::evaluate(double t, std::vector<Behaviour*>& live, const glm::vec3& root_position,
                              const glm::quat& root_rotation, StandardPose& pose) {
  double dt = last_t_ < 0 ? 0.0 : std::clamp(t - last_t_, 0.0, 0.5);
  last_t_ = t;
  bool has_eyes = rig_.has(Joint::LeftEye) || rig_.has(Joint::RightEye);

  Behaviour* active = nullptr;
  for (Behaviour* b : live) {
    if (b->type != BehaviourType::Gaze && b->type != BehaviourType::GazeShift) continue;
    if (t < b->start()) continue;
    if (!b->begun) {
      b->begun = true;
      b->from = {gaze_.yaw, gaze_.pitch, head_.yaw, head_.pitch};
      Target target = resolve(*b);
      if (b->type == BehaviourType::GazeShift) default_ = target;
      GazeAngles to = angles_of(target, root_position, root_rotation);
      if (amplitude_between(to, gaze_) > kBlinkAmplitude) face_.blink(b->start(), 0.15);
    }
    if (b->cut >= 0 || t > b->end()) continue;
    if (!active || b->start() >= active->start()) active = b;
  }

  GazeAngles deflt = angles_of(default_, root_position, root_rotation);
  auto head_for = [&](const GazeAngles& g, const std::string& influence) {
    if (!has_eyes) return g;
    return GazeAngles{head_share(g.yaw, influence), 0.6f * follow(g.pitch, 10.0f) * (influence == "EYES" ? 0.0f : 1.0f)};
  };
  std::string influence = active ? active->upper_attr("influence") : std::string();
  if (active) {
    GazeAngles from_gaze{active->from.x, active->from.y}, from_head{active->from.z, active->from.w};
    GazeAngles target = angles_of(resolve(*active), root_position, root_rotation);
    GazeAngles target_head = head_for(target, influence);
    double start = active->start();
    double ready = active->type == BehaviourType::Gaze ? active->sync("ready", active->end()) : active->end();
    float amplitude = amplitude_between(from_gaze, target);
    double eye_start = std::max(start, ready - saccade_duration(amplitude));
    double head_time = std::max(ready - start, 0.2 + amplitude_between(from_head, target_head) / 150.0);
    if (active->type == BehaviourType::Gaze) head_time = std::min(head_time, std::max(active->sync("relax", ready) - start, ready - start));
    GazeAngles g = lerp(from_gaze, target, min_jerk(progress(t, eye_start, ready)));
    GazeAngles h = lerp(from_head, target_head, min_jerk(progress(t, start, start + head_time)));
    if (active->type == BehaviourType::Gaze) {
      double relax = active->sync("relax", active->end()), end = active->end();
      if (t > relax) {
        GazeAngles h_relax = lerp(from_head, target_head, min_jerk(progress(relax, start, start + head_time)));
        float s = min_jerk(progress(t, relax, end));
        g = lerp(target, deflt, s);
        h = lerp(h_relax, head_for(deflt, ""), s);
      }
    }
    gaze_ = g;
    head_ = h;
  } else {
    // No gaze behaviour (none, finished or interrupted): settle smoothly on the default.
    float ke = 1.0f - std::exp(static_cast<float>(-dt / 0.08)), kh = 1.0f - std::exp(static_cast<float>(-dt / 0.25));
    GazeAngles dh = head_for(deflt, "");
    gaze_ = lerp(gaze_, deflt, ke);
    head_ = lerp(head_, dh, kh);
  }

  // The spine helps with influence TORSO / WAIST, and always with very large turns.
  bool torso = influence == "TORSO" || influence == "WAIST" || influence == "WHOLE" || std::abs(head_.yaw) > 70.0f;
  float torso_yaw = torso ? 0.3f * head_.yaw : 0.0f;
  torso_ = {torso_yaw, 0};
  float head_yaw = std::clamp(head_.yaw - torso_yaw, -75.0f, 75.0f), head_pitch = std::clamp(head_.pitch, -45.0f, 45.0f);
  for (Joint j : {Joint::Spine, Joint::Spine1, Joint::Spine2}) pose[j] = rot_y(torso_yaw / 3.0f) * pose[j];
  pose[Joint::Neck] = rot_y(0.35f * head_yaw) * rot_x(0.35f * head_pitch) * pose[Joint::Neck];
  pose[Joint::Head] = rot_y(0.65f * head_yaw) * rot_x(0.65f * head_pitch) * pose[Joint::Head];
  float eye_yaw = std::clamp(gaze_.yaw - head_yaw - torso_yaw, -kEyeYawLimit, kEyeYawLimit);
  float eye_pitch = std::clamp(gaze_.pitch - head_pitch, -kEyePitchLimit, kEyePitchLimit);
  glm::quat eyes = rot_y(eye_yaw) * rot_x(eye_pitch);
  pose[Joint::LeftEye] = eyes * pose[Joint::LeftEye];
  pose[Joint::RightEye] = eyes * pose[Joint::RightEye];
}

}  // namespace dubravka::realizer::motion
