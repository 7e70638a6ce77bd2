// `dubravka play FILE.bml` (issue 6): the BML player. Realizes the file ahead of time on a virtual clock
// (speech, lips, gestures), then shows it in a window with controls and a timeline strip, or with
// --headless --out video.mp4 renders it offscreen into a video with the speech beside it (and inside it
// when ffmpeg exists).
#include <iostream>

#include "dubravka/app/commands.hpp"
#include "play_session.hpp"

namespace dubravka::app {

void add_play_command(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("play", "Play a BML file: a window with play/pause/stop/replay and a timeline, or --headless into an mp4");
  auto file = std::make_shared<std::string>();
  auto options = std::make_shared<PlayOptions>();
  auto args = std::make_shared<PlaybackArgs>();
  auto headless = std::make_shared<bool>(false);
  cmd->add_option("file", *file, "BML file")->required();
  cmd->add_flag("--headless", *headless, "Render offscreen (EGL, no display) into --out");
  cmd->add_option("--out", args->out, "Headless: the video (mp4); the speech goes beside it as .wav");
  cmd->add_option("--fps", options->fps, "Frames per second")->capture_default_str()->check(CLI::Range(1.0, 240.0));
  cmd->add_option("--size", args->size, "Frame or window size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--framing", args->framing, "Camera preset: full, upper or face")->capture_default_str();
  cmd->add_option("--rig", options->rig, "Rig profile: a name in assets/rigs or a path")->capture_default_str();
  cmd->add_option("--character", args->character, "Draw this glTF file instead of the rig's own");
  cmd->add_option("--voice", options->voice, "espeak-ng voice")->capture_default_str();
  cmd->add_option("--tail", options->tail, "Seconds shown after the last behaviour ends")->capture_default_str()->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--render-scale", args->render_scale, "Draw the scene at this fraction of the output size and scale it up (0.5: a quarter of the pixels; for software rendering such as llvmpipe)")->check(CLI::Range(0.1, 1.0))->capture_default_str();
  cmd->add_option("--quality", args->quality, "Drawing quality: auto (fast on a software rasteriser such as llvmpipe, full on a GPU), full, or fast (scene at half size, coarser detail, no shadow map); offscreen, auto means full")->check(CLI::IsMember({"auto", "full", "fast"}))->capture_default_str();
  cmd->add_option("--msaa", args->msaa, "Multisample anti-aliasing samples (0: FXAA over the characters instead; 4 is smoother and much slower on llvmpipe)")->capture_default_str();
  cmd->add_flag("--timeline", args->timeline, "Headless: draw the controls and timeline strip into the video");
  cmd->add_flag("--no-mux", args->no_mux, "Headless: keep the mp4 silent even when ffmpeg exists");
  cmd->add_option("--quit-after", args->quit_after, "Window: close after this many seconds");
  cmd->add_option("--actions", args->actions, "Window: SECONDS:COMMAND or #FRAMES:COMMAND,... (play, pause, toggle, stop, replay, quit, click-play, click-pause, click-stop, click-replay)");
  cmd->add_option("--screenshot", args->screenshot, "Window: write the last frame drawn to this PNG");
  cmd->add_option("--audio-device", args->audio_device, "Window: PortAudio output device (index or part of its name)");
  cmd->add_flag("--fullscreen", args->fullscreen, "Window: fullscreen (the kiosk)");
  cmd->add_flag("--no-vsync", args->no_vsync, "Window: do not wait for the display's refresh");
  cmd->footer("Keys: Space play/pause, P play, S stop, R replay, Q or Esc quit. Click the buttons or the timeline to seek.");
  cmd->callback([=, &exit_code] {
    Realization r;
    try {
      r = realize_for_playback(*file, *options);
    } catch (const std::exception& e) {
      std::cerr << "dubravka play: " << e.what() << "\n";
      exit_code = 1;
      return;
    }
    for (const std::string& w : r.warnings) std::cerr << "dubravka play: " << w << "\n";
    std::cout << "realized " << r.source << ": " << r.spans.size() << " behaviours, " << r.poses.size() << " frames ("
              << r.duration() << " s), " << r.audio.duration() << " s of speech\n";
    for (const BehaviourSpan& s : r.spans)
      std::cout << "  " << s.type << " " << s.block << ":" << s.id << " " << s.start << " .. " << s.end << " s\n";
    exit_code = *headless ? play_headless(r, *args) : play_window(r, *args);
  });
}

}  // namespace dubravka::app
