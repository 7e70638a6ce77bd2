#pragma once
// `dubravka monitor --frame`: one camera picture from a kiosk on the broker (monitor_frame.cpp).
#include <string>

namespace dubravka::app {

struct FrameRequestArgs {
  std::string bus;     // mqtt://host:port/kiosk
  std::string camera;  // "" : the first camera
  std::string out;     // the JPEG to write
  int quality = 80;
  int max_width = 0;
  double wait_s = 5;
};

// 0 written, 1 no answer or the kiosk's error, 2 bad options.
int request_frame(const FrameRequestArgs& args);

}  // namespace dubravka::app
