#pragma once
// The session timeline: one self-contained HTML page (inline SVG, CSS and a small script, nothing
// fetched) with one time axis and a row per thing that happened: each user's presence and attention,
// voice activity and recognized words; the dialogue state; the agent's lines with their addressee;
// her behaviours (gaze from the BML and, when present, from the pose stream's gaze channels; gestures,
// face, locomotion); and each expectation's window, met or not. Hovering shows the details.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/bus.hpp"
#include "dubravka/kiosk/session_check.hpp"

namespace dubravka::kiosk {

struct TimelinePage {
  std::string title;                  // e.g. the session's name
  double duration_s = 0;              // the time axis' length; 0: up to the last message
  std::vector<CheckResult> results;   // expectations with their verdicts (may be empty)
};

class TimelineRecorder {
 public:
  // Collects from the bus from now on (attach before replaying).
  TimelineRecorder(Bus& bus, TimePoint session_start);
  // Collects only what add() is given (an event log read back).
  explicit TimelineRecorder(TimePoint session_start);
  ~TimelineRecorder();
  TimelineRecorder(const TimelineRecorder&) = delete;
  TimelineRecorder& operator=(const TimelineRecorder&) = delete;

  void add(const Message& message);  // thread-safe; ignores types the page does not show
  double last_seconds() const;       // the latest message time seen, from the session start

  std::string html(const TimelinePage& page) const;
  // Writes html(); false with `error` naming the file when it cannot be written.
  bool write(const std::filesystem::path& file, const TimelinePage& page, std::string* error) const;

  struct Data;

 private:
  std::unique_ptr<Data> data_;
  std::vector<Subscription> subscriptions_;
};

}  // namespace dubravka::kiosk
