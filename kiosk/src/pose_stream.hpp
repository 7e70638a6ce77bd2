#pragma once
// The realizer's motion on the bus: the motion engine fed the running behaviours and the lips, one
// realizer.pose per frame at a fixed rate on the realizer's time base (frame k at epoch + k / fps), so a
// replay's poses are the same on every run whatever the pace of the ticks that advance them.
#include <memory>
#include <string>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/clock.hpp"

namespace dubravka::realizer {
class Realizer;
namespace speech {
class SpeechPlayer;
}
}  // namespace dubravka::realizer

namespace dubravka::kiosk {

class PoseStream {
 public:
  // Throws std::exception (RigError) when the rig profile, its character or the gesture lexicon cannot be
  // read. `player` may be null (no lips). Both must outlive the stream.
  PoseStream(Bus& bus, Clock& clock, const realizer::Realizer& realizer, const realizer::speech::SpeechPlayer* player,
             const std::string& rig, double fps);
  ~PoseStream();
  // Publishes the frames due up to clock.now().
  void advance();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::kiosk
