#include "dubravka/realizer/motion/gesture.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace dubravka::realizer::motion {
namespace {

constexpr float kPi = 3.14159265f;

// Direction words in the body frame: x outward from the hand's side, y up, z forward.
glm::vec3 body_direction(const std::string& words) {
  glm::vec3 v(0.0f);
  std::istringstream in(upper(words));
  std::string w;
  while (in >> w) {
    if (w == "UP" || w == "UPWARD") v.y += 1;
    else if (w == "DOWN" || w == "DOWNWARD") v.y -= 1;
    else if (w == "FORWARD" || w == "FRONT" || w == "AWAY") v.z += 1;
    else if (w == "BACKWARD" || w == "BACK" || w == "TOWARD") v.z -= 1;
    else if (w == "OUTWARD" || w == "OUT") v.x += 1;
    else if (w == "INWARD" || w == "IN" || w == "ACROSS") v.x -= 1;
    else if (w == "UPLEFT" || w == "UPRIGHT") v.y += 1;
    else if (w == "DOWNLEFT" || w == "DOWNRIGHT") v.y -= 1;
  }
  return v;
}
// LEFT / RIGHT are the character's, so they depend on the hand: returned separately in character x.
float character_lateral(const std::string& words) {
  std::string u = upper(words);
  float x = 0;
  if (u.find("LEFT") != std::string::npos) x += 1;
  if (u.find("RIGHT") != std::string::npos && u.find("UPRIGHT") == std::string::npos) x -= 1;
  if (u.find("UPRIGHT") != std::string::npos || u.find("DOWNRIGHT") != std::string::npos) x -= 1;
  return x;
}

glm::vec3 to_character(const glm::vec3& body, float s) { return {body.x * s, body.y, body.z}; }

glm::vec3 direction_of(const std::string& words, float s, const glm::vec3& fallback) {
  glm::vec3 v = to_character(body_direction(words), s);
  v.x += character_lateral(words);
  return glm::length(v) > 1e-5f ? glm::normalize(v) : fallback;
}

float amplitude_word(const std::string& text, float fallback) {
  std::string u = upper(text);
  if (u.empty()) return fallback;
  if (u == "EXTRA_LARGE" || u == "XL" || u == "EXTRALARGE") return 1.6f;
  if (u == "LARGE" || u == "BIG") return 1.3f;
  if (u == "NORMAL" || u == "MEDIUM") return 1.0f;
  if (u == "SHORT" || u == "SMALL") return 0.6f;
  char* end = nullptr;
  float v = std::strtof(text.c_str(), &end);
  return end && *end == 0 && std::isfinite(v) ? std::clamp(v, 0.0f, 3.0f) : fallback;
}

}  // namespace


GestureChoice choose_gesture(const GestureLexicon& lexicon, const Behaviour& b) {
  GestureChoice c;
  bool pointing = b.type == BehaviourType::Pointing;
  std::string lexeme = pointing ? "POINT" : b.upper_attr("lexeme", "BEAT");
  c.type = lexicon.find(lexeme);
  if (!c.type) c.type = lexicon.find(pointing ? "POINT" : "GENERIC");
  if (c.type) c.effective = *c.type;
  GestureType& g = c.effective;
  // A variation by name, or one picked by the behaviour's id so repeated gestures differ.
  std::string variant = b.attr("variant", b.attr("variation"));
  const GestureVariation* var = nullptr;
  for (const GestureVariation& v : g.variations)
    if (upper(v.name) == upper(variant)) var = &v;
  if (!var && variant.empty() && !g.variations.empty() && b.attr("amplitude").empty()) {
    std::size_t h = std::hash<std::string>{}(b.key) % (g.variations.size() + 1);
    if (h > 0) var = &g.variations[h - 1];
  }
  float amplitude = 1.0f;
  if (var) {
    amplitude = var->amplitude;
    g.pose.offset += var->shift;
    if (g.other) g.other->offset += var->shift;
    if (!var->hands.empty()) g.hands = var->hands;
    if (var->cycles > 0) g.cycles = var->cycles;
  }
  // BML attributes override the entry (procedural synthesis).
  amplitude *= amplitude_word(b.attr("amplitude"), 1.0f);
  std::string power = b.upper_attr("power");
  if (power == "FORCEFUL" || power == "STRONG") amplitude *= 1.25f;
  if (power == "WEAK") amplitude *= 0.7f;
  g.amplitude *= amplitude;
  std::string location = b.upper_attr("handLocation");
  if (!location.empty()) {
    // [High | Center | Low] [Center | Inward | Outward] [Contact | Near | Far], relative to the shoulder.
    glm::vec3 o(-0.15f, -0.45f, 0.4f);
    if (location.find("HIGH") != std::string::npos) o.y = 0.0f;
    if (location.find("LOW") != std::string::npos) o.y = -0.7f;
    if (location.find("INWARD") != std::string::npos) o.x = -0.45f;
    if (location.find("OUTWARD") != std::string::npos) o.x = 0.3f;
    if (location.find("CONTACT") != std::string::npos) o.z = 0.05f;
    if (location.find("FAR") != std::string::npos) o.z = 0.7f;
    g.pose.anchor = "shoulder";
    g.pose.offset = o;
  }
  std::string palm = b.upper_attr("palmOrientation");
  if (!palm.empty()) g.pose.palm = palm;
  std::string shape = b.upper_attr("handShape");
  if (!shape.empty() && hand_shape(shape)) g.pose.shape = shape;
  std::string fingers = b.upper_attr("fingerDirection");
  if (!fingers.empty()) g.pose.fingers = fingers;
  std::string dir = b.upper_attr("movementDirection");
  if (!dir.empty()) g.stroke_direction = dir;
  std::string trajectory = b.upper_attr("trajectory");
  if (!trajectory.empty()) g.trajectory = trajectory;
  std::string mode = b.upper_attr("mode");
  if (mode == "LEFT_HAND") g.hands = "left";
  else if (mode == "RIGHT_HAND") g.hands = "right";
  else if (mode == "BOTH_HANDS") g.hands = "both";
  c.left = g.hands == "left" || g.hands == "both";
  c.right = g.hands == "right" || g.hands == "both";
  return c;
}

