#pragma once
// The player's transport: where playback is (seconds into the realization) at a given clock reading, and
// the play / pause / stop / replay / seek commands. Reaching the end stops at the last frame.
#include <algorithm>
#include <string_view>

namespace dubravka::app {

class Transport {
 public:
  enum class State { Stopped, Playing, Paused };
  explicit Transport(double duration) : duration_(std::max(0.0, duration)) {}

  double position(double now) const {
    if (state_ != State::Playing) return origin_;
    return std::min(duration_, origin_ + (now - started_));
  }
  State state(double now) const { return state_ == State::Playing && position(now) >= duration_ ? State::Stopped : state_; }
  bool at_end(double now) const { return position(now) >= duration_; }

  void play(double now) {
    if (state_ == State::Playing && !at_end(now)) return;
    if (at_end(now)) origin_ = 0;  // play after the end starts over
    state_ = State::Playing;
    started_ = now;
  }
  void pause(double now) {
    if (state_ != State::Playing) return;
    origin_ = position(now);
    state_ = State::Paused;
  }
  void stop() {
    state_ = State::Stopped;
    origin_ = 0;
  }
  void replay(double now) {
    stop();
    play(now);
  }
  void seek(double t, double now) {
    origin_ = std::clamp(t, 0.0, duration_);
    started_ = now;
  }

 private:
  double duration_;
  State state_ = State::Stopped;
  double origin_ = 0;   // position when playing started or was frozen
  double started_ = 0;  // clock reading when playing started
};

inline std::string_view state_name(Transport::State s) {
  switch (s) {
    case Transport::State::Playing: return "playing";
    case Transport::State::Paused: return "paused";
    default: return "stopped";
  }
}

}  // namespace dubravka::app
