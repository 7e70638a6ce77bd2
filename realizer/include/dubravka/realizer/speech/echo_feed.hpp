#pragma once
// Her voice as the recognizer's echo reference (output.audio.block): sent in pieces a little ahead of
// when they play, so that a pause or a cut (a visitor's barge-in, an interrupt) takes the rest back
// before it is sent. The recognizer then subtracts what she really says, not the whole line she began.
//
// Locking: play() and stop() only note what is due (they run inside the recognizer's result handler:
// his result -> the dialogue's bmla:interrupt -> the realizer's pause or resume -> here, with the
// recognizer's own lock held); send() publishes, with no lock of ours held, from the thread that ticks.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::realizer::speech {

class EchoFeed {
 public:
  // `ahead`: seconds of her voice sent before they play (more than the time between two ticks plus a
  // microphone block, so the reference is there before the microphone's audio of the same moment).
  explicit EchoFeed(double ahead = 0.25) : ahead_(ahead) {}
  void attach(Bus& bus, Clock& clock);
  bool attached() const { return bus_ && clock_; }

  // `samples[first..]` of the block's line play from `origin` (realizer global time `at`) on.
  void play(const std::string& block, std::shared_ptr<const std::vector<std::int16_t>> samples, int sample_rate,
            std::size_t first, TimePoint origin, double at);
  // The block's line stops at realizer global time `global` (paused or cut): nothing after it is sent.
  void stop(const std::string& block, double global);
  // Publishes what plays until now + ahead. Call with no lock held that a bus handler takes.
  void send();
  // Samples of lines still to send (0 once everything due was sent or stopped).
  std::size_t pending() const;

 private:
  struct Piece {
    std::string block;
    std::shared_ptr<const std::vector<std::int16_t>> samples;
    int rate = 22050;
    std::size_t first = 0, next = 0, end = 0;  // [next, end) still to send; `first` plays at `origin`
    TimePoint origin;
    double at = 0;
  };
  double ahead_;
  Bus* bus_ = nullptr;
  Clock* clock_ = nullptr;
  mutable std::mutex mutex_;
  std::vector<Piece> pieces_;
};

}  // namespace dubravka::realizer::speech
