#include "dubravka/core/bus.hpp"

namespace dubravka {

TopicPattern::TopicPattern(std::string pattern) : text_(std::move(pattern)) {
  if (text_ == "*") {
    is_prefix_ = true;
  } else if (text_.size() >= 2 && text_.ends_with(".*")) {
    is_prefix_ = true;
    prefix_ = text_.substr(0, text_.size() - 1);  // keep the dot: "input." must not match "inputs"
  } else {
    prefix_ = text_;
  }
}

bool TopicPattern::matches(std::string_view type) const {
  return is_prefix_ ? type.starts_with(prefix_) : type == prefix_;
}

std::uint64_t BusStats::total_dropped() const {
  std::uint64_t n = 0;
  for (const auto& s : subscriptions) n += s.dropped;
  return n;
}

}  // namespace dubravka
