// `dubravka play FILE.bml`: the realization in a GLFW window with the speech through PortAudio, buttons
// and keys for play / pause / stop / replay, and the timeline strip. Time comes from the system clock,
// pulled onto the sound card's position while speech plays; without a sound device it plays silently.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <opencv2/imgcodecs.hpp>

#include "dubravka/core/clock.hpp"
#include "dubravka/render/context.hpp"
#include "dubravka/render/overlay.hpp"
#include "dubravka/render/quality.hpp"
#include "play_frame_setup.hpp"
#include "play_transport.hpp"

namespace dubravka::app {
namespace {

enum class Command { None, Play, Pause, Toggle, Stop, Replay, Quit, ClickPlay, ClickPause, ClickStop, ClickReplay };

Command command_named(const std::string& name) {
  static const std::pair<const char*, Command> names[] = {
      {"play", Command::Play},   {"pause", Command::Pause}, {"toggle", Command::Toggle},
      {"stop", Command::Stop},   {"replay", Command::Replay}, {"quit", Command::Quit},
      {"click-play", Command::ClickPlay}, {"click-pause", Command::ClickPause},
      {"click-stop", Command::ClickStop}, {"click-replay", Command::ClickReplay}};
  for (const auto& n : names)
    if (name == n.first) return n.second;
  return Command::None;
}

struct ScriptedCommand {
  double at;       // seconds since the window opened, or
  long frame = -1; // the number of frames drawn ("#N:"), which a loaded machine cannot reorder
  Command command;
};

// "1.5:pause,3:play" -> commands at seconds since the window opened; "#4:pause" after 4 frames.
std::vector<ScriptedCommand> parse_actions(const std::string& text) {
  std::vector<ScriptedCommand> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    auto colon = item.find(':');
    char* end = nullptr;
    const bool by_frame = !item.empty() && item[0] == '#';
    const char* number = item.c_str() + (by_frame ? 1 : 0);
    double at = colon == std::string::npos ? -1 : std::strtod(number, &end);
    Command c = colon == std::string::npos ? Command::None : command_named(item.substr(colon + 1));
    if (at < 0 || end != item.c_str() + colon || c == Command::None)
      throw std::runtime_error("bad --actions item '" + item + "' (SECONDS:COMMAND or #FRAMES:COMMAND; play, pause, toggle, stop, replay, quit, click-play, ...)");
    if (by_frame) out.push_back({0, long(at), c});
    else out.push_back({at, -1, c});
  }
  return out;
}

Command key_command(int key) {
  switch (key) {
    case GLFW_KEY_SPACE: return Command::Toggle;
    case GLFW_KEY_P: case GLFW_KEY_ENTER: return Command::Play;
    case GLFW_KEY_S: return Command::Stop;
    case GLFW_KEY_R: return Command::Replay;
    case GLFW_KEY_ESCAPE: case GLFW_KEY_Q: return Command::Quit;
    default: return Command::None;
  }
}

render::StripControl clicked_control(Command c) {
  switch (c) {
    case Command::ClickPlay: return render::StripControl::Play;
    case Command::ClickPause: return render::StripControl::Pause;
    case Command::ClickStop: return render::StripControl::Stop;
    case Command::ClickReplay: return render::StripControl::Replay;
    default: return render::StripControl::None;
  }
}

// Playback with its sound: the transport decides, the audio output follows.
class Player {
 public:
  Player(const Realization& r, realizer::speech::AudioOutput& audio, Clock& clock)
      : r_(r), audio_(audio), clock_(clock), transport_(r.duration()) {}

  double now() const { return to_seconds(clock_.now().time_since_epoch()); }
  double position() const { return transport_.position(now()); }
  Transport::State state() const { return transport_.state(now()); }

  void apply(Command c) {
    const double t = now();
    switch (c) {
      case Command::Play: transport_.play(t); break;
      case Command::Pause: transport_.pause(t); break;
      case Command::Toggle:
        if (transport_.state(t) == Transport::State::Playing) transport_.pause(t); else transport_.play(t);
        break;
      case Command::Stop: transport_.stop(); break;
      case Command::Replay: transport_.replay(t); break;
      default: return;
    }
    // Logged and sounded at the command's own clock reading: read again, the clock has moved on and a
    // resumed position would be printed a few milliseconds past the paused one.
    log(c, t);
    restart_sound(t);
  }
  void seek(double to) {
    const double t = now();
    transport_.seek(to, t);
    std::cout << "seek to " << std::fixed << std::setprecision(2) << transport_.position(t) << " s\n";
    restart_sound(t);
  }

 private:
  void log(Command c, double t) {
    static const char* names[] = {"", "play", "pause", "toggle", "stop", "replay"};
    std::cout << names[int(c)] << ": " << state_name(transport_.state(t)) << " at " << std::fixed << std::setprecision(2)
              << transport_.position(t) << " s\n";
  }
  // Sound from the position at clock reading t when playing; none otherwise.
  void restart_sound(double t) {
    if (!audio_.ok()) return;
    audio_.stop();
    if (transport_.state(t) != Transport::State::Playing) return;
    const auto& samples = r_.audio.samples;
    std::size_t from = std::size_t(std::max(0.0, transport_.position(t)) * r_.audio.sample_rate);
    if (from < samples.size()) audio_.play(samples.data() + from, samples.size() - from);
  }

  const Realization& r_;
  realizer::speech::AudioOutput& audio_;
  Clock& clock_;
  Transport transport_;
};

}  // namespace

