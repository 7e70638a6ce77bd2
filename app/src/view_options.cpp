// The command line of the kiosk view (kiosk/kiosk_view.hpp), shared by `dubravka replay` and `run`.
#include "replay.hpp"

namespace dubravka::app {

void add_view_options(CLI::App& cmd, ReplayArgs& a) {
  cmd.add_option("--out", a.video_out, "Draw Dubravka offscreen into this mp4, her voice as its sound track (the voice also beside it as .wav)");
  cmd.add_flag("--window", a.window, "Draw Dubravka in a window at the display's rate (the replay in real time, her voice through the loudspeaker)");
  cmd.add_flag("--fullscreen", a.fullscreen, "Window: fullscreen on the primary monitor (the kiosk)");
  cmd.add_option("--monitor", a.view.monitor, "Fullscreen on this monitor: N (1: the primary) or a part of its name; a missing one: a warning and the primary");
  cmd.add_flag("--inset", a.view.inset, "Show the first camera in a corner: user areas, tracked faces (colour: attention), who is speaking");
  cmd.add_flag("--health-overlay", a.view.health_overlay, "Draw the latest kiosk.health (cameras, microphones, recognizer, realizer, memory, faults) in a small panel, bottom left");
  cmd.add_option("--size", a.view.size, "Video or window size WIDTHxHEIGHT")->capture_default_str();
  cmd.add_option("--fps", a.view.fps, "Video frames per second (frame k shows session time k / fps)")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd.add_option("--quality", a.view.quality, "Drawing quality: fast (half-size scene, no shadow map), full, or auto (window: fast on a software rasteriser)")->check(CLI::IsMember({"auto", "full", "fast"}))->capture_default_str();
  cmd.add_option("--framing", a.view.framing, "Camera preset: full, upper or face")->check(CLI::IsMember({"full", "upper", "face"}))->capture_default_str();
  cmd.add_option("--screenshot", a.screenshot, "Window: write the last frame drawn to this PNG");
}

}  // namespace dubravka::app
