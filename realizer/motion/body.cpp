#include "dubravka/realizer/motion/body.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "dubravka/realizer/motion/ik.hpp"

namespace dubravka::realizer::motion {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kStepTime = 0.5;  // one step; a stride (two steps) lasts 1 s as in the thesis
constexpr float kSidestepDistance = 1.2f;  // metres: shorter walks are taken facing the visitors
constexpr float kSidestepTurn = 30.0f;     // degrees the body turns toward such a walk's direction at most
constexpr double kSettleTime = 0.5;        // seconds to turn back after a walk cut short

glm::vec3 flat(glm::vec3 v) { return {v.x, 0, v.z}; }
glm::quat heading_rotation(float degrees) { return rot_y(degrees); }
float heading_to(const glm::vec3& from, const glm::vec3& to, float fallback) {
  glm::vec3 d = flat(to - from);
  return glm::length(d) < 1e-4f ? fallback : glm::degrees(std::atan2(d.x, d.z));
}
float wrap180(float a) {
  while (a > 180) a -= 360;
  while (a < -180) a += 360;
  return a;
}

PostureParams posture_of(const Behaviour& b) {
  PostureParams total;
  bool any = false;
  auto add = [&](const std::string& name) {
    if (auto p = posture_named(name)) {
      total += *p;
      any = true;
    }
  };
  add(b.attr("lexeme"));
  add(b.attr("stance"));
  for (const auto& [k, v] : b.attributes)
    if (k.rfind("pose:", 0) == 0) add(v);
  float amount = std::clamp(static_cast<float>(b.number("amount", 1.0)), 0.0f, 2.0f);
  return any ? total * amount : PostureParams{};
}

}  // namespace

PostureParams& PostureParams::operator+=(const PostureParams& o) {
  lean += o.lean;
  head += o.head;
  shoulders += o.shoulders;
  weight += o.weight;
  return *this;
}
PostureParams operator*(const PostureParams& p, float k) { return {p.lean * k, p.head * k, p.shoulders * k, p.weight * k}; }

