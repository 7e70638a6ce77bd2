#include "dubravka/realizer/motion/timeline.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer::motion {

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

double Behaviour::sync(std::string_view name, double fallback) const {
  for (const PlannedSync& s : syncs)
    if (s.name == name) return s.time;
  return fallback;
}

bool Behaviour::has_sync(std::string_view name) const {
  for (const PlannedSync& s : syncs)
    if (s.name == name) return true;
  return false;
}

double Behaviour::end() const {
  double e = sync("end", start());
  for (const PlannedSync& s : syncs) e = std::max(e, s.time);
  return e;
}

std::string Behaviour::attr(std::string_view name, std::string_view fallback) const {
  auto it = attributes.find(std::string(name));
  if (it != attributes.end()) return it->second;
  std::string want = upper(name);
  for (const auto& [k, v] : attributes)
    if (upper(k) == want) return v;
  return std::string(fallback);
}

std::string Behaviour::upper_attr(std::string_view name, std::string_view fallback) const {
  return upper(attr(name, fallback));
}

double Behaviour::number(std::string_view name, double fallback) const {
  std::string text = attr(name);
  if (text.empty()) return fallback;
  auto v = parse_number(text);
  return v && std::isfinite(*v) ? *v : fallback;
}

float Behaviour::weight(double t) const {
  if (cut < 0 || t <= cut) return 1.0f;
  return 1.0f - smoothstep01(static_cast<float>((t - cut) / kInterruptFade));
}

float clamp01(float x) { return std::clamp(x, 0.0f, 1.0f); }
float smoothstep01(float x) {
  x = clamp01(x);
  return x * x * (3 - 2 * x);
}
float min_jerk(float x) {
  x = clamp01(x);
  return x * x * x * (10 + x * (-15 + 6 * x));
}
float progress(double t, double a, double b) {
  if (t <= a) return 0;
  if (t >= b || b <= a) return 1;
  return static_cast<float>((t - a) / (b - a));
}

float keyed(const std::vector<std::pair<double, float>>& keys, double t) {
  if (keys.empty()) return 0;
  if (t <= keys.front().first) return keys.front().second;
  if (t >= keys.back().first) return keys.back().second;
  std::size_t i = 1;
  while (i < keys.size() && keys[i].first < t) ++i;
  const auto& [t0, v0] = keys[i - 1];
  const auto& [t1, v1] = keys[i];
  if (t1 <= t0) return v1;
  // Cubic Hermite with Catmull-Rom slopes, flattened at extrema so values never overshoot a key.
  auto slope = [&](std::size_t k) -> float {
    if (k == 0 || k + 1 >= keys.size()) return 0;
    float a = keys[k].second - keys[k - 1].second, b = keys[k + 1].second - keys[k].second;
    if (a * b <= 0) return 0;
    double dt = keys[k + 1].first - keys[k - 1].first;
    return dt > 0 ? static_cast<float>((keys[k + 1].second - keys[k - 1].second) / dt) : 0.0f;
  };
  float h = static_cast<float>(t1 - t0);
  float s = static_cast<float>((t - t0) / (t1 - t0));
  float m0 = slope(i - 1) * h, m1 = slope(i) * h;
  float s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * m1;
}

bool parse_vec3(std::string_view text, glm::vec3& out) {
  float v[3];
  int n = 0;
  std::size_t from = 0;
  while (from <= text.size() && n <= 3) {
    std::size_t sep = text.find_first_of("; ,", from);
    std::string_view part = text.substr(from, sep == std::string_view::npos ? std::string_view::npos : sep - from);
    if (!part.empty()) {
      auto x = parse_number(part);
      if (!x || !std::isfinite(*x) || n == 3) return false;
      v[n++] = static_cast<float>(*x);
    }
    if (sep == std::string_view::npos) break;
    from = sep + 1;
  }
  if (n != 3) return false;
  out = {v[0], v[1], v[2]};
  return true;
}

}  // namespace dubravka::realizer::motion
