#include "offline_realization.hpp"

#include <algorithm>

namespace dubravka::app {

using namespace dubravka::realizer;

std::shared_ptr<const motion::GestureLexicon> load_gesture_lexicon(std::string* error) {
  try {
    return std::make_shared<const motion::GestureLexicon>(motion::GestureLexicon::load(motion::GestureLexicon::default_path()));
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return nullptr;
  }
}

RealizerOptions offline_options(const motion::GestureLexicon* lexicon) {
  RealizerOptions options;
  options.epoch = TimePoint{};
  if (lexicon) options.planner.defaults.gesture_phases = motion::lexicon_phases(*lexicon);
  return options;
}

void run_offline(Realizer& realizer, VirtualClock& clock, const std::vector<TimedBml>& files, const Frames& frames,
                 const std::function<void(double t)>& on_frame) {
  double busy_until = 0;  // the last event or file time seen, global seconds
  std::size_t next_file = 0;
  long frame = 0;
  while (true) {
    std::optional<TimePoint> next = realizer.next_event_time();
    if (next_file < files.size()) {
      TimePoint file_time = TimePoint{} + from_seconds(files[next_file].at);
      if (!next || file_time <= *next) next = file_time;
    }
    const double frame_time = frames.fps > 0 ? static_cast<double>(frame) / frames.fps : 0;
    if (frames.fps > 0) {
      if (next) busy_until = std::max(busy_until, realizer.global_seconds(*next));
      TimePoint frame_point = TimePoint{} + from_seconds(frame_time);
      if (frame_time <= busy_until + frames.tail && (!next || frame_point <= *next)) next = frame_point;
    }
    if (!next) break;
    if (*next > clock.now()) clock.set(*next);
    while (next_file < files.size() && TimePoint{} + from_seconds(files[next_file].at) <= clock.now()) {
      realizer.submit(files[next_file].text, BmlPriority::Normal, files[next_file].path);
      ++next_file;
    }
    realizer.update();
    if (frames.fps > 0 && TimePoint{} + from_seconds(frame_time) <= clock.now()) {
      on_frame(frame_time);
      ++frame;
    }
  }
}

}  // namespace dubravka::app
