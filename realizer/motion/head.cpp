#include "dubravka/realizer/motion/head.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace dubravka::realizer::motion {
namespace {

// One signed curve through the stroke points: 0 at start, peaks of decaying size at stroke:1..N with the
// head coming most of the way back between them (for shakes the sign alternates), back to 0 by relax.
float movement_curve(const Behaviour& b, float amplitude, float decay, bool alternate) {
  (void)b;
  return amplitude * decay * (alternate ? -1.0f : 1.0f);
}

}  // namespace

void HeadController::evaluate(double t, std::vector<Behaviour*>& live, StandardPose& pose) {
  glm::vec3 offset(0.0f);  // pitch, yaw, roll
  for (Behaviour* b : live) {
    if (t < b->start()) continue;
    if (b->type == BehaviourType::HeadDirectionShift) {
      if (!b->begun) {
        b->begun = true;
        glm::vec3 now = orientation_from_ + (orientation_to_ - orientation_from_) * smoothstep01(progress(t, orientation_start_, orientation_end_));
        orientation_from_ = now;
        std::string target = b->upper_attr("target", b->upper_attr("orientation", "FRONT"));
        float a = amp_.orientation * std::clamp(static_cast<float>(std::abs(b->number("amount", 1.0))), 0.0f, 2.0f);
        glm::vec3 to(0.0f);
        if (target.find("LEFT") != std::string::npos) to.y = a;
        if (target.find("RIGHT") != std::string::npos) to.y = -a;
        if (target.find("UP") != std::string::npos) to.x = -a;
        if (target.find("DOWN") != std::string::npos) to.x = a;
        orientation_to_ = to;
        orientation_start_ = b->start();
        orientation_end_ = std::max(b->end(), b->start() + 0.05);
      }
      continue;
    }
    if (b->type != BehaviourType::Head) continue;
    b->begun = true;
    std::string lexeme = b->upper_attr("lexeme", "NOD");
    float amount = std::clamp(static_cast<float>(b->number("amount", 0.5)), -1.0f, 1.0f);
    float base = lexeme == "SHAKE" ? amp_.shake : lexeme == "TILT" ? amp_.tilt : amp_.nod;
    float amplitude = base * amount;
    bool alternate = lexeme == "SHAKE";
    // Keys through the stroke points of every repetition.
    std::vector<std::pair<double, float>> keys;
    keys.emplace_back(b->start(), 0.0f);
    if (lexeme == "NOD") keys.emplace_back(b->sync("ready", b->start()), -0.12f * amplitude);  // a small lift first
    int n = 0;
    double previous = b->sync("stroke", b->start());
    for (;; ++n) {
      std::string name = "stroke:" + std::to_string(n + 1);
      double at = n == 0 ? b->sync(name, b->sync("stroke", b->start())) : b->sync(name, -1);
      if (at < 0) break;
      if (n > 0) {
        float back = alternate ? 0.0f : 0.15f;  // nods come most of the way back between repetitions
        keys.emplace_back(0.5 * (previous + at), back * movement_curve(*b, amplitude, std::pow(amp_.repeat_decay, n - 1), false));
      }
      keys.emplace_back(at, movement_curve(*b, amplitude, std::pow(amp_.repeat_decay, n), alternate && n % 2 == 1));
      previous = at;
      if (n > 100) break;
    }
    double relax = std::max(b->sync("relax", b->end()), previous);
    keys.emplace_back(relax, 0.0f);
    keys.emplace_back(b->end(), 0.0f);
    float v = keyed(keys, t) * b->weight(t);
    if (lexeme == "SHAKE") offset.y += v;
    else if (lexeme == "TILT") offset.z += v;
    else offset.x += v;
  }
  offset += orientation_from_ + (orientation_to_ - orientation_from_) * smoothstep01(progress(t, orientation_start_, orientation_end_));
  last_ = offset;
  glm::quat neck = rot_y(0.35f * offset.y) * rot_x(0.35f * offset.x) * rot_z(0.35f * offset.z);
  glm::quat head = rot_y(0.65f * offset.y) * rot_x(0.65f * offset.x) * rot_z(0.65f * offset.z);
  pose[Joint::Neck] = neck * pose[Joint::Neck];
  pose[Joint::Head] = head * pose[Joint::Head];
}

}  // namespace dubravka::realizer::motion
