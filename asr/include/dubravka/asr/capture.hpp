#pragma once
// Runs audio sources and publishes what they deliver on the bus: input.audio.block (origin = capture
// time of the first sample; source "mic.<id>") and input.source.status when a source starts, ends,
// fails or comes back. A failing live source (a device) is reported, retried every `retry` and
// announced as recovered when it works again; the other sources go on meanwhile. Files and
// recordings are read in lockstep on one thread (so two channels stay aligned), as fast as possible
// or paced in real time.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "dubravka/asr/audio_source.hpp"
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::asr {

struct CaptureOptions {
  Duration retry = std::chrono::seconds(2);
  int max_attempts = 0;        // live sources: give up after this many failed opens in a row (0: never)
  bool realtime = false;       // pace files in real time on `clock` (as a device would deliver)
};

class Capture {
 public:
  Capture(Bus& bus, Clock& clock, CaptureOptions options = {});
  ~Capture();  // stops and joins
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  void add(std::unique_ptr<AudioSource> source);
  void start();
  // Blocks until every non-live source has ended (live ones run until stop()).
  void wait_files();
  void stop();

  struct Stats {
    std::int64_t blocks = 0;
    std::int64_t failures = 0;
    std::int64_t recoveries = 0;
  };
  Stats stats() const;

 private:
  void run_live(AudioSource& source);
  void run_files(std::vector<AudioSource*> sources);
  void status(const AudioSource& source, int state, const std::string& detail);
  void publish(const AudioSource& source, AudioChunk chunk);

  Bus& bus_;
  Clock& clock_;
  CaptureOptions options_;
  std::vector<std::unique_ptr<AudioSource>> sources_;
  std::vector<std::thread> threads_;
  std::thread files_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> blocks_{0}, failures_{0}, recoveries_{0};
};

}  // namespace dubravka::asr
