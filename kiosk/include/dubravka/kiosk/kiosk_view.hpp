#pragma once
// Dubravka seen: the kiosk's picture drawn from the realizer.pose stream on the bus, either offscreen into
// a video with her voice as its sound track, or in a window at the display's rate while the pipeline runs
// on its own thread. An optional inset shows the first camera with its user areas, the tracked faces and
// who is speaking. The view only subscribes: it never blocks or drives the pipeline.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/session.hpp"

namespace dubravka::kiosk {

struct ViewOptions {
  std::string size = "640x360";     // WIDTHxHEIGHT of the video (the window's when not fullscreen)
  double fps = 25;                  // video frames per second; also the rate the kiosk publishes poses at
  std::string quality = "fast";     // auto, full or fast (render/quality.hpp)
  std::string framing = "upper";    // full, upper or face
  std::string rig = "dubravka";     // rig profile: its glTF file is the character drawn
  bool inset = false;               // the camera inset in the top right corner
  std::string monitor;              // fullscreen window: "" or "primary", N (1: the primary), or a part of its name
  bool health_overlay = false;      // the latest kiosk.health as a small panel in the bottom left corner
  std::vector<CameraSpec> cameras;  // user areas for the inset (the first camera is shown)
  std::function<void()> on_frame;   // called on the view's thread after each frame drawn (HealthMonitor::frame_drawn)
};

// Throws std::invalid_argument naming the option when a size, framing or quality is not usable.
void validate(const ViewOptions& options);

// Whether a window can be opened here: a display is named in the environment (DISPLAY, WAYLAND_DISPLAY)
// and a small hidden GLFW window with an OpenGL 3.3 context opens on it.
bool display_available();

struct VideoResult {
  int frames = 0;
  double draw_seconds = 0;  // wall time spent drawing and encoding on the view's thread
  std::string video;        // what was written, e.g. "video build/kiosk.mp4 (H.264, ffmpeg)"
  std::filesystem::path wav;  // the voice beside the video
  bool muxed = false;       // the voice is the video's sound track
  std::string warning;      // why it is not, when it is not
};

// Frame k of the video shows the pose at `start` + k / fps and the inset as it was then: the same
// pictures on every replay of a session, whatever the replay's pace. Frames are drawn on the view's own
// thread as the poses arrive.
class VideoView {
 public:
  // Subscribe before the kiosk's first tick. Throws std::exception with the reason (no character, no EGL
  // context, the video cannot be written).
  VideoView(Bus& bus, TimePoint start, std::filesystem::path out, ViewOptions options);
  ~VideoView();
  VideoView(const VideoView&) = delete;
  VideoView& operator=(const VideoView&) = delete;

  // Draws the frames up to `end`, closes the video, writes `voice` (mono, from `start`) beside it as .wav
  // and muxes it in. Throws what went wrong on the view's thread.
  VideoResult finish(TimePoint end, const std::vector<std::int16_t>& voice, int sample_rate);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct WindowResult {
  long frames = 0;
  double seconds = 0;
};

// Runs `pipeline` on a thread of its own and, on this thread, draws the newest realizer.pose in a window
// at the display's rate until the pipeline returns. Closing the window (Esc, Q) calls `stop`, after which
// the pipeline should return soon. `screenshot`: the last frame drawn as a PNG (tests). Throws
// render::ContextError before starting the pipeline when no window can be opened.
WindowResult show_in_window(Bus& bus, const ViewOptions& options, bool fullscreen, const std::function<void()>& pipeline,
                            const std::function<void()>& stop, const std::string& screenshot = {});

}  // namespace dubravka::kiosk