std::optional<PostureParams> posture_named(std::string_view name) {
  static const std::map<std::string, PostureParams> table = {
      {"LEAN_FORWARD", {12, -4, 0, 0}}, {"LEAN_BACK", {-8, 3, 0, 0}},      {"WEIGHT_LEFT", {0, 0, 0, 1}},
      {"WEIGHT_RIGHT", {0, 0, 0, -1}},  {"SLUMP", {9, 10, -6, 0}},         {"UPRIGHT", {-3, -4, 2, 0}},
      {"PROUD", {-5, -7, 3, 0}},        {"NEUTRAL", {0, 0, 0, 0}},         {"STANDING", {0, 0, 0, 0}},
      {"SHRUG_SHOULDERS", {0, 0, 12, 0}}, {"ATTENTIVE", {6, -2, 1, 0}},
  };
  static const std::map<std::string, std::string> aliases = {
      {"LEANFORWARD", "LEAN_FORWARD"}, {"FORWARD", "LEAN_FORWARD"}, {"LEANBACK", "LEAN_BACK"},
      {"LEAN_BACKWARD", "LEAN_BACK"},  {"BACK", "LEAN_BACK"},       {"WEIGHT_SHIFT_LEFT", "WEIGHT_LEFT"},
      {"WEIGHT_SHIFT_RIGHT", "WEIGHT_RIGHT"}, {"LEFT", "WEIGHT_LEFT"}, {"RIGHT", "WEIGHT_RIGHT"},
      {"STAND", "STANDING"}, {"SLUMPED", "SLUMP"}};
  std::string key = upper(name);
  if (auto a = aliases.find(key); a != aliases.end()) key = a->second;
  auto it = table.find(key);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

PostureParams PostureController::evaluate(double t, std::vector<Behaviour*>& live, StandardPose& pose) {
  // The relaxed stand: arms down by the sides, elbows and fingers slightly bent.
  for (Side side : {Side::Left, Side::Right}) {
    float s = side_sign(side);
    const ArmJoints& arm = arm_joints(side);
    pose[arm.upper] = rot_z(-s * rig_.arm_down()) * rot_x(-4.0f);
    pose[arm.fore] = glm::angleAxis(glm::radians(rig_.elbow_bend()), glm::vec3(0, -s, 0));
    pose[arm.hand] = glm::angleAxis(glm::radians(8.0f), glm::vec3(0, -s, 0));
    static constexpr float curls[5] = {10, 12, 18, 24, 30};
    for (int f = 0; f < 5; ++f)
      for (int j = 0; j < 3; ++j) pose[arm.fingers[f][j]] = glm::angleAxis(glm::radians(curls[f]), glm::vec3(0, 0, -s));
  }
  PostureParams p;
  for (Behaviour* b : live) {
    if (t < b->start()) continue;
    if (b->type == BehaviourType::PostureShift) {
      if (!b->begun) {
        b->begun = true;
        float k = smoothstep01(progress(t, shift_start_, shift_end_));
        shift_from_ = shift_from_ * (1 - k);
        shift_from_ += shift_to_ * k;
        shift_to_ = posture_of(*b);
        shift_start_ = b->start();
        shift_end_ = std::max(b->end(), b->start() + 0.05);
      }
    } else if (b->type == BehaviourType::Posture) {
      b->begun = true;
      float e = std::min(smoothstep01(progress(t, b->start(), b->sync("ready", b->start()))),
                         1.0f - smoothstep01(progress(t, b->sync("relax", b->end()), b->end())));
      p += posture_of(*b) * (e * b->weight(t));
    }
  }
  float k = smoothstep01(progress(t, shift_start_, shift_end_));
  p += shift_from_ * (1 - k);
  p += shift_to_ * k;
  for (Joint j : {Joint::Spine, Joint::Spine1, Joint::Spine2}) pose[j] = rot_x(p.lean / 3.0f) * pose[j];
  pose[Joint::Head] = rot_x(p.head) * pose[Joint::Head];
  pose[Joint::LeftShoulder] = rot_z(p.shoulders) * pose[Joint::LeftShoulder];
  pose[Joint::RightShoulder] = rot_z(-p.shoulders) * pose[Joint::RightShoulder];
  // Weight on one leg: the pelvis tilts a little and the spine compensates to keep the head level.
  pose[Joint::Hips] = rot_z(-3.0f * p.weight) * pose[Joint::Hips];
  pose[Joint::Spine] = rot_z(3.0f * p.weight) * pose[Joint::Spine];
  return p;
}

float IdleController::next_random() {
  random_ = random_ * 1664525u + 1013904223u;  // deterministic: replays are identical
  return static_cast<float>(random_ >> 8) / static_cast<float>(1u << 24);
}

float IdleController::blink_rate() const { return 15.0f + 7.0f * std::clamp(emotion_.activation, -1.0f, 1.0f); }
float IdleController::breathing_rate() const { return 14.0f + 6.0f * std::clamp(emotion_.activation, -1.0f, 1.0f); }

PostureParams IdleController::evaluate(double t, StandardPose& pose) {
  double dt = last_t_ < 0 ? 0.0 : std::clamp(t - last_t_, 0.0, 0.5);
  last_t_ = t;
  float a = std::clamp(emotion_.activation, -1.0f, 1.0f), e = std::clamp(emotion_.evaluation, -1.0f, 1.0f);
  float r = std::hypot(a, e);
  if (r > 1) a /= r, e /= r;
  float speed = 1.0f + 0.45f * a;  // slower when passive, faster when active
  breath_phase_ += kTwoPi * breathing_rate() / 60.0 * dt;
  drift_phase_ += kTwoPi * 0.11 * speed * dt;
  shift_phase_ += kTwoPi * 0.045 * speed * dt;
  float depth = 1.0f + 0.35f * a;
  float breath = static_cast<float>(std::sin(breath_phase_));
  pose[Joint::Spine1] = rot_x(-0.6f * depth * breath) * pose[Joint::Spine1];
  pose[Joint::Spine2] = rot_x(-0.5f * depth * breath) * pose[Joint::Spine2];
  pose[Joint::LeftShoulder] = rot_z(0.8f * depth * breath) * pose[Joint::LeftShoulder];
  pose[Joint::RightShoulder] = rot_z(-0.8f * depth * breath) * pose[Joint::RightShoulder];
  // Mood posture, continuous over the disc: negative and passive lower the head and shoulders and slump.
  float mood = 0.55f * e + 0.45f * a;
  float drift = 1.0f + 0.6f * a;
  float yaw = drift * 1.8f * static_cast<float>(std::sin(drift_phase_) + 0.5 * std::sin(2.3 * drift_phase_ + 1.0));
  float pitch = drift * 1.0f * static_cast<float>(std::sin(1.7 * drift_phase_ + 0.4));
  pose[Joint::Head] = rot_y(yaw) * rot_x(-5.0f * mood + pitch) * pose[Joint::Head];
  pose[Joint::Neck] = rot_x(-2.0f * mood) * pose[Joint::Neck];
  pose[Joint::Spine2] = rot_x(-3.0f * mood) * pose[Joint::Spine2];
  pose[Joint::LeftShoulder] = rot_z(3.0f * mood) * pose[Joint::LeftShoulder];
  pose[Joint::RightShoulder] = rot_z(-3.0f * mood) * pose[Joint::RightShoulder];
  // Blinks at a rate that rises with activation, with deterministic jitter.
  if (t >= next_blink_) {
    face_.blink(t, 0.12f + 0.06f * (1 - (a + 1) / 2));
    float mean = 60.0f / blink_rate();
    next_blink_ = t + mean * (0.5f + next_random());
  }
  // Slow weight shifts from foot to foot, larger and more frequent when active.
  PostureParams p;
  p.weight = 0.35f * (1.0f + 0.3f * a) * static_cast<float>(std::sin(shift_phase_));
  return p;
}

void LocomotionController::place(const glm::vec3& position, float heading_degrees) {
  position_ = position;
  heading_ = heading_degrees;
  feet_placed_ = false;
  walk_.reset();
}

glm::vec3 LocomotionController::foot_home(Side side, const glm::vec3& root, float heading) const {
  glm::vec3 rest = rig_.rest_position(leg_joints(side).foot);
  return root + heading_rotation(heading) * glm::vec3(rest.x, 0, rest.z);
}

glm::vec3 LocomotionController::walk_position(const Walk& w, double t) const {
  // Trapezoidal speed: accelerate until ready, cruise, decelerate from relax.
  double a = w.ready - w.start, c = w.relax - w.ready, d = w.end - w.relax;
  double total = 0.5 * a + c + 0.5 * d;
  if (total <= 0) return w.to;
  double s;
  if (t <= w.start) s = 0;
  else if (t < w.ready) s = 0.5 * (t - w.start) * (t - w.start) / std::max(a, 1e-6);
  else if (t < w.relax) s = 0.5 * a + (t - w.ready);
  else if (t < w.end) {
    double u = t - w.relax;
    s = 0.5 * a + c + u - 0.5 * u * u / std::max(d, 1e-6);
  } else s = total;
  return w.from + (w.to - w.from) * static_cast<float>(s / total);
}

float LocomotionController::walk_heading(const Walk& w, double t) const {
  float turn_in = smoothstep01(progress(t, w.start, w.start + 0.4));
  float h = w.from_heading + wrap180(w.walk_heading - w.from_heading) * turn_in;
  float turn_out = smoothstep01(progress(t, w.relax, w.end));
  return h + wrap180(w.end_heading - h) * turn_out;
}

void LocomotionController::begin(Behaviour& b, double t) {
  (void)t;
  settle_.reset();
  Walk w;
  w.serial = b.serial;
  w.from = position_;
  glm::vec3 target;
  std::string text = b.attr("target");
  if (parse_vec3(text, target)) w.to = {target.x, position_.y, target.z};
  else if (auto p = targets_.get(text)) w.to = {p->x, position_.y, p->z};
  else w.to = position_ + heading_rotation(heading_) * glm::vec3(0, 0, 2.0f);
  w.from_heading = heading_;
  w.walk_heading = heading_to(w.from, w.to, heading_);
  std::string facing = b.upper_attr("facing", "FRONT");
  float face = 0;
  if (facing == "LEFT") face = 90;
  else if (facing == "RIGHT") face = -90;
  else if (facing == "BACK") face = 180;
  else if (facing != "FRONT") face = static_cast<float>(b.number("facing", 0));
  w.end_heading = face;
  // A step or two to the side (toward a visitor, between them) is taken still facing them, as a guide
  // sidesteps; only a longer walk turns the body into its direction (a profile on the screen).
  const glm::vec3 way = w.to - w.from;
  if (std::hypot(way.x, way.z) < kSidestepDistance)
    w.walk_heading = face + std::clamp(wrap180(w.walk_heading - face), -kSidestepTurn, kSidestepTurn);
  w.start = b.start();
  w.end = std::max(b.end(), w.start + 0.1);
  w.ready = std::clamp(b.sync("ready", w.start + 0.25), w.start, w.end);
  w.relax = std::clamp(b.sync("relax", w.end - 0.25), w.ready, w.end);
  w.steps = std::max(1, static_cast<int>(std::ceil((w.end - w.start) / kStepTime)));
  w.plant_from = feet_;
  w.plant_to = feet_;
  walk_ = w;
}

void LocomotionController::evaluate(double t, std::vector<Behaviour*>& live, const PostureParams& weight, StandardPose& pose) {
  if (!feet_placed_) {
    feet_ = {foot_home(Side::Left, position_, heading_), foot_home(Side::Right, position_, heading_)};
    feet_placed_ = true;
  }
  for (Behaviour* b : live)
    if (b->type == BehaviourType::Locomotion && !b->begun && t >= b->start()) {
      b->begun = true;
      begin(*b, t);
    }
  float bob = 0, swing = 0;
  if (walk_) {
    Walk& w = *walk_;
    bool alive = false;
    for (Behaviour* b : live)
      if (b->serial == w.serial && b->cut < 0) alive = true;
    double step_time = (w.end - w.start) / w.steps;
    if (!alive && t < w.end) {  // interrupted: stop where we are, feet come home with the next step
      w.to = walk_position(w, t);
      w.end = t;
      settle_ = Settle{t, walk_heading(w, t), w.end_heading};
    }
    double tc = std::min(t, w.end);
    position_ = walk_position(w, tc);
    heading_ = walk_heading(w, tc);
    // Footsteps: step k moves one foot (alternating) from its plant to the next; the other stays put.
    int k = std::clamp(static_cast<int>((tc - w.start) / step_time), 0, w.steps - 1);
    if (k != w.step) {
      if (w.step >= 0) feet_ = w.plant_to;
      w.step = k;
      w.plant_from = feet_;
      w.plant_to = feet_;
      int moving = k % 2 == 0 ? 0 : 1;  // left first
      double land = std::min(w.start + (k + 1) * step_time + 0.5 * step_time, w.end);
      if (k == w.steps - 1) land = w.end;
      glm::vec3 root_then = walk_position(w, land);
      float heading_then = walk_heading(w, land);
      w.plant_to[moving] = foot_home(moving == 0 ? Side::Left : Side::Right, root_then, heading_then);
      if (k == w.steps - 1) w.plant_to[1 - moving] = foot_home(moving == 0 ? Side::Right : Side::Left, root_then, heading_then);
    }
    float u = progress(tc, w.start + k * step_time, w.start + (k + 1) * step_time);
    for (int f = 0; f < 2; ++f) {
      glm::vec3 a = w.plant_from[f], b = w.plant_to[f];
      feet_[f] = a + (b - a) * min_jerk(u);
      if (glm::distance(a, b) > 1e-4f) feet_[f].y += 0.08f * rig_.measures().leg * std::sin(3.14159265f * u);
    }
    float walking = std::min(progress(t, w.start, w.ready), 1.0f - progress(t, w.relax, w.end));
    bob = walking * 0.025f * rig_.measures().leg * (0.5f - 0.5f * std::cos(static_cast<float>(kTwoPi) * u));
    swing = walking * (k % 2 == 0 ? 1.0f : -1.0f) * std::sin(3.14159265f * u);
    if (t >= w.end) {
      feet_ = w.plant_to;
      walk_.reset();
    }
  }
  if (!walk_ && settle_) {
    const float u = smoothstep01(progress(t, settle_->start, settle_->start + kSettleTime));
    heading_ = settle_->from + wrap180(settle_->to - settle_->from) * u;
    feet_ = {foot_home(Side::Left, position_, heading_), foot_home(Side::Right, position_, heading_)};
    if (u >= 1.0f) settle_.reset();
  }
  // Root: the walk's position, the pelvis shifted over the weight-bearing foot and lowered in the gait.
  glm::quat heading = heading_rotation(heading_);
  float lateral = 0.35f * rig_.measures().shoulder_width * 0.25f * std::clamp(weight.weight, -1.0f, 1.0f);
  pose.root_rotation = heading;
  pose.root_position = position_ + heading * glm::vec3(lateral, -bob - 0.01f * rig_.measures().leg, 0);
  // Legs reach the planted feet.
  for (Side side : {Side::Left, Side::Right}) {
    const LegJoints& leg = leg_joints(side);
    glm::vec3 world_foot = feet_[side == Side::Left ? 0 : 1];
    glm::vec3 ankle = glm::inverse(pose.root_rotation) * (world_foot - pose.root_position);
    ankle.y += rig_.rest_position(leg.foot).y;
    solve_leg(rig_, side, ankle, glm::vec3(0, 0, 1), pose);
  }
  // Arms swing against the legs.
  pose[Joint::LeftUpperArm] = rot_x(-10.0f * swing) * pose[Joint::LeftUpperArm];
  pose[Joint::RightUpperArm] = rot_x(10.0f * swing) * pose[Joint::RightUpperArm];
}

}  // namespace dubravka::realizer::motion
