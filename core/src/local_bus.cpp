#include "dubravka/core/local_bus.hpp"

#include <atomic>

#include <spdlog/spdlog.h>

#include "subscription_impl.hpp"

namespace dubravka {

struct LocalBus::State {
  std::shared_ptr<BusRegistry> registry = std::make_shared<BusRegistry>();
  std::atomic<std::uint64_t> sequence{0};
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<bool> closed{false};
  std::mutex shutdown_mutex;
  std::vector<SubscriptionStats> final_stats;  // kept for stats() after shutdown
};

LocalBus::LocalBus() : state_(std::make_shared<State>()) {
  // Make the logger exist before any delivery thread may warn through it.
  spdlog::default_logger_raw();
}

LocalBus::~LocalBus() { shutdown(); }

bool LocalBus::publish(Message message) {
  if (state_->closed.load(std::memory_order_acquire)) {
    state_->rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  message.sequence = state_->sequence.fetch_add(1, std::memory_order_relaxed) + 1;
  auto item = std::make_shared<const Message>(std::move(message));
  auto subscriptions = state_->registry->snapshot();
  for (const auto& s : *subscriptions)
    if (s->pattern().matches(item->type)) s->offer(item);
  state_->published.fetch_add(1, std::memory_order_relaxed);
  return true;
}

Subscription LocalBus::subscribe(const std::string& pattern, Handler handler, SubscribeOptions options) {
  auto impl = std::make_shared<Subscription::Impl>(state_->registry, TopicPattern(pattern), std::move(handler),
                                                   std::move(options));
  if (state_->closed.load()) return Subscription(impl);  // a handle that never receives anything
  impl->start();
  state_->registry->add(impl);
  return Subscription(impl);
}

void LocalBus::end_of_stream(const std::string& source) {
  auto subscriptions = state_->registry->snapshot();
  for (const auto& s : *subscriptions) s->end_of_stream(source);
}

void LocalBus::shutdown() {
  std::lock_guard lock(state_->shutdown_mutex);
  if (state_->closed.exchange(true)) return;
  auto subscriptions = state_->registry->snapshot();
  for (const auto& s : *subscriptions) s->drain_and_stop();
  for (const auto& s : *subscriptions) state_->final_stats.push_back(s->stats());
}

BusStats LocalBus::stats() const {
  BusStats out;
  out.published = state_->published.load();
  out.rejected = state_->rejected.load();
  if (state_->closed.load()) {
    std::lock_guard lock(state_->shutdown_mutex);
    out.subscriptions = state_->final_stats;
    return out;
  }
  for (const auto& s : *state_->registry->snapshot()) out.subscriptions.push_back(s->stats());
  return out;
}

}  // namespace dubravka
