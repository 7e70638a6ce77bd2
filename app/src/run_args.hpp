#pragma once
// What `dubravka run` is given (command_run.cpp), and its live kiosk (run_live.cpp).
#include <string>
#include <vector>

#include "dubravka/kiosk/config.hpp"
#include "replay.hpp"

namespace dubravka::app {

struct RunArgs {
  RunArgs() {
    replay.speed = 1;          // a replay in real time unless --speed says otherwise
    replay.transcript = true;
  }
  std::vector<std::string> cameras;  // camera specs (see perception::make_source)
  std::vector<std::string> mics;     // "left=DEVICE[:CHANNEL]"
  std::string areas;                 // user areas of the (first) camera
  double seconds = 0;                // live: stop after this long (0: until Ctrl-C)
  std::string audio_device;
  bool no_audio = false;
  bool headless = false;             // never a window: replays go into a video
  std::string config;                // --config kiosk.json
  bool check_config = false;         // print what would be opened and exit
  double health_interval = 5;        // seconds between health reports (the configuration's when given)
  // What live runs share with a replay: --session (replay it instead of live devices), --speed, --script,
  // --log, --voice, --bus, --split, --fail-utterance (fault drill), --audio-out, --timeline (replay; default
  // beside the log) and the view: --out, --window, --fullscreen, --inset, --size ...
  ReplayArgs replay;
};

// A window for the kiosk: asked for, or a display is there and neither --headless nor --out says otherwise.
bool window_wanted(const RunArgs& args);

// The kiosk on its devices (cameras and microphones of `config`) until Ctrl-C or --seconds.
int run_live(const RunArgs& args, const kiosk::KioskConfig& config);

}  // namespace dubravka::app
