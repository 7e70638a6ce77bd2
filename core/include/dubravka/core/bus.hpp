#pragma once
// The blackboard: publish/subscribe by message type or type prefix.
//
// Components only see this interface. The in-process LocalBus implements it; a network transport
// (e.g. MQTT) is a bridge that subscribes here and republishes what arrives from elsewhere, using the
// MessageRegistry to decode payloads, so no component changes when the system is distributed.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dubravka/core/message.hpp"

namespace dubravka {

// Which messages a subscription takes: "input.motion.area" (exactly that type), "input.*" (every
// type starting with "input."), or "*" (everything).
class TopicPattern {
 public:
  explicit TopicPattern(std::string pattern);
  bool matches(std::string_view type) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::string prefix_;
  bool is_prefix_ = false;
};

enum class Delivery {
  Inline,  // the handler runs on the publisher's thread (calls to one handler never overlap)
  Queued,  // the handler runs on the subscription's own thread, fed by a bounded queue
};

enum class Overflow {
  DropOldest,  // a full queue discards its oldest message (live perception: stale frames go first)
  DropNewest,  // a full queue refuses the new message
  Block,       // the publisher waits for room (replay and logging: nothing may be lost)
};

struct SubscribeOptions {
  std::string name;  // shown in statistics and warnings
  Delivery delivery = Delivery::Queued;
  std::size_t capacity = 4096;
  Overflow overflow = Overflow::DropOldest;
  // Queued only: how many times the idle delivery thread yields before it sleeps. Spinning keeps
  // latency low under a steady stream; 0 sleeps at once (least CPU when idle).
  int spin_yields = 32;

  // Merging streams: deliver in origin-time order across sources. A message is held until every
  // source in `merge_sources` (or, when empty, every source seen so far) has published something at
  // least as new, or until it lags the newest origin seen by more than `max_lag`. A message older than
  // one already delivered is delivered at once and counted as late.
  bool order_by_origin = false;
  std::vector<std::string> merge_sources;
  Duration max_lag = std::chrono::milliseconds(200);
};

struct SubscriptionStats {
  std::string name;
  std::string pattern;
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;  // lost to overflow or discarded at unsubscribe
  std::uint64_t late = 0;     // delivered out of origin order (order_by_origin only)
  std::size_t queued = 0;
  std::size_t high_water = 0;
  std::uint64_t handler_errors = 0;  // exceptions thrown by the handler (caught and logged)
};

struct BusStats {
  std::uint64_t published = 0;
  std::uint64_t rejected = 0;  // published after shutdown
  std::vector<SubscriptionStats> subscriptions;
  std::uint64_t total_dropped() const;
};

using Handler = std::function<void(const Message&)>;

// Keeps a subscription alive; unsubscribes when destroyed. After unsubscribe() returns the handler is
// never called again.
class Subscription {
 public:
  class Impl;
  Subscription() = default;
  explicit Subscription(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  Subscription(Subscription&&) noexcept = default;
  Subscription& operator=(Subscription&& other) noexcept;
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  ~Subscription();

  void unsubscribe();
  bool active() const { return impl_ != nullptr; }
  SubscriptionStats stats() const;

 private:
  std::shared_ptr<Impl> impl_;
};

class Bus {
 public:
  virtual ~Bus() = default;
  // Assigns the sequence number and hands the message to every matching subscription.
  // Returns false when the bus is shut down.
  virtual bool publish(Message message) = 0;
  virtual Subscription subscribe(const std::string& pattern, Handler handler, SubscribeOptions options = {}) = 0;
  // A source will publish nothing more: origin-ordered subscriptions stop waiting for it.
  virtual void end_of_stream(const std::string& source) = 0;
  // Delivers everything already queued, then stops every subscription thread. Idempotent.
  virtual void shutdown() = 0;
  virtual BusStats stats() const = 0;
};

}  // namespace dubravka
