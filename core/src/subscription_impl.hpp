#pragma once
// One subscription's queue, reorder buffer and delivery thread (private to core).
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "dubravka/core/bus.hpp"
#include "dubravka/core/origin_reorderer.hpp"

namespace dubravka {

struct BusRegistry;

class Subscription::Impl : public std::enable_shared_from_this<Subscription::Impl> {
 public:
  using Item = std::shared_ptr<const Message>;

  Impl(std::weak_ptr<BusRegistry> bus, TopicPattern pattern, Handler handler, SubscribeOptions options);
  ~Impl();

  void start();  // starts the delivery thread of a queued subscription
  void offer(const Item& message);
  void end_of_stream(const std::string& source);
  void drain_and_stop();  // shutdown: deliver what is queued, then stop
  void cancel();          // unsubscribe: discard what is queued, then stop

  const TopicPattern& pattern() const { return pattern_; }
  SubscriptionStats stats() const;
  std::weak_ptr<BusRegistry> bus() const { return bus_; }

 private:
  void offer_inline(const Item& message);
  void offer_queued(const Item& message);
  void enqueue(Item message, std::unique_lock<std::mutex>& lock);
  void run();
  void call_handler(const Message& message);
  void note_drop(std::uint64_t count);
  void stop(bool deliver_rest);

  std::weak_ptr<BusRegistry> bus_;
  TopicPattern pattern_;
  Handler handler_;
  SubscribeOptions options_;

  // Queued delivery.
  mutable std::mutex mutex_;
  std::mutex offer_mutex_;  // keeps concurrent producers from interleaving a reordered batch
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<Item> queue_;
  bool consumer_waiting_ = false;
  int producers_waiting_ = 0;
  bool stopping_ = false;
  bool deliver_rest_ = false;
  std::thread worker_;
  std::atomic<std::thread::id> worker_id_{};

  // Inline delivery: a handler may publish again from inside itself, hence recursive.
  std::recursive_mutex inline_mutex_;
  bool inline_stopped_ = false;

  std::optional<OriginReorderer> reorderer_;

  // Counters (under mutex_ or inline_mutex_, read by stats()).
  std::atomic<std::uint64_t> delivered_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> handler_errors_{0};
  std::atomic<std::size_t> high_water_{0};
};

// The bus's list of live subscriptions, shared with the subscription handles.
struct BusRegistry {
  std::mutex mutex;
  std::shared_ptr<const std::vector<std::shared_ptr<Subscription::Impl>>> subscriptions =
      std::make_shared<std::vector<std::shared_ptr<Subscription::Impl>>>();

  std::shared_ptr<const std::vector<std::shared_ptr<Subscription::Impl>>> snapshot() {
    std::lock_guard lock(mutex);
    return subscriptions;
  }
  void add(std::shared_ptr<Subscription::Impl> s);
  void remove(const Subscription::Impl* s);
};

}  // namespace dubravka
