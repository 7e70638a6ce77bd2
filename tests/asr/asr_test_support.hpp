#pragma once
// Feeding the endpointer and collecting what it says.
#include <vector>

#include "dubravka/asr/endpointer.hpp"
#include "speech_corpus.hpp"

namespace dubravka::asr::testing {

inline TimePoint at(double seconds) { return TimePoint{} + Duration(static_cast<std::int64_t>(seconds * 1e9)); }

// Feeds the channels in 20 ms blocks, interleaved, and returns every event.
inline std::vector<EndpointEvent> feed(Endpointer& ep, const std::vector<Samples>& channels, double start = 0.0) {
  std::vector<EndpointEvent> out;
  std::size_t longest = 0;
  for (auto& c : channels) longest = std::max(longest, c.size());
  for (std::size_t i = 0; i < longest; i += 320) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (i >= channels[c].size()) continue;
      const std::size_t n = std::min<std::size_t>(320, channels[c].size() - i);
      auto ev = ep.push(static_cast<int>(c), at(start + static_cast<double>(i) / 16000.0), std::span<const std::int16_t>(channels[c].data() + i, n));
      for (auto& e : ev) out.push_back(std::move(e));
    }
  }
  for (auto& e : ep.flush()) out.push_back(std::move(e));
  return out;
}

inline int count(const std::vector<EndpointEvent>& ev, EndpointEvent::Kind kind, int channel = -1) {
  int n = 0;
  for (auto& e : ev)
    if (e.kind == kind && (channel < 0 || e.channel == channel)) ++n;
  return n;
}

}  // namespace dubravka::asr::testing
