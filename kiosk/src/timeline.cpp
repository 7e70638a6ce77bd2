#include "dubravka/kiosk/timeline.hpp"

#include <fstream>
#include <sstream>

#include "dubravka/core/message_types.hpp"
#include "dubravka/core/speech_messages.hpp"
#include "payload_as.hpp"
#include "timeline_model.hpp"

namespace dubravka::kiosk {

TimelineRecorder::TimelineRecorder(TimePoint session_start) : data_(std::make_unique<Data>()) {
  data_->seen.start = session_start;
}

TimelineRecorder::TimelineRecorder(Bus& bus, TimePoint session_start) : TimelineRecorder(session_start) {
  SubscribeOptions o;
  o.name = "timeline";
  o.delivery = Delivery::Inline;
  for (std::string_view type : {types::kUsers, types::kSpeechActivity, types::kSpeechRecognized, types::kSpeechUnrecognized,
                                types::kSpeechCollision, types::kGrammar, types::kUtterance, types::kPose, types::kBml,
                                types::kRealizerFeedback})
    subscriptions_.push_back(bus.subscribe(std::string(type), [this](const Message& m) { add(m); }, o));
}

TimelineRecorder::~TimelineRecorder() {
  for (auto& s : subscriptions_) s.unsubscribe();
}

void TimelineRecorder::add(const Message& m) {
  Data& d = *data_;
  std::lock_guard lock(d.seen.mutex);
  const double t = d.seen.at(m);
  if (m.type.rfind("input.", 0) == 0 || m.type.rfind("dialogue.", 0) == 0 || m.type.rfind("output.bml", 0) == 0 ||
      m.type.rfind("realizer.", 0) == 0)
    d.last = std::max(d.last, t);
  if (auto u = payload_as<SpeechUnrecognized>(m)) {
    d.unrecognized.push_back({t, u->duration, u->area, u->hypothesis});
  } else if (auto g = payload_as<RecognitionGrammar>(m)) {
    if (d.states.empty() || d.states.back().name != g->name) d.states.push_back({t, g->name});
  } else {
    d.seen.add(m);
  }
}

double TimelineRecorder::last_seconds() const {
  std::lock_guard lock(data_->seen.mutex);
  return data_->last;
}

std::string TimelineRecorder::html(const TimelinePage& page) const {
  std::lock_guard lock(data_->seen.mutex);
  const double duration = page.duration_s > 0 ? page.duration_s : std::max(data_->last, 1.0);
  return timeline_html(timeline_lanes(*data_, page, duration), page, duration);
}

bool TimelineRecorder::write(const std::filesystem::path& file, const TimelinePage& page, std::string* error) const {
  const std::string text = html(page);
  std::ofstream out(file, std::ios::binary);
  if (out) out << text;
  out.close();
  if (!out) {
    if (error) *error = "cannot write the timeline to " + file.string();
    return false;
  }
  return true;
}

std::string seconds_text(double t) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << t;
  return out.str();
}

}  // namespace dubravka::kiosk
