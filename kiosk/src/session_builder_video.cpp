// The visitors' walks and the camera videos of a built session: the shared visitor characters rendered
// offscreen against each camera's real background plate, with a little sensor noise.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dubravka/render/frame_writer.hpp"
#include "dubravka/render/visitor.hpp"
#include "session_builder_parts.hpp"

namespace dubravka::kiosk::builder {
namespace {

using scenario::Role;
using scenario::Scenario;
using scenario::Visitor;

constexpr double kWalkSpeed = 1.1;       // m/s
constexpr float kOffstageX = 2.6f;       // beyond the view of a camera at the kiosk
constexpr float kBackgroundZ = -3.4f;    // where observers wait and passers cross
constexpr double kTurnRamp = 0.4;        // seconds to turn the head

struct Waypoint {
  double t;
  glm::vec2 p;
};

double side_sign(const std::string& side) { return side == "left" ? -1.0 : 1.0; }

// The visitor's path as timed points; between them the visitor walks in a straight line.
std::vector<Waypoint> path(const Scenario& s, const Visitor& v) {
  std::vector<Waypoint> w;
  const float side = static_cast<float>(side_sign(v.from_side));
  auto walk = [&](glm::vec2 from, glm::vec2 to, double t0) {
    if (w.empty() || w.back().t < t0) w.push_back({t0, from});
    w.push_back({t0 + glm::length(to - from) / kWalkSpeed, to});
  };
  if (v.role == Role::Passer) {
    w.push_back({v.enter, {side * 3.4f, kBackgroundZ - 0.4f}});
    w.push_back({v.leave, {-side * 3.4f, kBackgroundZ - 0.4f}});
    return w;
  }
  const glm::vec2 stand = scenario::stand_point(v.area);
  glm::vec2 wait = stand;
  if (v.role == Role::Observer) wait = {stand.x * 2.2f, kBackgroundZ};
  const glm::vec2 off{side * kOffstageX, wait.y};
  walk(off, wait, v.enter);
  if (v.role == Role::Observer && v.join >= 0 && v.join < s.duration) walk(wait, stand, v.join);
  const glm::vec2 here = w.back().p;
  if (v.leave < s.duration + 10) walk(here, {side * kOffstageX, here.y}, std::max(v.leave, w.back().t));
  return w;
}

float head_weight(double t, double from, double to) {
  return static_cast<float>(std::clamp(std::min((t - from) / kTurnRamp, (to - t) / kTurnRamp), 0.0, 1.0));
}

render::VisitorScene scene(const Scenario& s, const scenario::Camera& c, double t, const cv::Mat& plate,
                           const Visitor* only = nullptr) {
  render::VisitorScene sc;
  sc.size = {s.width, s.height};
  sc.background = plate;
  sc.camera.position = c.position;
  const float yaw = glm::radians(c.yaw_deg);
  sc.camera.target = c.position + glm::vec3(std::sin(yaw), 0.0f, -std::cos(yaw));
  // 60 degrees across, whatever the frame's shape.
  sc.camera.fov_y_deg = static_cast<float>(glm::degrees(2 * std::atan(std::tan(glm::radians(30.0)) * s.height / s.width)));
  for (const auto& v : s.visitors) {
    if (only && &v != only) continue;
    auto p = place(s, v, t);
    if (!p) continue;
    render::VisitorPlacement vp;
    vp.character = v.character;
    vp.position = {p->feet.x, 0.0f, p->feet.y};
    vp.body_yaw_deg = p->body_yaw_deg;
    vp.head_yaw_deg = p->head_yaw_deg;
    vp.head_pitch_deg = p->head_pitch_deg;
    sc.visitors.push_back(vp);
  }
  return sc;
}

cv::Mat read_plate(const scenario::Camera& c, cv::Size size) {
  cv::Mat img = cv::imread(c.background.string(), cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error(c.background.string() + ": not an image OpenCV can read");
  cv::Mat out;
  cv::resize(img, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

std::optional<Placement> place(const Scenario& s, const Visitor& v, double t) {
  const auto w = path(s, v);
  if (w.empty() || t < w.front().t) return std::nullopt;
  const bool stays = v.role != Role::Passer && v.leave >= s.duration + 10;
  if (t > w.back().t && !stays) return std::nullopt;
  Placement p;
  p.feet = w.back().p;
  glm::vec2 velocity{0.0f};
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if (t >= w[i].t && t < w[i + 1].t) {
      const double a = (t - w[i].t) / (w[i + 1].t - w[i].t);
      p.feet = w[i].p + static_cast<float>(a) * (w[i + 1].p - w[i].p);
      velocity = w[i + 1].p - w[i].p;
      break;
    }
  }
  if (glm::length(velocity) > 1e-4f) {
    // Walking: facing where they go (yaw 0 faces +z, toward the camera; +90 faces +x).
    p.body_yaw_deg = static_cast<float>(glm::degrees(std::atan2(velocity.x, velocity.y)));
    return p;
  }
  for (const auto& turn : v.turns) {
    const float k = head_weight(t, turn.from, turn.to);
    if (k <= 0) continue;
    // + yaw turns the head to the visitor's own left, which is +x for someone facing the camera.
    const float toward_centre = p.feet.x < 0 ? 1.0f : -1.0f;
    if (turn.toward == "other") p.head_yaw_deg = k * 60.0f * toward_centre;
    else if (turn.toward == "away") p.head_yaw_deg = -k * 75.0f * toward_centre;
    else p.head_pitch_deg = -k * 35.0f, p.head_yaw_deg = k * 10.0f * toward_centre;
  }
  // A standing visitor sways a little.
  p.feet.x += static_cast<float>(0.01 * std::sin(t * 1.3 + v.line));
  return p;
}

std::vector<Presence> presence(const Scenario& s) {
  std::vector<Presence> out;
  const double step = 0.02;
  for (const auto& v : s.visitors) {
    if (v.role == Role::Passer) continue;
    if (v.role == Role::Observer && v.join < 0) continue;
    Presence pr{v.id, v.area};
    const double from = v.role == Role::Observer ? v.join : v.enter;
    bool inside_before = false;
    for (double t = from; t <= s.duration; t += step) {
      bool inside = false;
      for (const auto& c : s.cameras) {
        auto area = std::find_if(c.areas.begin(), c.areas.end(), [&](const UserArea& a) { return a.name == v.area; });
        if (area == c.areas.end()) continue;
        const auto sc = scene(s, c, t, {}, &v);
        if (sc.visitors.empty()) continue;
        const auto truth = render::visitor_truth(sc).at(0);
        const Rect& r = area->rect;
        inside |= truth.in_front && truth.head_pixel.x >= r.x && truth.head_pixel.x < r.x + r.width &&
                  truth.head_pixel.y >= r.y && truth.head_pixel.y < r.y + r.height;
      }
      if (inside && !inside_before && pr.arrival < 0) pr.arrival = std::round(t * 100) / 100;
      if (!inside && inside_before) {
        pr.departure = std::round(t * 100) / 100;
        break;
      }
      inside_before = inside;
    }
    out.push_back(pr);
  }
  return out;
}

void write_videos(const Scenario& s, const std::filesystem::path& dir) {
  render::VisitorRenderer renderer;
  const auto frames = static_cast<std::int64_t>(std::llround(s.duration * s.fps));
  for (std::size_t k = 0; k < s.cameras.size(); ++k) {
    const auto& c = s.cameras[k];
    const auto file = dir / ("camera_" + c.id + ".mp4");
    // A scenario built twice gives the same bytes: FrameWriter's ffmpeg path (x264 CPU-independent).
    render::FrameWriter writer(file, s.fps, cv::Size(s.width, s.height));
    const cv::Mat plate = read_plate(c, {s.width, s.height});
    cv::RNG rng(s.seed * 31 + static_cast<unsigned>(k));
    cv::Mat noise(s.height, s.width, CV_16SC3), img16;
    for (std::int64_t i = 0; i < frames; ++i) {
      const double t = static_cast<double>(i) / s.fps;
      cv::Mat img = renderer.render(scene(s, c, t, plate));
      if (s.sensor_noise > 0) {
        rng.fill(noise, cv::RNG::NORMAL, 0, s.sensor_noise);
        img.convertTo(img16, CV_16SC3);
        img16 += noise;
        const double light = 1.0 + 0.02 * std::sin(t * 0.7 + static_cast<double>(k));  // slow daylight drift
        img16.convertTo(img, CV_8UC3, light);
      }
      writer.write(img);
    }
    writer.close();
  }
}

}  // namespace dubravka::kiosk::builder
