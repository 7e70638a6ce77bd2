#include "dubravka/asr/capture.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "dubravka/core/media.hpp"
#include "dubravka/core/message.hpp"

namespace dubravka::asr {

Capture::Capture(Bus& bus, Clock& clock, CaptureOptions options) : bus_(bus), clock_(clock), options_(options) {}

Capture::~Capture() { stop(); }

void Capture::add(std::unique_ptr<AudioSource> source) { sources_.push_back(std::move(source)); }

void Capture::status(const AudioSource& source, int state, const std::string& detail) {
  SourceStatus s;
  s.device = "mic." + source.microphone();
  s.state = static_cast<SourceStatus::State>(state);
  s.detail = detail;
  bus_.publish(make_message(std::move(s), "mic." + source.microphone(), clock_.now(), clock_));
}

void Capture::publish(const AudioSource& source, AudioChunk chunk) {
  AudioBlock b;
  b.microphone = source.microphone();
  b.area = source.area();
  b.sample_rate = kSampleRate;
  b.first_sample = chunk.first_sample;
  b.samples = std::move(chunk.samples);
  bus_.publish(make_message(std::move(b), "mic." + source.microphone(), chunk.time, clock_));
  ++blocks_;
}

void Capture::start() {
  std::vector<AudioSource*> files;
  for (auto& s : sources_) {
    if (s->live()) {
      threads_.emplace_back([this, src = s.get()] { run_live(*src); });
    } else {
      files.push_back(s.get());
    }
  }
  if (!files.empty()) files_thread_ = std::thread([this, files] { run_files(files); });
}

void Capture::run_live(AudioSource& source) {
  const std::string name = "mic." + source.microphone();
  bool ever_opened = false;
  int attempts = 0;
  bool reported_failure = false;
  while (!stop_) {
    try {
      source.open();
      attempts = 0;
      if (reported_failure) {
        ++recoveries_;
        spdlog::info("{}: audio is back", name);
        status(source, static_cast<int>(SourceStatus::State::Recovered), "capturing again");
      } else if (!ever_opened) {
        status(source, static_cast<int>(SourceStatus::State::Started), "capturing");
      }
      ever_opened = true;
      reported_failure = false;
      while (!stop_) {
        auto chunk = source.read();
        if (!chunk) {
          source.close();
          status(source, static_cast<int>(SourceStatus::State::Ended), "end of stream");
          bus_.end_of_stream(name);
          return;
        }
        publish(source, std::move(*chunk));
      }
      source.close();
      return;
    } catch (const SourceError& e) {
      source.close();
      ++failures_;
      ++attempts;
      if (!reported_failure) {
        spdlog::warn("{}: {} (retrying every {:.1f} s; the other microphones go on)", name, e.what(), to_seconds(options_.retry));
        status(source, static_cast<int>(SourceStatus::State::Failed), e.what());
        reported_failure = true;
      }
      if (options_.max_attempts > 0 && attempts >= options_.max_attempts) {
        spdlog::error("{}: giving up after {} attempts", name, attempts);
        status(source, static_cast<int>(SourceStatus::State::Ended), std::string("gave up: ") + e.what());
        bus_.end_of_stream(name);
        return;
      }
      // Wait in short slices so that stop() is not held up by a long retry interval.
      const TimePoint deadline = clock_.now() + options_.retry;
      while (!stop_ && clock_.now() < deadline)
        if (!clock_.sleep_until(std::min(deadline, clock_.now() + Duration(std::chrono::milliseconds(50))))) return;
    }
  }
}

void Capture::run_files(std::vector<AudioSource*> sources) {
  std::vector<AudioSource*> open;
  for (auto* s : sources) {
    try {
      s->open();
      status(*s, static_cast<int>(SourceStatus::State::Started), "reading");
      open.push_back(s);
    } catch (const SourceError& e) {
      ++failures_;
      spdlog::error("mic.{}: {}", s->microphone(), e.what());
      status(*s, static_cast<int>(SourceStatus::State::Failed), e.what());
      bus_.end_of_stream("mic." + s->microphone());
    }
  }
  bool have_first = false;
  TimePoint first_time{}, wall_start{};
  while (!open.empty() && !stop_) {
    for (std::size_t i = 0; i < open.size();) {
      AudioSource* s = open[i];
      try {
        auto chunk = s->read();
        if (!chunk) {
          s->close();
          status(*s, static_cast<int>(SourceStatus::State::Ended), "end of file");
          bus_.end_of_stream("mic." + s->microphone());
          open.erase(open.begin() + static_cast<std::ptrdiff_t>(i));
          continue;
        }
        if (options_.realtime) {
          if (!have_first) {
            have_first = true;
            first_time = chunk->time;
            wall_start = clock_.now();
          }
          // A block is available once its last sample has been captured.
          const Duration len(static_cast<std::int64_t>(chunk->samples.size()) * 1'000'000'000 / kSampleRate);
          if (!clock_.sleep_until(wall_start + (chunk->time - first_time) + len)) return;
        }
        publish(*s, std::move(*chunk));
        ++i;
      } catch (const SourceError& e) {
        ++failures_;
        s->close();
        spdlog::warn("mic.{}: {}", s->microphone(), e.what());
        status(*s, static_cast<int>(SourceStatus::State::Failed), e.what());
        bus_.end_of_stream("mic." + s->microphone());
        open.erase(open.begin() + static_cast<std::ptrdiff_t>(i));
      }
    }
  }
}

void Capture::wait_files() {
  if (files_thread_.joinable()) files_thread_.join();
}

void Capture::stop() {
  stop_ = true;
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  if (files_thread_.joinable()) files_thread_.join();
}

Capture::Stats Capture::stats() const { return {blocks_.load(), failures_.load(), recoveries_.load()}; }

}  // namespace dubravka::asr
