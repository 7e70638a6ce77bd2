#include "subscription_impl.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace dubravka {

Subscription::Impl::Impl(std::weak_ptr<BusRegistry> bus, TopicPattern pattern, Handler handler,
                         SubscribeOptions options)
    : bus_(std::move(bus)), pattern_(std::move(pattern)), handler_(std::move(handler)), options_(std::move(options)) {
  if (options_.name.empty()) options_.name = pattern_.text();
  if (options_.capacity == 0) options_.capacity = 1;
  if (options_.order_by_origin) reorderer_.emplace(options_.merge_sources, options_.max_lag);
}

Subscription::Impl::~Impl() {
  if (worker_.joinable()) {
    // The last reference can go on the worker itself, once its loop has ended.
    if (std::this_thread::get_id() == worker_.get_id())
      worker_.detach();
    else
      worker_.join();
  }
}

void Subscription::Impl::start() {
  if (options_.delivery != Delivery::Queued) return;
  worker_ = std::thread([self = shared_from_this()] { self->run(); });
}

void Subscription::Impl::offer(const Item& message) {
  if (options_.delivery == Delivery::Inline)
    offer_inline(message);
  else
    offer_queued(message);
}

void Subscription::Impl::offer_inline(const Item& message) {
  std::lock_guard lock(inline_mutex_);
  if (inline_stopped_) return;
  if (!reorderer_) {
    call_handler(*message);
    return;
  }
  std::vector<Item> ready;
  reorderer_->push(message, ready);
  for (auto& m : ready) call_handler(*m);
}

void Subscription::Impl::offer_queued(const Item& message) {
  std::unique_lock<std::mutex> offer_lock(offer_mutex_, std::defer_lock);
  if (reorderer_) offer_lock.lock();
  std::unique_lock lock(mutex_);
  if (stopping_) return;
  if (!reorderer_) {
    enqueue(message, lock);
    return;
  }
  std::vector<Item> ready;
  reorderer_->push(message, ready);
  for (auto& m : ready) enqueue(std::move(m), lock);
}

void Subscription::Impl::enqueue(Item message, std::unique_lock<std::mutex>& lock) {
  if (queue_.size() >= options_.capacity) {
    switch (options_.overflow) {
      case Overflow::DropOldest:
        queue_.pop_front();
        note_drop(1);
        break;
      case Overflow::DropNewest:
        note_drop(1);
        return;
      case Overflow::Block:
        // A handler publishing into its own full queue must not wait for itself.
        if (std::this_thread::get_id() != worker_id_.load()) {
          ++producers_waiting_;
          not_full_.wait(lock, [&] { return queue_.size() < options_.capacity || stopping_; });
          --producers_waiting_;
          if (stopping_) {  // the worker may already be gone: count it rather than strand it
            note_drop(1);
            return;
          }
        }
        break;
    }
  }
  queue_.push_back(std::move(message));
  if (queue_.size() > high_water_.load(std::memory_order_relaxed)) high_water_.store(queue_.size());
  if (consumer_waiting_) not_empty_.notify_one();
}

void Subscription::Impl::end_of_stream(const std::string& source) {
  if (!reorderer_) return;
  std::vector<Item> ready;
  if (options_.delivery == Delivery::Inline) {
    std::lock_guard lock(inline_mutex_);
    if (inline_stopped_) return;
    reorderer_->end_of_stream(source, ready);
    for (auto& m : ready) call_handler(*m);
    return;
  }
  std::lock_guard offer_lock(offer_mutex_);
  std::unique_lock lock(mutex_);
  if (stopping_) return;
  reorderer_->end_of_stream(source, ready);
  for (auto& m : ready) enqueue(std::move(m), lock);
}

void Subscription::Impl::run() {
  worker_id_.store(std::this_thread::get_id());
  std::deque<Item> batch;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      // A short yield-spin before sleeping: under a steady stream the next message usually comes
      // before a futex sleep and wake-up would have finished.
      for (int spin = 0; queue_.empty() && !stopping_ && spin < options_.spin_yields; ++spin) {
        lock.unlock();
        std::this_thread::yield();
        lock.lock();
      }
      consumer_waiting_ = true;
      not_empty_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      consumer_waiting_ = false;
      if (stopping_ && (!deliver_rest_ || queue_.empty())) {
        // Unsubscribed: what is still queued is counted, but the subscriber asked for it.
        dropped_.fetch_add(queue_.size());
        queue_.clear();
        break;
      }
      batch.swap(queue_);
      if (producers_waiting_ > 0) not_full_.notify_all();
    }
    for (auto& m : batch) call_handler(*m);
    delivered_.fetch_add(batch.size(), std::memory_order_relaxed);
    batch.clear();
  }
}

