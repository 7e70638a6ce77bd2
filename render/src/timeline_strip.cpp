// Layout and drawing of the player strip. Sizes are in pixels, scaled down for small frames.
#include "dubravka/render/timeline_strip.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace dubravka::render {
namespace {

constexpr float kPad = 8, kButton = 30, kLabelWidth = 96;
constexpr std::array<StripControl, 4> kButtons = {StripControl::Play, StripControl::Pause, StripControl::Stop,
                                                   StripControl::Replay};

// Distinct lane colours (one per row, cycling).
glm::vec4 lane_color(int row) {
  static const glm::vec4 palette[] = {{0.95f, 0.55f, 0.20f, 0.95f}, {0.25f, 0.65f, 0.95f, 0.95f},
                                      {0.45f, 0.85f, 0.35f, 0.95f}, {0.90f, 0.35f, 0.55f, 0.95f},
                                      {0.75f, 0.55f, 0.95f, 0.95f}, {0.95f, 0.85f, 0.30f, 0.95f},
                                      {0.35f, 0.85f, 0.80f, 0.95f}, {0.80f, 0.80f, 0.80f, 0.95f}};
  return palette[std::size_t(row) % std::size(palette)];
}

void draw_glyph(Overlay& o, StripControl c, const glm::vec4& box) {
  const glm::vec4 ink{0.95f, 0.95f, 0.95f, 1.0f};
  float x = box.x, y = box.y, w = box.z, h = box.w, cx = x + w / 2, cy = y + h / 2, s = h * 0.28f;
  switch (c) {
    case StripControl::Play:
      o.triangle({cx - s * 0.8f, cy - s}, {cx + s, cy}, {cx - s * 0.8f, cy + s}, ink);
      break;
    case StripControl::Pause:
      o.rect(cx - s, cy - s, s * 0.7f, 2 * s, ink);
      o.rect(cx + s * 0.3f, cy - s, s * 0.7f, 2 * s, ink);
      break;
    case StripControl::Stop:
      o.rect(cx - s, cy - s, 2 * s, 2 * s, ink);
      break;
    case StripControl::Replay:  // back to the start: a bar and a left-pointing triangle
      o.rect(cx - s, cy - s, s * 0.45f, 2 * s, ink);
      o.triangle({cx + s, cy - s}, {cx + s, cy + s}, {cx - s * 0.45f, cy}, ink);
      break;
    default:
      break;
  }
}

}  // namespace

TimelineStrip::TimelineStrip(int width, int height, int row_count)
    : width_(width), height_(height), rows_(std::max(1, row_count)) {
  lane_height_ = std::clamp(float(height) * 0.025f, 10.0f, 18.0f);
  float strip_height = kPad + kButton + kPad + float(rows_) * lane_height_ + kPad;
  top_ = float(height) - strip_height;
  lanes_top_ = top_ + kPad + kButton + kPad;
  lanes_left_ = kPad + kLabelWidth;
  lanes_right_ = float(width) - kPad;
}

glm::vec4 TimelineStrip::button(StripControl control) const {
  for (std::size_t i = 0; i < kButtons.size(); ++i)
    if (kButtons[i] == control) return {kPad + float(i) * (kButton * 1.4f + 4), top_ + kPad, kButton * 1.4f, kButton};
  return {0, 0, 0, 0};
}

float TimelineStrip::x_of(double t, double duration) const {
  double f = duration > 0 ? std::clamp(t / duration, 0.0, 1.0) : 0.0;
  return lanes_left_ + float(f) * (lanes_right_ - lanes_left_);
}

void TimelineStrip::draw(Overlay& o, const TimelineView& v) const {
  o.rect(0, top_, float(width_), float(height_) - top_, {0.08f, 0.09f, 0.11f, 0.82f});
  for (StripControl c : kButtons) {
    glm::vec4 b = button(c);
    o.rect(b.x, b.y, b.z, b.w, {0.25f, 0.28f, 0.33f, 0.95f});
    draw_glyph(o, c, b);
  }
  char clock[64];
  std::snprintf(clock, sizeof clock, "%.2f / %.2f s", v.playhead, v.duration);
  glm::vec4 last = button(kButtons.back());
  float text_x = last.x + last.z + 2 * kPad, text_h = 14;
  o.text(clock + std::string(v.status.empty() ? "" : "  " + v.status), text_x, top_ + kPad + (kButton - text_h) / 2,
         text_h, {0.95f, 0.95f, 0.95f, 1.0f});
  float label_h = std::max(7.0f, lane_height_ - 6);
  for (int r = 0; r < rows_; ++r) {
    float y = lanes_top_ + float(r) * lane_height_;
    o.rect(lanes_left_, y + 1, lanes_right_ - lanes_left_, lane_height_ - 2, {0.16f, 0.17f, 0.20f, 0.9f});
    if (std::size_t(r) < v.rows.size()) o.text(v.rows[std::size_t(r)], kPad, y + (lane_height_ - label_h) / 2, label_h, {0.85f, 0.85f, 0.85f, 1.0f});
  }
  for (const TimelineBar& b : v.bars) {
    if (b.row < 0 || b.row >= rows_) continue;
    float x0 = x_of(b.start, v.duration), x1 = std::max(x_of(b.end, v.duration), x0 + 2);
    float y = lanes_top_ + float(b.row) * lane_height_;
    o.rect(x0, y + 2, x1 - x0, lane_height_ - 4, lane_color(b.row));
    if (!b.label.empty() && o.text_width(b.label, label_h) + 4 < x1 - x0)
      o.text(b.label, x0 + 2, y + (lane_height_ - label_h) / 2, label_h, {0.05f, 0.05f, 0.05f, 1.0f});
  }
  float px = x_of(v.playhead, v.duration);
  o.rect(px - 1, lanes_top_ - 4, 2, float(rows_) * lane_height_ + 4, {1.0f, 0.2f, 0.15f, 1.0f});
  o.triangle({px - 5, lanes_top_ - 8}, {px + 5, lanes_top_ - 8}, {px, lanes_top_ - 2}, {1.0f, 0.2f, 0.15f, 1.0f});
}

StripControl TimelineStrip::hit(float x, float y, double duration, double* seek_seconds) const {
  for (StripControl c : kButtons) {
    glm::vec4 b = button(c);
    if (x >= b.x && x < b.x + b.z && y >= b.y && y < b.y + b.w) return c;
  }
  if (x >= lanes_left_ && x <= lanes_right_ && y >= lanes_top_ - 8 && y < float(height_)) {
    if (seek_seconds) *seek_seconds = double((x - lanes_left_) / (lanes_right_ - lanes_left_)) * duration;
    return StripControl::Seek;
  }
  return StripControl::None;
}

}  // namespace dubravka::render
