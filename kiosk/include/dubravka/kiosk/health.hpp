#pragma once
// The kiosk's health (issue 19): watches the bus (frames, audio, source states, speech, the realizer's
// feedback, the pose stream, fault reports) and every `interval` publishes a kiosk.health message
// (core/health_messages.hpp). A stage that should be moving and is not (a started camera without
// frames, a microphone without audio, a pose stream that stopped, a view that stopped drawing, a
// pipeline loop that no longer ticks) is named in it and in the log, and so is its recovery. It runs on its own
// thread so that it still reports when the pipeline's thread is the one that hangs.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/core/health_messages.hpp"

namespace dubravka::kiosk {

// Publishes a kiosk.fault and logs it, its start and its end (the recovery) both as warnings: the
// journal keeps warnings by default (--log-level warn), and a fault without its end reads as ongoing.
void report_fault(Bus& bus, const Clock& clock, const std::string& stage, bool active, const std::string& detail);

struct HealthOptions {
  Duration interval = std::chrono::seconds(5);
  Duration stall = std::chrono::seconds(3);   // a stage that should move and has not for this long
  double silent_db = -70;                     // a microphone quieter than this over an interval is silent
  double clipping_share = 0.05;               // this share of samples at full scale: clipping
  std::vector<std::string> cameras;           // ids expected (reported "waiting" until they start)
  std::vector<std::string> microphones;
  bool poses = true;                          // a pose stream is expected
};

class HealthMonitor {
 public:
  HealthMonitor(Bus& bus, Clock& clock, HealthOptions options);
  ~HealthMonitor();
  HealthMonitor(const HealthMonitor&) = delete;
  HealthMonitor& operator=(const HealthMonitor&) = delete;

  // The pipeline loop calls this every time round: a loop that stops calling it is named as stalled.
  void heartbeat(const std::string& stage = "pipeline");
  // The view calls this for every frame it draws (ViewOptions::on_frame): the render rate in the report;
  // once drawing has begun, a view that stops drawing is named as stalled ("render").
  void frame_drawn();
  // `n` frames a view in another process drew since its last count (the split kiosk's render component).
  void frames_drawn(std::int64_t n);
  // Makes and publishes one report of the interval since the last one (tests call this directly).
  Health report();
  // Reports every interval on a thread of its own until stop().
  void start();
  void stop();

  struct State;

 private:
  Bus& bus_;
  Clock& clock_;
  HealthOptions options_;
  std::unique_ptr<State> state_;
  std::vector<Subscription> subscriptions_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Resident memory of this process in MB (from /proc/self/statm); 0 when unknown.
double resident_mb();

// Gives the pages of freed heap memory back to the system (glibc's malloc_trim): glibc returns only
// the top of its heap by itself, and a visit's freed working set (decoding, synthesis, frames) stays
// resident below whatever small block is still in use above it. Returns the resident MB released.
double release_free_memory();

}  // namespace dubravka::kiosk
