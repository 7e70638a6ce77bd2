#pragma once
// Script reloading (issue 19): the running kiosk looks at its dialogue script every second or so.
// When the author saves it, the new text is checked: a usable script is staged and takes over at the
// next idle moment (Kiosk::stage_script); a script with errors is refused, every problem goes to the
// log as file:line:column, a kiosk.fault (stage "script") says so on the bus, and the old script keeps
// running until a good one is saved.
#include <filesystem>
#include <string>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"
#include "dubravka/kiosk/kiosk.hpp"

namespace dubravka::kiosk {

class ScriptWatcher {
 public:
  ScriptWatcher(Kiosk& kiosk, Bus& bus, Clock& clock, std::filesystem::path script,
                Duration period = std::chrono::seconds(1));
  // Call on the kiosk's ticking thread: at most once a `period` of clock time it looks at the file.
  void poll();

  int refused() const { return refused_; }
  int staged() const { return staged_; }
  int swapped() const { return swapped_; }

 private:
  Kiosk& kiosk_;
  Bus& bus_;
  Clock& clock_;
  std::filesystem::path script_;
  Duration period_;
  TimePoint next_look_{};
  std::string text_;  // what the running (or staged) script was read from
  std::filesystem::file_time_type mtime_{};
  bool faulted_ = false;
  int refused_ = 0, staged_ = 0, swapped_ = 0;
};

}  // namespace dubravka::kiosk
