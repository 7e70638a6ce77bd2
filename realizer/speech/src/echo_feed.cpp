#include "dubravka/realizer/speech/echo_feed.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dubravka/core/message.hpp"
#include "dubravka/core/speech_messages.hpp"

namespace dubravka::realizer::speech {

void EchoFeed::attach(Bus& bus, Clock& clock) {
  bus_ = &bus;
  clock_ = &clock;
}

void EchoFeed::play(const std::string& block, std::shared_ptr<const std::vector<std::int16_t>> samples, int sample_rate,
                    std::size_t first, TimePoint origin, double at) {
  if (!samples || sample_rate <= 0 || first >= samples->size()) return;
  std::lock_guard lock(mutex_);
  const std::size_t end = samples->size();
  pieces_.push_back({block, std::move(samples), sample_rate, first, first, end, origin, at});
}

void EchoFeed::stop(const std::string& block, double global) {
  std::lock_guard lock(mutex_);
  for (Piece& p : pieces_) {
    if (p.block != block) continue;
    const double heard = std::max(0.0, global - p.at) * p.rate;
    const std::size_t stop = p.first + static_cast<std::size_t>(std::llround(heard));
    p.end = std::clamp(stop, p.next, p.end);  // what was sent ahead already is out of reach
  }
  std::erase_if(pieces_, [](const Piece& p) { return p.next >= p.end; });
}

void EchoFeed::send() {
  if (!attached()) return;
  std::vector<Message> out;
  {
    std::lock_guard lock(mutex_);
    const TimePoint until = clock_->now() + from_seconds(ahead_);
    for (Piece& p : pieces_) {
      if (until <= p.origin) continue;
      const double due_s = to_seconds(until - p.origin) * p.rate;
      // Pieces of whole 10 ms windows from the line's first sample: the recognizer measures her level per
      // such window, so the pieces give the levels the whole line would.
      const std::size_t window = static_cast<std::size_t>(std::max(1, p.rate / 100));
      std::size_t due = p.first + static_cast<std::size_t>(due_s) / window * window;
      due = std::min(due, p.end);
      if (due <= p.next) continue;
      AgentAudio audio;
      audio.sample_rate = p.rate;
      audio.from = static_cast<double>(p.next) / p.rate;
      audio.samples.assign(p.samples->begin() + static_cast<std::ptrdiff_t>(p.next),
                           p.samples->begin() + static_cast<std::ptrdiff_t>(due));
      const TimePoint origin = p.origin + from_seconds(static_cast<double>(p.next - p.first) / p.rate);
      out.push_back(make_message(std::move(audio), "speech", origin, *clock_));
      p.next = due;
    }
    std::erase_if(pieces_, [](const Piece& p) { return p.next >= p.end; });
  }
  for (Message& m : out) bus_->publish(std::move(m));
}

std::size_t EchoFeed::pending() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const Piece& p : pieces_) n += p.end - p.next;
  return n;
}

}  // namespace dubravka::realizer::speech
