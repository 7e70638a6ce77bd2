#pragma once
// `dubravka run --split` with cameras (split_live_run.cpp): a live kiosk's components as supervised
// processes on one broker (a private one on loopback unless --bus names one).
#include <string>
#include <vector>

#include "dubravka/kiosk/kiosk_view.hpp"

namespace dubravka::app {

struct LiveSplitArgs {
  std::string bus;                       // "" or local: a private mosquitto
  std::vector<std::string> devices;      // for `component inputs`: --camera/--mic/--areas or --config
  std::string script;
  std::string voice = "en+f3";
  bool no_audio = false;
  std::string audio_device;
  double seconds = 0;                    // 0: until Ctrl-C
  std::string log;                       // the broker's traffic as an event log
  double health_interval = 5;            // seconds between the inputs' kiosk.health reports
  bool window = false;
  bool fullscreen = false;
  std::string video_out;                 // without a window: her picture and voice into this video
  kiosk::ViewOptions view;
};

int run_live_split(const LiveSplitArgs& args);

}  // namespace dubravka::app