void Subscription::Impl::call_handler(const Message& message) {
  try {
    handler_(message);
  } catch (const std::exception& e) {
    handler_errors_.fetch_add(1);
    spdlog::error("bus: subscriber '{}' failed on {} #{}: {}", options_.name, message.type, message.sequence, e.what());
  } catch (...) {
    handler_errors_.fetch_add(1);
    spdlog::error("bus: subscriber '{}' failed on {} #{}", options_.name, message.type, message.sequence);
  }
  if (options_.delivery == Delivery::Inline) delivered_.fetch_add(1, std::memory_order_relaxed);
}

void Subscription::Impl::note_drop(std::uint64_t count) {
  if (count == 0) return;
  const auto before = dropped_.fetch_add(count);
  const auto after = before + count;
  // Loss is never silent, but a flood of warnings helps nobody: warn at 1, 2, 4, 8, ... drops.
  if (std::bit_floor(after) > before)
    spdlog::warn("bus: subscriber '{}' has dropped {} message(s) (queue capacity {})", options_.name, after,
                 options_.capacity);
}

void Subscription::Impl::stop(bool deliver_rest) {
  if (options_.delivery == Delivery::Inline) {
    std::lock_guard lock(inline_mutex_);  // waits for a handler call in progress
    if (deliver_rest && reorderer_ && !inline_stopped_) {
      std::vector<Item> ready;
      reorderer_->flush(ready);
      for (auto& m : ready) call_handler(*m);
    }
    inline_stopped_ = true;
    return;
  }
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    if (deliver_rest && reorderer_) {
      std::vector<Item> ready;
      reorderer_->flush(ready);
      for (auto& m : ready) queue_.push_back(std::move(m));
    }
    stopping_ = true;
    deliver_rest_ = deliver_rest;
  }
  not_empty_.notify_all();
  not_full_.notify_all();
  if (worker_.joinable() && std::this_thread::get_id() != worker_.get_id()) worker_.join();
}

void Subscription::Impl::drain_and_stop() { stop(true); }
void Subscription::Impl::cancel() { stop(false); }

SubscriptionStats Subscription::Impl::stats() const {
  SubscriptionStats s;
  s.name = options_.name;
  s.pattern = pattern_.text();
  s.delivered = delivered_.load();
  s.dropped = dropped_.load();
  s.handler_errors = handler_errors_.load();
  s.high_water = high_water_.load();
  {
    std::lock_guard lock(mutex_);
    s.queued = queue_.size();
    if (reorderer_) {
      s.queued += reorderer_->held();
      s.late = reorderer_->late();
    }
  }
  return s;
}

void BusRegistry::add(std::shared_ptr<Subscription::Impl> s) {
  std::lock_guard lock(mutex);
  auto next = std::make_shared<std::vector<std::shared_ptr<Subscription::Impl>>>(*subscriptions);
  next->push_back(std::move(s));
  subscriptions = std::move(next);
}

void BusRegistry::remove(const Subscription::Impl* s) {
  std::lock_guard lock(mutex);
  auto next = std::make_shared<std::vector<std::shared_ptr<Subscription::Impl>>>(*subscriptions);
  std::erase_if(*next, [&](const auto& p) { return p.get() == s; });
  subscriptions = std::move(next);
}

// The handle.
Subscription& Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    unsubscribe();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

Subscription::~Subscription() { unsubscribe(); }

void Subscription::unsubscribe() {
  if (!impl_) return;
  if (auto bus = impl_->bus().lock()) bus->remove(impl_.get());
  impl_->cancel();
  impl_.reset();
}

SubscriptionStats Subscription::stats() const { return impl_ ? impl_->stats() : SubscriptionStats{}; }

}  // namespace dubravka
