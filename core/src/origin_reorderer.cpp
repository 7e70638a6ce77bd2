#include "dubravka/core/origin_reorderer.hpp"

#include <algorithm>

namespace dubravka {

OriginReorderer::OriginReorderer(std::vector<std::string> merge_sources, Duration max_lag)
    : fixed_sources_(!merge_sources.empty()), max_lag_(max_lag) {
  for (auto& s : merge_sources) latest_[s] = std::nullopt;
}

std::optional<TimePoint> OriginReorderer::watermark() const {
  std::optional<TimePoint> low;
  for (const auto& [source, latest] : latest_) {
    if (!latest) return std::nullopt;  // an awaited source has said nothing yet
    if (!low || *latest < *low) low = latest;
  }
  return low;
}

void OriginReorderer::push(Item message, std::vector<Item>& out) {
  const TimePoint origin = message->origin;
  if (last_released_ && origin < *last_released_) {
    ++late_;  // too late to be put in its place: deliver now rather than lose it
    out.push_back(std::move(message));
    return;
  }
  auto it = latest_.find(message->source);
  if (it != latest_.end()) {
    if (!it->second || *it->second < origin) it->second = origin;
  } else if (!fixed_sources_ && !ended_.count(message->source)) {
    latest_[message->source] = origin;
  }
  if (!newest_ || *newest_ < origin) newest_ = origin;
  heap_.push(std::move(message));
  release(out);
}

void OriginReorderer::end_of_stream(const std::string& source, std::vector<Item>& out) {
  latest_.erase(source);
  ended_.insert(source);
  release(out);
}

void OriginReorderer::flush(std::vector<Item>& out) {
  while (!heap_.empty()) {
    last_released_ = heap_.top()->origin;
    out.push_back(heap_.top());
    heap_.pop();
  }
}

void OriginReorderer::release(std::vector<Item>& out) {
  const auto mark = watermark();
  const bool nothing_awaited = latest_.empty();
  while (!heap_.empty()) {
    const TimePoint origin = heap_.top()->origin;
    const bool safe = nothing_awaited || (mark && origin <= *mark);
    const bool overdue = newest_ && *newest_ - origin > max_lag_;
    if (!safe && !overdue) break;
    last_released_ = origin;
    out.push_back(heap_.top());
    heap_.pop();
  }
}

}  // namespace dubravka
