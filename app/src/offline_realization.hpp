#pragma once
// What `bml realize` and `play` share: BML files realized on a virtual clock, gesture durations planned
// from the same lexicon the motion engine plays (loaded once for both), and the loop that stops the
// clock at every realizer event, every file's time and every frame.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/motion/gesture.hpp"
#include "dubravka/realizer/realizer.hpp"

namespace dubravka::app {

struct TimedBml {
  std::string path;
  double at = 0;  // seconds on the virtual clock
  std::string text;
};

// The gesture lexicon (assets/gestures); null, with `error` set, when it cannot be read.
std::shared_ptr<const realizer::motion::GestureLexicon> load_gesture_lexicon(std::string* error);

// Realizer options for a virtual clock from 0, gesture durations from `lexicon` (the built-in table
// without one). The lexicon must outlive the realizer.
realizer::RealizerOptions offline_options(const realizer::motion::GestureLexicon* lexicon);

struct Frames {
  double fps = 0;     // 0: no frames
  double tail = 1.0;  // seconds of frames after the last event, so decays settle
};

// Sends each file's blocks at its time and updates the realizer at every event until nothing is left
// to happen; with frames, `on_frame(t)` is called once the clock stands at each frame time t = k / fps,
// up to `tail` seconds after the last event.
void run_offline(realizer::Realizer& realizer, VirtualClock& clock, const std::vector<TimedBml>& files, const Frames& frames,
                 const std::function<void(double t)>& on_frame);

}  // namespace dubravka::app
