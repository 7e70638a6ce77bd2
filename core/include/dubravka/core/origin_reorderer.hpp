#pragma once
// Puts messages from several sources back into origin-time order (used by the bus for merged
// streams; deterministic, driven by the messages alone, no timers).
#include <map>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "dubravka/core/message.hpp"

namespace dubravka {

class OriginReorderer {
 public:
  using Item = std::shared_ptr<const Message>;

  OriginReorderer(std::vector<std::string> merge_sources, Duration max_lag);

  // Adds a message; appends to `out` every message that may now be delivered, in order.
  void push(Item message, std::vector<Item>& out);
  void end_of_stream(const std::string& source, std::vector<Item>& out);
  void flush(std::vector<Item>& out);

  std::size_t held() const { return heap_.size(); }
  std::uint64_t late() const { return late_; }

 private:
  struct Later {
    bool operator()(const Item& a, const Item& b) const {
      return a->origin != b->origin ? a->origin > b->origin : a->sequence > b->sequence;
    }
  };
  void release(std::vector<Item>& out);
  std::optional<TimePoint> watermark() const;

  bool fixed_sources_;
  std::map<std::string, std::optional<TimePoint>> latest_;  // per awaited source
  std::set<std::string> ended_;
  Duration max_lag_;
  std::priority_queue<Item, std::vector<Item>, Later> heap_;
  std::optional<TimePoint> newest_;
  std::optional<TimePoint> last_released_;
  std::uint64_t late_ = 0;
};

}  // namespace dubravka
