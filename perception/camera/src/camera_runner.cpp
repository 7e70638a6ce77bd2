// The CameraRunner: publishes a source's frames and keeps the rest of the system informed when the
// source fails, stalls, turns black or comes back.
#include <algorithm>

#include <spdlog/spdlog.h>

#include "dubravka/core/message.hpp"
#include "dubravka/perception/camera.hpp"

namespace dubravka::perception {

CameraRunner::CameraRunner(std::unique_ptr<FrameSource> source, Bus& bus, Clock& clock, CameraRunnerOptions options)
    : source_(std::move(source)), bus_(bus), clock_(clock), options_(options) {}

CameraRunner::~CameraRunner() {
  stop();
  join();
}

void CameraRunner::start() { thread_ = std::thread([this] { run(); }); }

void CameraRunner::stop() { stop_ = true; }

void CameraRunner::join() {
  if (thread_.joinable()) thread_.join();
}

CameraRunnerStats CameraRunner::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void CameraRunner::publish_status(SourceStatus::State state, const std::string& detail) {
  const std::string device = "camera." + source_->id();
  bus_.publish(make_message(SourceStatus{device, state, detail}, device, clock_.now(), clock_));
}

bool CameraRunner::wait_retry(int attempt) {
  if (stop_) return false;
  if (options_.max_attempts > 0 && attempt >= options_.max_attempts) {
    spdlog::error("camera {}: giving up after {} attempts", source_->id(), attempt);
    return false;
  }
  Duration wait = options_.retry_initial;
  for (int i = 1; i < attempt && wait < options_.retry_max; ++i) wait *= 2;
  wait = std::min(wait, options_.retry_max);
  spdlog::info("camera {}: trying {} again in {:.1f} s", source_->id(), source_->describe(), to_seconds(wait));
  return clock_.sleep_until(clock_.now() + wait) && !stop_;
}

void CameraRunner::run() {
  const std::string device = "camera." + source_->id();
  bool was_running = false;  // frames flowed before: a later success is a recovery
  bool failed = false;       // the last state announced was a failure
  int attempt = 0;           // failures since the last frame: a device that opens but delivers
                             // nothing backs off like one that does not open, and is reported once
  while (!stop_) {
    std::string error;
    if (!source_->open(error)) {
      ++attempt;
      {
        std::lock_guard lock(stats_mutex_);
        ++stats_.open_failures;
      }
      if (!failed) {
        spdlog::error("camera {}: {}", source_->id(), error);
        publish_status(SourceStatus::State::Failed, error);
      }
      failed = true;
      if (!source_->live() && !options_.retry_files) break;
      if (!wait_retry(attempt)) break;
      continue;
    }
    if (!was_running && !failed) publish_status(SourceStatus::State::Started, source_->describe());
    int black_run = 0;
    bool black_reported = false;
    bool ended = false;
    bool broke = false;
    while (!stop_) {
      CapturedFrame frame;
      const auto t0 = std::chrono::steady_clock::now();
      ReadResult r = source_->read(frame);
      const auto t1 = std::chrono::steady_clock::now();
      if (r.status == ReadStatus::End) {
        ended = true;
        spdlog::info("camera {}: {}", source_->id(), r.detail);
        publish_status(SourceStatus::State::Ended, r.detail);
        break;
      }
      if (r.status == ReadStatus::Failed) {
        broke = true;
        if (!failed) {
          spdlog::error("camera {}: {}", source_->id(), r.detail);
          publish_status(SourceStatus::State::Failed, r.detail);
          std::lock_guard lock(stats_mutex_);
          ++stats_.failures;
        }
        failed = true;
        break;
      }
      if (failed) {
        // The first frame after a failure: the camera is back (announced now, not at the reopening,
        // so a device that opens but stays dark is not announced as back every retry).
        if (was_running) {
          spdlog::info("camera {}: {} is back", source_->id(), source_->describe());
          publish_status(SourceStatus::State::Recovered, source_->describe() + " is back");
          std::lock_guard lock(stats_mutex_);
          ++stats_.recoveries;
        } else {
          publish_status(SourceStatus::State::Recovered, source_->describe() + " opened");
        }
        failed = false;
      }
      attempt = 0;
      was_running = true;
      if (options_.follow) options_.follow->set(frame.time);
      const bool black = is_black_frame(frame.image, options_.black_level);
      {
        std::lock_guard lock(stats_mutex_);
        ++stats_.frames;
        stats_.decode += t1 - t0;
        if (black) ++stats_.black_frames;
      }
      if (black) {
        if (++black_run == options_.black_frames_to_report && !black_reported) {
          const std::string detail = source_->describe() + " delivers black frames (lens covered, lights off or no signal)";
          spdlog::warn("camera {}: {}", source_->id(), detail);
          publish_status(SourceStatus::State::Failed, detail);
          black_reported = true;
        }
      } else {
        if (black_reported) {
          spdlog::info("camera {}: picture is back after {} black frames", source_->id(), black_run);
          publish_status(SourceStatus::State::Recovered, "picture is back after " + std::to_string(black_run) + " black frames");
        }
        black_run = 0;
        black_reported = false;
      }
      VideoFrame vf{source_->id(), frame.index, std::move(frame.image)};
      bus_.publish(make_message(std::move(vf), device, frame.time, clock_));
    }
    source_->close();
    if (ended) break;
    if (broke) {
      if (!source_->live() && !options_.retry_files) break;
      ++attempt;
      if (!wait_retry(attempt)) break;
    }
  }
  bus_.end_of_stream(device);
}

}  // namespace dubravka::perception
