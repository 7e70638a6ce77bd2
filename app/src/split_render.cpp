// `dubravka component render --bus URL --out FILE.mp4`: the renderer as its own process. It knows
// only what the realizer publishes (realizer.pose, and her voice as output.audio.pcm): no BML. The
// session's start comes from the inputs' hello; the video ends at the session's end (the inputs' end),
// or at the newest pose on SIGINT/SIGTERM or --seconds.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/time.hpp"
#include "dubravka/kiosk/kiosk_view.hpp"
#include "dubravka/mqtt/split_messages.hpp"
#include "split_component.hpp"
#include "split_link.hpp"

namespace dubravka::app {

using mqtt::SplitControl;

namespace {

struct RenderState {
  std::mutex mutex;
  std::condition_variable changed;
  std::optional<std::int64_t> start_ns;  // the session's start, from the inputs' hello
  std::optional<std::int64_t> played_ns;  // the session time the inputs replayed, from their end
  bool realizer_done = false;            // the realizer's end: its last pose and voice are out
  bool built = false;                    // the view exists: a later hello is answered with ready
  TimePoint newest{};                    // the newest pose seen
  int sample_rate = 0;
  std::vector<std::int16_t> voice;  // her voice from the session's start, mixed at each piece's origin
};

// One piece of her voice into the track, at its origin (as the one-process kiosk's timeline mixes it).
void mix(RenderState& st, const mqtt::AgentPcm& a, TimePoint origin) {
  if (st.sample_rate == 0) st.sample_rate = a.sample_rate;
  if (a.sample_rate != st.sample_rate || a.samples.empty()) return;  // espeak-ng speaks at one rate
  const double at_s = std::max(0.0, to_seconds(origin - from_ns(*st.start_ns)));
  const auto at = static_cast<std::size_t>(at_s * st.sample_rate + 0.5);
  if (st.voice.size() < at + a.samples.size()) st.voice.resize(at + a.samples.size(), 0);
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    st.voice[at + i] = static_cast<std::int16_t>(std::clamp(st.voice[at + i] + a.samples[i], -32768, 32767));
}

}  // namespace

int run_render_component(const ComponentOptions& o) {
  const std::string who = "dubravka component render";
  if (o.out.empty() && !o.window) {
    std::cerr << who << ": --out FILE.mp4 or --window is required\n";
    return 2;
  }
  try {
    kiosk::validate(o.view);
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return 2;
  }
  // Live (split_live.cpp): the wall clock, her poses drawn as they come.
  VirtualClock session_clock;
  SystemClock wall;
  Clock& clock = o.live ? static_cast<Clock&>(wall) : session_clock;
  std::unique_ptr<SplitLink> link = connect_or_say(o.bus, "render", clock, who);
  if (!link) return 2;
  link->follow({"realizer"});
  RenderState st;
  std::vector<Subscription> subs;
  subs.push_back(link->on_control([&](const SplitControl& c) {
    std::unique_lock lock(st.mutex);
    if (c.what == "hello" && is_source_role(c.from) && st.built) {
      lock.unlock();
      link->send_control("ready");  // the inputs ask until everyone they wait for has answered
      return;
    }
    if (c.what == "hello" && is_source_role(c.from) && !st.start_ns) {
      st.start_ns = c.detail.value("start_ns", std::int64_t{0});
    } else if (c.what == "end" && is_source_role(c.from)) {
      st.played_ns = c.detail.value("played_ns", std::int64_t{0});
    } else if (c.what == "end" && c.from == "realizer") {
      st.realizer_done = true;
    } else {
      return;
    }
    st.changed.notify_all();
  }, "render control"));
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  now.name = "render voice";
  subs.push_back(link->subscribe(std::string(mqtt::AgentPcm::kType), [&](const Message& m) {
    std::lock_guard lock(st.mutex);
    if (const auto* a = m.get<mqtt::AgentPcm>(); a && st.start_ns) mix(st, *a, m.origin);
  }, now));
  now.name = "render newest pose";
  subs.push_back(link->subscribe(std::string(types::kPose), [&](const Message& m) {
    std::lock_guard lock(st.mutex);
    st.newest = std::max(st.newest, m.origin);
  }, now));
  if (o.live) {
    std::lock_guard lock(st.mutex);
    st.start_ns = to_ns(wall.now());
  } else {
    std::cerr << who << ": waiting for the inputs' hello on " << link->mqtt().prefix() << "\n";
  }
  {
    std::unique_lock lock(st.mutex);
    for (int i = 0; !st.start_ns && !g_component_stop; ++i) {
      if (i % 5 == 4) {  // started after the inputs' hellos: ask for one
        lock.unlock();
        link->send_control("join");
        lock.lock();
      }
      st.changed.wait_for(lock, std::chrono::milliseconds(100));
    }
    if (g_component_stop) return 0;
  }
  const TimePoint start = from_ns(*st.start_ns);
  if (!o.live) session_clock.set(start);
  kiosk::ViewOptions view = o.view;
  // Live, the frames drawn are counted to the inputs' health monitor (render_fps, a stalled view).
  std::atomic<std::int64_t> drawn{0};
  if (o.live) view.on_frame = [&drawn] { ++drawn; };
  auto report_frames = [&] {
    if (const std::int64_t n = drawn.exchange(0); n > 0) link->send_control("frames", {{"frames", n}});
  };
  std::unique_ptr<kiosk::VideoView> video;
  if (!o.window) {
    try {
      video = std::make_unique<kiosk::VideoView>(*link, start, o.out, view);
    } catch (const std::exception& e) {
      std::cerr << who << ": --out " << o.out << ": " << e.what() << "\n";
      return 2;
    }
  }
  {
    std::lock_guard lock(st.mutex);
    st.built = true;
  }
  link->send_control("ready");  // the inputs (with --await render) start only now: no frame is missed
  const TimePoint began = wall.now();
  auto until_the_end = [&] {
    TimePoint next_count = wall.now() + std::chrono::seconds(1);
    std::unique_lock lock(st.mutex);
    while (!st.realizer_done && !g_component_stop) {
      if (o.seconds > 0 && wall.now() - began >= from_seconds(o.seconds)) break;
      st.changed.wait_for(lock, std::chrono::milliseconds(100));
      if (o.live && wall.now() >= next_count) {
        next_count = wall.now() + std::chrono::seconds(1);
        lock.unlock();  // the control handler takes the lock on the network thread
        report_frames();
        lock.lock();
      }
    }
  };
  if (o.window) {
    int status = 0;
    long frames = 0;
    try {
      const kiosk::WindowResult w = kiosk::show_in_window(*link, view, o.fullscreen, until_the_end, [] { g_component_stop = true; });
      frames = w.frames;
      std::cerr << who << ": window: " << w.frames << " frames in " << w.seconds << " s\n";
    } catch (const std::exception& e) {
      std::cerr << who << ": no window: " << e.what() << "\n";
      status = 2;
    }
    link->send_control("end", {{"window", status == 0}, {"frames", frames}});
    link->shutdown();
    for (auto& s : subs) s.unsubscribe();
    return status;
  }
  until_the_end();
  std::unique_lock lock(st.mutex);
  const TimePoint end = o.live                              ? std::max(wall.now(), start)
                        : st.played_ns && st.realizer_done ? start + Duration(*st.played_ns)
                                                            : std::max(st.newest, start);
  const std::vector<std::int16_t> voice = st.voice;
  const int rate = st.sample_rate > 0 ? st.sample_rate : 22050;
  lock.unlock();
  int status = 0;
  nlohmann::json detail = nlohmann::json::object();
  try {
    const kiosk::VideoResult v = video->finish(end, voice, rate);
    std::cerr << who << ": video: " << v.frames << " frames drawn in " << v.draw_seconds << " s, " << v.video
              << (v.muxed ? " with her voice" : "") << "\n";
    if (!v.muxed) {
      std::cerr << who << ": " << v.warning << "\n";
      status = 1;
    }
    detail = {{"frames", v.frames}, {"draw_seconds", v.draw_seconds}, {"video", v.video}, {"muxed", v.muxed},
              {"voice_seconds", static_cast<double>(voice.size()) / rate}};
  } catch (const std::exception& e) {
    std::cerr << who << ": --out " << o.out << ": " << e.what() << "\n";
    detail = {{"error", e.what()}};
    status = 1;
  }
  link->send_control("end", detail);
  link->close(subs, std::cerr, who);
  return status;
}

}  // namespace dubravka::app
