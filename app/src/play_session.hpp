#pragma once
// `dubravka play`, step 2: showing a Realization, in a GLFW window with controls or offscreen into an mp4.
#include <string>
#include <vector>

#include "dubravka/render/timeline_strip.hpp"
#include "play_realization.hpp"

namespace dubravka::app {

struct PlaybackArgs {
  std::string out;               // headless: the mp4 (the speech goes alongside as .wav)
  std::string size = "1280x720";
  std::string framing = "full";
  std::string character;         // override of the rig's glTF file
  std::string audio_device;      // PortAudio device ("" default)
  double quit_after = -1;        // window: close after this many seconds (xvfb tests)
  std::string actions;           // window: "SECONDS:ACTION,..." fed through the key handler (tests, demos)
  std::string screenshot;        // window: the last frame drawn, as PNG (tests)
  bool timeline = false;         // headless: draw the controls and timeline strip into the video too
  bool fullscreen = false;
  bool no_vsync = false;
  bool no_mux = false;           // headless: do not mux the wav into the mp4 even if ffmpeg exists
  int msaa = 0;
  float render_scale = 1.0f;
  std::string quality = "auto";  // render::parse_quality; offscreen, auto is full
};

// The strip's rows (behaviour types, in order of first appearance) and bars.
render::TimelineView timeline_view(const Realization& r);

int play_headless(const Realization& r, const PlaybackArgs& a);
int play_window(const Realization& r, const PlaybackArgs& a);

}  // namespace dubravka::app
