#include "dubravka/kiosk/kiosk_view.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/pose.hpp"
#include "dubravka/realizer/speech/audio.hpp"
#include "dubravka/render/frame_writer.hpp"  // mux_audio
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/quality.hpp"
#include "view_health.hpp"
#include "view_inset.hpp"
#include "view_stage.hpp"

namespace dubravka::kiosk {
namespace {

// The inset waits this long behind the poses: the speech detector decides a start a little after it
// (its origin is earlier than its publication), and a frame must not be drawn before it is known.
constexpr Duration kInsetLag = std::chrono::seconds(1);

struct TimedPose {
  TimePoint origin;
  CharacterPose pose;
};

}  // namespace

void validate(const ViewOptions& options) {
  parse_size(options.size);
  if (!render::parse_framing(options.framing)) throw std::invalid_argument("bad framing '" + options.framing + "' (full, upper or face)");
  if (!render::parse_quality(options.quality)) throw std::invalid_argument("bad quality '" + options.quality + "' (auto, full or fast)");
  if (!(options.fps >= 1 && options.fps <= 240)) throw std::invalid_argument("bad frame rate (1 to 240 frames/s)");
}

struct VideoView::Impl {
  ViewOptions options;
  cv::Size size;
  TimePoint start;
  std::filesystem::path out;
  std::unique_ptr<InsetState> inset;
  std::unique_ptr<HealthPanel> health;
  Subscription poses_sub;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<TimedPose> poses;
  TimePoint newest{};
  bool have_pose = false;
  std::optional<TimePoint> end;  // set by finish(): draw up to here, then stop
  std::thread thread;
  std::exception_ptr failure;
  std::string describe;
  int frames = 0;
  double draw_seconds = 0;

  void draw_all() {
    const auto began = std::chrono::steady_clock::now();  // a measurement for the user, not session time
    render::OffscreenRenderer off(size, render::RendererOptions{}, render::offline_quality(options.quality));
    Stage stage(off.renderer(), options, float(size.width) / float(size.height));
    render::FrameWriter writer(out, options.fps, size, {.preset = "veryfast"});  // a quarter of medium's CPU
    std::unique_ptr<render::Overlay> overlay;  // needs the context just made
    if (health) overlay = std::make_unique<render::Overlay>();
    describe = writer.describe();
    const Duration lag = inset ? kInsetLag : Duration::zero();
    std::optional<CharacterPose> current;
    for (long k = 0;; ++k) {
      const TimePoint t = start + from_seconds(double(k) / options.fps);
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return end || (have_pose && newest >= t + lag); });
        if (end && t > *end) break;
        // The pose in force at t: the newest at or before it (a tolerance for rounding).
        while (!poses.empty() && poses.front().origin <= t + std::chrono::microseconds(100)) {
          current = std::move(poses.front().pose);
          poses.pop_front();
        }
      }
      if (current) stage.show(*current);
      cv::Mat frame = overlay ? off.render([&](unsigned fb, int w, int h) {
        health->queue(*overlay, w, h, t);
        overlay->draw(fb, w, h);
      })
                              : off.render();
      if (inset) inset->draw(frame, t);
      writer.write(frame);
      ++frames;
      if (options.on_frame) options.on_frame();
    }
    writer.close();
    draw_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  }
};

VideoView::VideoView(Bus& bus, TimePoint start, std::filesystem::path out, ViewOptions options)
    : impl_(std::make_unique<Impl>()) {
  validate(options);
  Impl& s = *impl_;
  s.options = std::move(options);
  s.size = parse_size(s.options.size);
  s.start = start;
  s.out = std::move(out);
  if (s.options.inset) s.inset = std::make_unique<InsetState>(bus, s.options.cameras, s.size.width / 4);
  if (s.options.health_overlay) s.health = std::make_unique<HealthPanel>(bus);
  s.poses_sub = subscribe_poses(bus, [&s](const Message& m, const CharacterPose& p) {
    {
      std::lock_guard lock(s.mutex);
      s.poses.push_back({m.origin, p});
      s.newest = m.origin;
      s.have_pose = true;
    }
    s.changed.notify_one();
  });
  s.thread = std::thread([&s] {
    try {
      s.draw_all();
    } catch (...) {
      s.failure = std::current_exception();
    }
  });
}

VideoView::~VideoView() {
  if (impl_->thread.joinable()) {
    {
      std::lock_guard lock(impl_->mutex);
      impl_->end = impl_->start;  // nothing more
    }
    impl_->changed.notify_one();
    impl_->thread.join();
  }
}

VideoResult VideoView::finish(TimePoint end, const std::vector<std::int16_t>& voice, int sample_rate) {
  Impl& s = *impl_;
  s.poses_sub.unsubscribe();
  {
    std::lock_guard lock(s.mutex);
    s.end = end;
  }
  s.changed.notify_one();
  s.thread.join();
  if (s.failure) std::rethrow_exception(s.failure);
  VideoResult r;
  r.frames = s.frames;
  r.draw_seconds = s.draw_seconds;
  r.video = s.describe;
  r.wav = std::filesystem::path(s.out).replace_extension(".wav");
  realizer::speech::AudioBuffer audio;
  audio.samples = voice;
  audio.sample_rate = sample_rate > 0 ? sample_rate : 22050;
  // At least the video's length, so the sound track is never shorter than the pictures.
  audio.samples.resize(std::max(audio.samples.size(), std::size_t(to_seconds(end - s.start) * audio.sample_rate)), 0);
  std::string error;
  if (!realizer::speech::write_wav(r.wav, audio, &error)) throw std::runtime_error(error);
  r.muxed = render::mux_audio(s.out, r.wav, &r.warning);
  return r;
}

}  // namespace dubravka::kiosk
