#include "dubravka/core/clock.hpp"

namespace dubravka {

// The one place that reads the operating system's clock.
TimePoint SystemClock::now() const {
  return std::chrono::time_point_cast<Duration>(std::chrono::system_clock::now());
}

bool SystemClock::sleep_until(TimePoint t) {
  std::unique_lock lock(mutex_);
  wake_.wait_until(lock, t, [&] { return interrupted_; });
  return !interrupted_;
}

void SystemClock::interrupt() {
  {
    std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  wake_.notify_all();
}

VirtualClock::VirtualClock(TimePoint start) : now_(start) {}

TimePoint VirtualClock::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

bool VirtualClock::sleep_until(TimePoint t) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return interrupted_ || now_ >= t; });
  return !interrupted_;
}

void VirtualClock::interrupt() {
  {
    std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  changed_.notify_all();
}

bool VirtualClock::set(TimePoint t) {
  {
    std::lock_guard lock(mutex_);
    if (t < now_) return false;
    now_ = t;
  }
  changed_.notify_all();
  return true;
}

void VirtualClock::advance(Duration d) {
  {
    std::lock_guard lock(mutex_);
    if (d > Duration::zero()) now_ += d;
  }
  changed_.notify_all();
}

}  // namespace dubravka