int play_window(const Realization& r, const PlaybackArgs& a) {
  const char* me = "dubravka play: ";
  try {
    std::vector<ScriptedCommand> script = parse_actions(a.actions);
    PlayScene scene = prepare_scene(r, a);

    realizer::speech::AudioOutput audio({a.audio_device, r.audio.sample_rate, 0.05});
    std::string warning;
    SystemClock system_clock;
    realizer::speech::AudioLockedClock audio_clock(system_clock);
    Clock* clock = &system_clock;
    if (!audio.open(&warning)) {
      std::cerr << me << "warning: no sound output (" << (warning.empty() ? "no device" : warning)
                << "); playing silently, timed by the system clock\n";
    } else {
      clock = &audio_clock;
    }

    render::WindowOptions wo;
    wo.width = scene.size.width;
    wo.height = scene.size.height;
    wo.fullscreen = a.fullscreen;
    wo.vsync = !a.no_vsync;
    wo.title = "Dubravka player - " + std::filesystem::path(r.source).filename().string();
    render::Window window(wo);
    render::RendererOptions options;
    options.msaa_samples = a.msaa;
    options.render_scale = a.render_scale;
    const render::Quality quality = render::window_quality(a.quality);
    std::cout << "drawing at " << render::quality_name(quality) << " quality on " << render::current_renderer_name() << "\n";
    render::Renderer renderer(render::with_quality(options, quality));
    const int fw = window.framebuffer_width(), fh = std::max(1, window.framebuffer_height());
    int id = stage(renderer, scene, r, float(fw) / float(fh));
    render::Overlay overlay;
    render::TimelineView view = timeline_view(r);
    render::TimelineStrip strip(fw, fh, int(std::max<std::size_t>(1, view.rows.size())));

    Player player(r, audio, *clock);
    // While speech plays, the clock follows the sound card (what is heard is when it was meant to be).
    double sound_from = 0, sound_device_start = 0;
    audio_clock.set_position_source([&]() -> std::optional<TimePoint> {
      if (!audio.playing()) return std::nullopt;
      return TimePoint{} + from_seconds(sound_from + (audio.position() - sound_device_start));
    });
    auto apply = [&](Command c) {
      if (c == Command::Quit) return window.request_close();
      render::StripControl click = clicked_control(c);
      if (click != render::StripControl::None) {
        // A scripted click goes through the same hit test as the mouse.
        glm::vec4 b = strip.button(click);
        double seek = 0;
        click = strip.hit(b.x + b.z / 2, b.y + b.w / 2, r.duration(), &seek);
        c = click == render::StripControl::Play ? Command::Play
            : click == render::StripControl::Pause ? Command::Pause
            : click == render::StripControl::Stop ? Command::Stop
            : click == render::StripControl::Replay ? Command::Replay : Command::None;
      }
      player.apply(c);
      sound_from = player.now();
      sound_device_start = audio.position();
    };
    window.on_key([&](int key, int action) {
      if (action == GLFW_PRESS) apply(key_command(key));
    });
    window.on_mouse_button([&](int button, int action, double x, double y) {
      if (button != GLFW_MOUSE_BUTTON_LEFT || action != GLFW_PRESS) return;
      double seek = 0;
      switch (strip.hit(float(x), float(y), r.duration(), &seek)) {
        case render::StripControl::Play: apply(Command::Play); break;
        case render::StripControl::Pause: apply(Command::Pause); break;
        case render::StripControl::Stop: apply(Command::Stop); break;
        case render::StripControl::Replay: apply(Command::Replay); break;
        case render::StripControl::Seek: player.seek(seek); break;
        default: break;
      }
    });

    const double opened = player.now();
    apply(Command::Play);
    std::vector<bool> done(script.size(), false);
    long frames = 0;
    cv::Mat last;
    while (!window.should_close()) {
      const double since_open = player.now() - opened;
      for (std::size_t k = 0; k < script.size(); ++k) {
        const ScriptedCommand& sc = script[k];
        if (done[k] || (sc.frame >= 0 ? frames < sc.frame : since_open < sc.at)) continue;
        done[k] = true;
        apply(sc.command);
      }
      if (a.quit_after >= 0 && since_open >= a.quit_after) break;
      const double position = player.position();
      std::size_t frame = std::min(r.poses.size() - 1, std::size_t(std::max(0.0, position) * r.fps + 1e-6));
      renderer.set_pose(id, r.poses[frame]);
      renderer.render(0, fw, fh);
      view.playhead = position;
      view.status = std::string(state_name(player.state()));
      strip.draw(overlay, view);
      overlay.draw(0, fw, fh);
      if (!a.screenshot.empty()) last = window.read();
      window.swap_buffers();
      window.poll_events();
      ++frames;
    }
    double seconds = player.now() - opened;
    std::cout << "closed after " << std::fixed << std::setprecision(2) << seconds << " s: " << frames << " frames drawn ("
              << std::setprecision(1) << (seconds > 0 ? double(frames) / seconds : 0.0) << " frames/s), position "
              << std::setprecision(2) << player.position() << " s, " << state_name(player.state()) << "\n";
    if (!a.screenshot.empty() && !last.empty() && !cv::imwrite(a.screenshot, last))
      throw std::runtime_error("cannot write the screenshot " + a.screenshot);
  } catch (const std::exception& e) {
    std::cerr << me << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace dubravka::app
