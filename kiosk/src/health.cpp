// The kiosk's health report: counts what passes on the bus per interval and names what has stalled.
#include "dubravka/kiosk/health.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

#include <spdlog/spdlog.h>

#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"
#include "dubravka/core/message_types.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::kiosk {

void report_fault(Bus& bus, const Clock& clock, const std::string& stage, bool active, const std::string& detail) {
  if (active) spdlog::warn("kiosk: {}: {}", stage, detail);
  else spdlog::warn("kiosk: {} is back: {}", stage, detail);
  bus.publish(make_message(Fault{stage, active, detail}, "kiosk", clock.now(), clock));
}

double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return static_cast<double>(pages_resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double release_free_memory() {
  const double before = resident_mb();
#ifdef __GLIBC__
  ::malloc_trim(0);
#endif
  return std::max(0.0, before - resident_mb());
}

struct HealthMonitor::State {
  struct Camera {
    std::int64_t frames = 0;        // this interval
    std::optional<TimePoint> last;  // the last frame
    std::string state = "waiting";
    std::optional<TimePoint> since; // when the state began
    bool black = false;
  };
  struct Mic {
    double sum_squares = 0;
    std::int64_t samples = 0, clipped = 0;
    std::optional<TimePoint> last;
    std::string state = "waiting";
    std::optional<TimePoint> since;
  };
  std::mutex mutex;
  std::map<std::string, Camera> cameras;
  std::map<std::string, Mic> mics;
  std::map<std::string, bool> speaking;        // area -> voice active
  std::int64_t results = 0;                    // recognized or refused utterances, this interval
  std::set<std::string> blocks;                // BML blocks started and not ended
  std::int64_t poses = 0;
  std::optional<TimePoint> last_pose;
  std::int64_t frames_drawn = 0;               // by the view, this interval
  std::optional<TimePoint> last_frame;
  std::map<std::string, TimePoint> heartbeats;
  std::map<std::string, std::string> faults;   // stage -> detail
  TimePoint interval_start{};
  std::set<std::string> stalled_before;        // for logging each stall once
};

HealthMonitor::HealthMonitor(Bus& bus, Clock& clock, HealthOptions options)
    : bus_(bus), clock_(clock), options_(std::move(options)), state_(std::make_unique<State>()) {
  State& s = *state_;
  s.interval_start = clock_.now();
  for (const auto& c : options_.cameras) s.cameras[c];
  for (const auto& m : options_.microphones) s.mics[m];
  SubscribeOptions inline_options;
  inline_options.name = "health";
  inline_options.delivery = Delivery::Inline;
  auto on = [&](std::string_view type, std::function<void(const Message&)> f) {
    subscriptions_.push_back(bus_.subscribe(std::string(type), std::move(f), inline_options));
  };
  on(types::kCameraFrame, [this](const Message& m) {
    const auto* f = m.get<VideoFrame>();
    if (!f) return;
    std::lock_guard lock(state_->mutex);
    auto& c = state_->cameras[f->camera];
    ++c.frames;
    c.last = clock_.now();
  });
  on(types::kAudioBlock, [this](const Message& m) {
    const auto* b = m.get<AudioBlock>();
    if (!b) return;
    double sum = 0;
    std::int64_t clipped = 0;
    for (const std::int16_t v : b->samples) {
      sum += static_cast<double>(v) * v;
      clipped += v >= 32700 || v <= -32700;
    }
    std::lock_guard lock(state_->mutex);
    auto& mic = state_->mics[b->microphone];
    mic.sum_squares += sum;
    mic.samples += static_cast<std::int64_t>(b->samples.size());
    mic.clipped += clipped;
    mic.last = clock_.now();
  });
  on(types::kSourceStatus, [this](const Message& m) {
    const auto* st = m.get<SourceStatus>();
    if (!st) return;
    std::string state;
    switch (st->state) {
      case SourceStatus::State::Started:
      case SourceStatus::State::Recovered: state = "running"; break;
      case SourceStatus::State::Ended: state = "ended"; break;
      case SourceStatus::State::Failed: state = "failed: " + st->detail; break;
    }
    // A device that ends while the kiosk runs is worth a line in the journal: it sees or hears less.
    if (st->state == SourceStatus::State::Ended)
      spdlog::warn("kiosk: {} ended ({}); the kiosk goes on without it", st->device, st->detail);
    // Its failure was a warning: so is its end, or the journal says it is still broken.
    if (st->state == SourceStatus::State::Recovered) spdlog::warn("kiosk: {} is back ({})", st->device, st->detail);
    std::lock_guard lock(state_->mutex);
    const TimePoint now = clock_.now();
    if (st->device.rfind("camera.", 0) == 0) {
      auto& c = state_->cameras[st->device.substr(7)];
      c.black = st->state == SourceStatus::State::Failed && st->detail.find("black frames") != std::string::npos;
      c.state = c.black ? "black" : state;
      c.since = now;
    } else if (st->device.rfind("mic.", 0) == 0) {
      auto& mic = state_->mics[st->device.substr(4)];
      mic.state = state;
      mic.since = now;
    }
  });
  on(types::kSpeechActivity, [this](const Message& m) {
    const auto* a = m.get<SpeechActivity>();
    if (!a) return;
    std::lock_guard lock(state_->mutex);
    state_->speaking[a->area] = a->speaking;
  });
  // A speech end is not always followed by a result (a cough, a collision), so results are counted,
  // not matched to ends.
  auto result = [this](const Message&) {
    std::lock_guard lock(state_->mutex);
    ++state_->results;
  };
  on(types::kSpeechRecognized, result);
  on(types::kSpeechUnrecognized, result);
  on(types::kRealizerFeedback, [this](const Message& m) {
    const auto* f = m.get<RealizerFeedback>();
    if (!f || f->kind != "blockProgress") return;
    std::lock_guard lock(state_->mutex);
    if (f->id.ends_with(":start")) state_->blocks.insert(f->block);
    else if (f->id.ends_with(":end")) state_->blocks.erase(f->block);
  });
  on(types::kPose, [this](const Message&) {
    std::lock_guard lock(state_->mutex);
    ++state_->poses;
    state_->last_pose = clock_.now();
  });
  on(types::kFault, [this](const Message& m) {
    const auto* f = m.get<Fault>();
    if (!f) return;
    std::lock_guard lock(state_->mutex);
    if (f->active) state_->faults[f->stage] = f->detail;
    else state_->faults.erase(f->stage);
  });
}

HealthMonitor::~HealthMonitor() {
  stop();
  for (auto& s : subscriptions_) s.unsubscribe();
}

void HealthMonitor::heartbeat(const std::string& stage) {
  std::lock_guard lock(state_->mutex);
  state_->heartbeats[stage] = clock_.now();
}

void HealthMonitor::frame_drawn() { frames_drawn(1); }

void HealthMonitor::frames_drawn(std::int64_t n) {
  if (n <= 0) return;
  std::lock_guard lock(state_->mutex);
  state_->frames_drawn += n;
  state_->last_frame = clock_.now();
}

Health HealthMonitor::report() {
  Health h;
  std::vector<std::string> newly_stalled, moving_again;
  {
    std::lock_guard lock(state_->mutex);
    State& s = *state_;
    const TimePoint now = clock_.now();
    const double seconds = std::max(1e-3, to_seconds(now - s.interval_start));
    h.interval_s = std::round(seconds * 1000) / 1000;
    auto stale = [&](const std::optional<TimePoint>& last, const std::optional<TimePoint>& since) {
      const TimePoint from = last ? *last : since ? *since : s.interval_start;
      return now - from > options_.stall;
    };
    for (auto& [id, c] : s.cameras) {
      CameraHealth ch{id, std::round(10 * c.frames / seconds) / 10, c.state};
      if (c.state == "running" && stale(c.last, c.since)) {
        ch.state = "stalled";
        h.stalled.push_back("camera." + id + ": no frame for " + std::to_string(static_cast<int>(to_seconds(now - (c.last ? *c.last : *c.since)))) + " s");
      }
      if (c.state.rfind("failed", 0) == 0 || c.state == "black") h.faults.push_back("camera." + id + ": " + c.state);
      h.cameras.push_back(ch);
      c.frames = 0;
    }
    for (auto& [id, m] : s.mics) {
      MicrophoneHealth mh{id, -120, 0, m.state};
      if (m.samples > 0) {
        const double rms = std::sqrt(m.sum_squares / static_cast<double>(m.samples)) / 32768.0;
        mh.level_db = std::round(10 * std::max(-120.0, 20 * std::log10(std::max(rms, 1e-6)))) / 10;
        mh.clipped = std::round(1000.0 * static_cast<double>(m.clipped) / static_cast<double>(m.samples)) / 1000;
      }
      if (m.state == "running") {
        if (stale(m.last, m.since)) {
          mh.state = "stalled";
          h.stalled.push_back("mic." + id + ": no audio for " + std::to_string(static_cast<int>(to_seconds(now - (m.last ? *m.last : *m.since)))) + " s");
        } else if (m.samples > 0 && mh.clipped >= options_.clipping_share) {
          mh.state = "clipping";
          h.faults.push_back("mic." + id + ": clipping (" + std::to_string(static_cast<int>(100 * mh.clipped)) + " % of samples at full scale)");
        } else if (m.samples > 0 && mh.level_db < options_.silent_db) {
          mh.state = "silent";
          h.faults.push_back("mic." + id + ": silent (" + std::to_string(static_cast<int>(mh.level_db)) + " dBFS)");
        }
      } else if (m.state.rfind("failed", 0) == 0) {
        h.faults.push_back("mic." + id + ": " + m.state);
      }
      h.microphones.push_back(mh);
      m.sum_squares = 0;
      m.samples = m.clipped = 0;
    }
    if (s.mics.empty()) {
      h.recognizer = "off";
    } else {
      std::string hearing;
      for (const auto& [area, on] : s.speaking)
        if (on) hearing += (hearing.empty() ? "" : " and ") + area;
      h.recognizer = hearing.empty() ? "idle" : "hearing " + hearing;
      if (s.results > 0) h.recognizer += ", " + std::to_string(s.results) + " utterance(s) decoded";
    }
    s.results = 0;
    h.realizer_queue = static_cast<int>(s.blocks.size());
    h.pose_fps = std::round(10 * s.poses / seconds) / 10;
    if (options_.poses && s.last_pose && now - *s.last_pose > options_.stall)
      h.stalled.push_back("pose stream: no pose for " + std::to_string(static_cast<int>(to_seconds(now - *s.last_pose))) + " s");
    h.render_fps = std::round(10 * s.frames_drawn / seconds) / 10;
    if (s.last_frame && now - *s.last_frame > options_.stall)
      h.stalled.push_back("render: no frame drawn for " + std::to_string(static_cast<int>(to_seconds(now - *s.last_frame))) + " s");
    s.frames_drawn = 0;
    for (const auto& [stage, last] : s.heartbeats)
      if (now - last > options_.stall)
        h.stalled.push_back(stage + ": has not ticked for " + std::to_string(static_cast<int>(to_seconds(now - last))) + " s");
    for (const auto& [stage, detail] : s.faults) h.faults.push_back(stage + ": " + detail);
    s.poses = 0;
    s.interval_start = now;
    std::set<std::string> stages;
    for (const auto& st : h.stalled) {
      const std::string stage = st.substr(0, st.find(':'));
      stages.insert(stage);
      if (!s.stalled_before.count(stage)) newly_stalled.push_back(st);
    }
    for (const auto& stage : s.stalled_before)
      if (!stages.count(stage)) moving_again.push_back(stage);
    s.stalled_before = std::move(stages);
  }
  h.rss_mb = std::round(10 * resident_mb()) / 10;
  for (const auto& st : newly_stalled) spdlog::warn("kiosk health: stalled: {}", st);
  for (const auto& stage : moving_again) spdlog::warn("kiosk health: {} is moving again", stage);
  bus_.publish(make_message(h, "health", clock_.now(), clock_));
  return h;
}

void HealthMonitor::start() {
  stop_ = false;
  thread_ = std::thread([this] {
    TimePoint next = clock_.now() + options_.interval;
    while (!stop_) {
      // Short sleeps: stop() is not held up by a long interval.
      if (!clock_.sleep_until(std::min(next, clock_.now() + Duration(std::chrono::milliseconds(100))))) break;
      if (stop_) break;
      if (clock_.now() >= next) {
        report();
        next += options_.interval;
      }
    }
  });
}

void HealthMonitor::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

}  // namespace dubravka::kiosk