void GestureController::evaluate(double t, std::vector<Behaviour*>& live, const glm::vec3& root_position,
                                 const glm::quat& root_rotation, StandardPose& pose) {
  has_target_ = {false, false};
  std::vector<Behaviour*> gestures;
  for (Behaviour* b : live)
    if ((b->type == BehaviourType::Gesture || b->type == BehaviourType::Pointing) && t >= b->start()) gestures.push_back(b);
  std::stable_sort(gestures.begin(), gestures.end(), [](Behaviour* a, Behaviour* b) { return a->start() < b->start(); });
  const BodyMeasures& m = rig_.measures();
  for (Behaviour* b : gestures) {
    b->begun = true;
    GestureChoice choice = choose_gesture(lexicon_, *b);
    if (!choice.type) continue;
    const GestureType& g = choice.effective;
    double start = b->start();
    auto at = [&](const char* name, std::size_t k) { return b->sync(name, start + g.phases[k]); };
    double ready = at("ready", 0), ss = at("strokeStart", 1), st = at("stroke", 2), se = at("strokeEnd", 3);
    double relax = at("relax", 4), end = b->end();
    float w = std::min(min_jerk(progress(t, start, ready)), 1.0f - min_jerk(progress(t, relax, end))) * b->weight(t);
    if (w <= 0) continue;

    // Body involvement first: the arms are placed relative to the moved chest.
    if (g.spine != 0 || g.shoulders != 0 || g.head != 0) {
      float e = keyed({{start, 0.0f}, {st, 1.0f}, {std::max(se, st), 1.0f}, {std::max(relax, se), 1.0f}, {end, 0.0f}}, t) * b->weight(t);
      for (Joint j : {Joint::Spine, Joint::Spine1, Joint::Spine2}) pose[j] = rot_x(e * g.spine / 3.0f) * pose[j];
      pose[Joint::LeftShoulder] = rot_z(e * g.shoulders) * pose[Joint::LeftShoulder];
      pose[Joint::RightShoulder] = rot_z(-e * g.shoulders) * pose[Joint::RightShoulder];
      pose[Joint::Head] = rot_x(e * g.head) * pose[Joint::Head];
    }
    std::array<glm::vec3, kJointCount> pos;
    std::array<glm::quat, kJointCount> rot;
    rig_.forward(pose, pos, rot);
    std::vector<PosedCapsule> capsules = posed_capsules(rig_, pos, rot);
    glm::quat chest = rot[index(Joint::Spine2)];
    glm::quat head = rot[index(Joint::Head)];

    // Stroke progress: peak velocity exactly on each stroke point.
    float sharp = upper(b->attr("power")) == "FORCEFUL" ? 3.0f : upper(b->attr("power")) == "WEAK" ? 1.6f : 2.0f;
    std::vector<double> strokes;
    for (int k = 2; k < 1000; ++k) {
      double tk = b->sync("stroke:" + std::to_string(k), -1);
      if (tk < 0) break;
      strokes.push_back(tk);
    }
    float s;
    bool oscillating = g.trajectory == "WAVE" || g.trajectory == "CIRCULAR" || g.trajectory == "ZIGZAG";
    if (oscillating || g.trajectory == "NONE") {
      s = static_cast<float>(progress(t, ss, se));
    } else if (!strokes.empty()) {
      double period = strokes.front() - st;
      double first = st - period / 4, last = strokes.back() + period / 4;
      s = t <= first ? 0.0f : t >= last ? 1.0f : 0.5f + 0.5f * static_cast<float>(std::sin(2 * kPi * (t - st) / period));
    } else if (t < st) {
      s = 0.5f * std::pow(progress(t, ss, st), sharp);
    } else {
      s = 1.0f - 0.5f * std::pow(1.0f - progress(t, st, se), sharp);
    }

    for (Side side : {Side::Left, Side::Right}) {
      if ((side == Side::Left && !choice.left) || (side == Side::Right && !choice.right)) continue;
      float sg = side_sign(side);
      const ArmJoints& arm = arm_joints(side);
      Side other_side = side == Side::Left ? Side::Right : Side::Left;
      bool dominant = (side == Side::Right) == (g.hands != "left");
      const HandPlacement& hp = (!dominant && g.other) ? *g.other : g.pose;
      auto anchor = [&](const std::string& name) -> glm::vec3 {
        glm::vec3 eyes = pos[index(Joint::Head)] + head * rig_.eye_centre_offset();
        const ArmJoints& other = arm_joints(other_side);
        if (name == "chest" || name == "heart") {
          glm::vec3 c = pos[index(Joint::Spine2)];
          return name == "heart" ? c + chest * glm::vec3(0.22f * m.shoulder_width, 0, 0) : c;
        }
        if (name == "belly") return pos[index(Joint::Spine)];
        if (name == "hips") return pos[index(Joint::Hips)];
        if (name == "head") return 0.5f * (pos[index(Joint::Head)] + eyes);
        if (name == "mouth") return eyes + head * glm::vec3(0, -0.11f * m.arm, 0);
        if (name == "chin") return eyes + head * glm::vec3(0, -0.17f * m.arm, 0);
        if (name == "forehead") return eyes + head * glm::vec3(0, 0.08f * m.arm, 0);
        if (name == "ear") return 0.5f * (pos[index(Joint::Head)] + eyes) + head * glm::vec3(sg * 0.12f * m.arm, 0, 0);
        if (name == "other_arm") return 0.5f * (pos[index(other.upper)] + pos[index(other.fore)]);
        if (name == "other_shoulder") return pos[index(other.upper)];
        return pos[index(arm.upper)];
      };
      bool head_anchor = hp.anchor == "head" || hp.anchor == "mouth" || hp.anchor == "forehead" || hp.anchor == "ear" || hp.anchor == "chin";
      glm::quat frame = head_anchor ? head : chest;
      glm::vec3 p0 = anchor(hp.anchor) + frame * to_character(hp.offset * m.arm, sg);
      glm::vec3 fingers = chest * direction_of(hp.fingers, sg, glm::vec3(0, 0, 1));
      glm::vec3 palm = chest * direction_of(hp.palm, sg, glm::vec3(-sg, 0, 0));
      bool alternate = g.two_handed == "alternate" && !dominant;

      glm::vec3 target = p0;
      if (b->type == BehaviourType::Pointing || upper(g.name) == "POINT") {
        // Along the ray from the shoulder to the target.
        glm::vec3 shoulder = pos[index(arm.upper)];
        glm::vec3 dir(0, 0, 1);
        std::string text = b->attr("target");
        glm::vec3 point;
        std::optional<glm::vec3> world;
        if (parse_vec3(text, point)) world = point;
        else if (!text.empty()) world = targets_.get(text);
        if (world) {
          glm::vec3 local = glm::inverse(root_rotation) * (*world - root_position);
          if (glm::length(local - shoulder) > 1e-3f) dir = glm::normalize(local - shoulder);
        } else if (!text.empty()) {
          dir = direction_of(text, sg, glm::vec3(0, 0, 1));
          dir = glm::normalize(dir + glm::vec3(0, 0, 0.3f));
        }
        target = shoulder + dir * (0.92f * m.arm);
        fingers = dir;
        glm::vec3 side_vec(-sg, 0, 0);
        palm = glm::length(glm::cross(dir, glm::vec3(0, 1, 0))) > 0.2f ? glm::normalize(glm::cross(glm::cross(dir, glm::vec3(0, -1, 0)), dir)) : side_vec;
      } else {
        glm::vec3 d = chest * direction_of(g.stroke_direction, sg, glm::vec3(0, -1, 0)) * (g.amplitude * m.arm);
        float sp = alternate ? std::fmod(s + 0.5f, 1.0f) : s;
        if (g.trajectory == "WAVE") {
          target = p0 + d * (0.5f * std::sin(2 * kPi * g.cycles * sp));
        } else if (g.trajectory == "ZIGZAG") {
          float tri = std::abs(std::fmod(2.0f * g.cycles * sp + 0.5f, 2.0f) - 1.0f) * 2.0f - 1.0f;
          target = p0 + d * (0.5f * tri);
        } else if (g.trajectory == "CIRCULAR") {
          glm::vec3 n = glm::cross(glm::normalize(d), chest * glm::vec3(0, 0, 1));
          if (glm::length(n) < 0.1f) n = glm::cross(glm::normalize(d), chest * glm::vec3(0, 1, 0));
          n = glm::normalize(n) * glm::length(d) * 0.5f;
          float a = 2 * kPi * g.cycles * sp;
          target = p0 + d * (0.5f * (1 - std::cos(a))) + n * std::sin(a);
        } else if (g.trajectory == "CURVED") {
          glm::vec3 bulge = chest * glm::vec3(0, 0.3f, 0) * glm::length(d);
          target = p0 + d * s + bulge * std::sin(kPi * s);
        } else if (g.trajectory != "NONE") {
          target = p0 + d * s;
        }
      }
      // From the arm's resting place into the gesture and back, outside the body.
      glm::vec3 rest_wrist = pos[index(arm.hand)];
      float clearance = m.hand_radius;
      // Within reach first (a clamped arm could end inside the body), then outside the body.
      glm::vec3 shoulder_now = pos[index(arm.upper)];
      float reach = 0.985f * (glm::distance(rig_.rest_position(arm.upper), rig_.rest_position(arm.fore)) +
                              glm::distance(rig_.rest_position(arm.fore), rig_.rest_position(arm.hand)));
      auto reachable = [&](glm::vec3 p) {
        glm::vec3 d = p - shoulder_now;
        float len = glm::length(d);
        return len > reach ? shoulder_now + d * (reach / len) : p;
      };
      target = push_out(capsules, reachable(target), clearance);
      glm::vec3 goal = push_out(capsules, reachable(rest_wrist + (target - rest_wrist) * w), clearance);
      goal = push_out(capsules, reachable(goal), clearance);
      // The palm too: where the fingers would enter the body, move the whole hand out.
      if (glm::length(fingers) > 1e-4f) {
        glm::vec3 centre = goal + glm::normalize(fingers) * (0.55f * m.hand);
        goal += push_out(capsules, centre, 0.3f * m.hand_radius) - centre;
        goal = push_out(capsules, reachable(goal), clearance);
      }
      StandardPose solved = pose;
      ArmGoal arm_goal;
      arm_goal.wrist = goal;
      float high = std::clamp((goal.y - pos[index(arm.upper)].y) / (0.5f * m.arm) + 0.5f, 0.0f, 1.0f);
      arm_goal.elbow_hint = chest * glm::normalize(glm::vec3(sg * (0.35f + 0.6f * high), -1.0f + 0.7f * high, -0.35f));
      arm_goal.orient = true;
      arm_goal.fingers = fingers;
      arm_goal.palm = palm;
      solve_arm(rig_, side, arm_goal, solved);
      float k = clamp01(4.0f * w);
      pose[arm.upper] = glm::slerp(pose[arm.upper], solved[arm.upper], k);
      pose[arm.fore] = glm::slerp(pose[arm.fore], solved[arm.fore], k);
      pose[arm.hand] = glm::slerp(pose[arm.hand], solved[arm.hand], w);
      if (auto shape = hand_shape(hp.shape)) {
        float s2 = sg;
        for (int f = 0; f < 5; ++f) {
          glm::vec3 axis = f == 0 ? glm::normalize(glm::vec3(0.6f * s2, 0, -0.8f * s2)) : glm::vec3(0, 0, -s2);
          float curl = (*shape)[f];
          for (int j = 0; j < 3; ++j) {
            float c = (f == 0 && j == 0) ? 0.5f * curl : curl;
            glm::quat q = glm::angleAxis(glm::radians(c), axis);
            pose[arm.fingers[f][j]] = glm::slerp(pose[arm.fingers[f][j]], q, w);
          }
        }
      }
      target_[side == Side::Left ? 0 : 1] = target;
      has_target_[side == Side::Left ? 0 : 1] = true;
    }
  }
}

}  // namespace dubravka::realizer::motion
