#pragma once
// The player's controls and timeline strip, drawn with an Overlay at the bottom of the frame: a row of
// buttons (play, pause, stop, replay) and the elapsed time, then one row per named lane with one coloured
// bar per interval and a moving playhead. It is given plain rows and bars, and answers which control a
// click hit; what the bars mean is the caller's business.
#include <string>
#include <vector>

#include "dubravka/render/overlay.hpp"

namespace dubravka::render {

struct TimelineBar {
  int row = 0;
  double start = 0, end = 0;  // seconds
  std::string label;
};

struct TimelineView {
  std::vector<std::string> rows;  // lane names, top to bottom
  std::vector<TimelineBar> bars;
  double duration = 0;  // seconds the strip spans
  double playhead = 0;  // seconds
  std::string status;   // e.g. "playing", "paused"
};

enum class StripControl { None, Play, Pause, Stop, Replay, Seek };

class TimelineStrip {
 public:
  // Lays the strip out at the bottom of a width x height frame for `row_count` lanes.
  TimelineStrip(int width, int height, int row_count);
  void draw(Overlay& overlay, const TimelineView& view) const;
  // The control under pixel (x, y) (origin top left); for Seek, `seek_seconds` gets the time clicked.
  StripControl hit(float x, float y, double duration, double* seek_seconds = nullptr) const;
  float top() const { return top_; }
  // The pixel column of time t (for tests).
  float x_of(double t, double duration) const;
  // Where a control's button lies: x, y, w, h.
  glm::vec4 button(StripControl control) const;

 private:
  int width_, height_, rows_;
  float top_, lanes_top_, lane_height_, lanes_left_, lanes_right_;
};

}  // namespace dubravka::render
