// `dubravka play FILE.bml --headless --out video.mp4`: every frame offscreen (EGL), into OpenCV's
// VideoWriter; the speech as video.wav alongside, muxed into the mp4 when the ffmpeg program exists.
#include <filesystem>
#include <iostream>

#include "dubravka/render/frame_writer.hpp"
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/overlay.hpp"
#include "play_frame_setup.hpp"

namespace dubravka::app {

int play_headless(const Realization& r, const PlaybackArgs& a) {
  const char* me = "dubravka play: ";
  if (a.out.empty()) {
    std::cerr << me << "--headless needs --out VIDEO.mp4\n";
    return 2;
  }
  try {
    PlayScene scene = prepare_scene(r, a);
    render::RendererOptions options;
    options.msaa_samples = a.msaa;
    options.render_scale = a.render_scale;
    render::OffscreenRenderer off(scene.size, options, render::offline_quality(a.quality));
    int id = stage(off.renderer(), scene, r, float(scene.size.width) / float(scene.size.height));
    render::FrameWriter writer(a.out, r.fps, scene.size);
    std::unique_ptr<render::Overlay> overlay;
    render::TimelineView view = timeline_view(r);
    render::TimelineStrip strip(scene.size.width, scene.size.height, int(std::max<std::size_t>(1, view.rows.size())));
    if (a.timeline) overlay = std::make_unique<render::Overlay>();
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      off.renderer().set_pose(id, r.poses[i]);
      if (!overlay) {
        writer.write(off.render());
        continue;
      }
      view.playhead = double(i) / r.fps;
      view.status = "playing";
      writer.write(off.render([&](unsigned fbo, int w, int h) {
        strip.draw(*overlay, view);
        overlay->draw(fbo, w, h);
      }));
    }
    writer.close();
    std::cout << "wrote " << writer.frames() << " frames to " << writer.describe() << " (" << r.duration()
              << " s at " << r.fps << " frames/s)\n";
  } catch (const std::exception& e) {
    std::cerr << me << e.what() << "\n";
    return 1;
  }
  std::filesystem::path wav = std::filesystem::path(a.out).replace_extension(".wav");
  std::string error;
  if (!realizer::speech::write_wav(wav, r.audio, &error)) {
    std::cerr << me << error << "\n";
    return 1;
  }
  std::cout << "speech alongside: " << wav.string() << " (" << r.audio.duration() << " s)\n";
  if (a.no_mux) return 0;
  if (render::mux_audio(a.out, wav, &error)) std::cout << "muxed the speech into " << a.out << "\n";
  else std::cerr << me << error << "\n";
  return 0;
}

}  // namespace dubravka::app
