#pragma once
// The only way components learn the time. Live runs use SystemClock; replay and tests use
// VirtualClock, so a replayed session gives the same result on every run.
#include <condition_variable>
#include <mutex>

#include "dubravka/core/time.hpp"

namespace dubravka {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimePoint now() const = 0;
  // Blocks until now() >= t. Returns false when woken early by interrupt() (shutdown).
  virtual bool sleep_until(TimePoint t) = 0;
  // Wakes every sleeper; later sleeps return at once with false.
  virtual void interrupt() = 0;
};

class SystemClock final : public Clock {
 public:
  TimePoint now() const override;
  bool sleep_until(TimePoint t) override;
  void interrupt() override;

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool interrupted_ = false;
};

// Moves only when told to: set() / advance(), e.g. by the session reader from recording stamps.
// Time never goes backwards; an earlier set() is ignored and reported by its return value.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(TimePoint start = TimePoint{});
  TimePoint now() const override;
  bool sleep_until(TimePoint t) override;
  void interrupt() override;

  bool set(TimePoint t);
  void advance(Duration d);

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  TimePoint now_;
  bool interrupted_ = false;
};

}  // namespace dubravka
