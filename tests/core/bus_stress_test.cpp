// Several producer threads against lossless, lossy and inline subscribers, with subscriptions coming
// and going meanwhile. Also run under ThreadSanitizer (the tsan preset).
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>

#include "dubravka/core/local_bus.hpp"

using namespace dubravka;

namespace {

struct Tick {
  static constexpr std::string_view kType = "stress.tick";
  int producer = 0;
  int n = 0;
};
void to_json(nlohmann::json& j, const Tick& t) { j = {{"p", t.producer}, {"n", t.n}}; }

constexpr int kProducers = 4;
constexpr int kPerProducer = 20000;

}  // namespace

TEST(BusStress, ManyProducersLoseNothingWhereLossIsForbidden) {
  VirtualClock clock;
  LocalBus bus;

  // Lossless: every message exactly once, each producer's messages in order.
  std::vector<int> next_expected(kProducers, 0);
  std::atomic<int> order_errors{0};
  std::atomic<int> lossless_count{0};
  SubscribeOptions block;
  block.name = "lossless";
  block.capacity = 64;
  block.overflow = Overflow::Block;
  auto lossless = bus.subscribe("stress.*", [&](const Message& m) {
    const Tick* t = m.get<Tick>();
    if (t->n != next_expected[t->producer]) ++order_errors;
    next_expected[t->producer] = t->n + 1;
    ++lossless_count;
  }, block);

  // Lossy: small queue, slow handler; what arrives plus what is dropped is everything.
  std::atomic<std::uint64_t> lossy_count{0};
  SubscribeOptions lossy_options;
  lossy_options.name = "lossy";
  lossy_options.capacity = 8;
  lossy_options.overflow = Overflow::DropOldest;
  auto lossy = bus.subscribe("stress.tick", [&](const Message&) {
    ++lossy_count;
    if (lossy_count % 64 == 0) std::this_thread::yield();
  }, lossy_options);

  // Inline: calls never overlap, even from four threads.
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  std::atomic<int> inline_count{0};
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto direct = bus.subscribe("*", [&](const Message&) {
    if (inside.fetch_add(1) != 0) ++overlaps;
    ++inline_count;
    inside.fetch_sub(1);
  }, inline_options);

  std::atomic<bool> producing{true};
  std::thread churn([&] {  // subscriptions come and go while messages flow
    while (producing.load()) {
      auto s = bus.subscribe("stress.*", [](const Message&) {});
      std::this_thread::yield();
    }
  });

  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p)
    producers.emplace_back([&, p] {
      for (int n = 0; n < kPerProducer; ++n) bus.publish(make_message(Tick{p, n}, "producer", from_ns(n), clock));
    });
  for (auto& t : producers) t.join();
  producing = false;
  churn.join();
  const auto lossy_stats_before = lossy.stats();
  bus.shutdown();

  constexpr int total = kProducers * kPerProducer;
  EXPECT_EQ(lossless_count.load(), total);
  EXPECT_EQ(order_errors.load(), 0);
  for (int p = 0; p < kProducers; ++p) EXPECT_EQ(next_expected[p], kPerProducer);
  EXPECT_EQ(inline_count.load(), total);
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(bus.stats().published, static_cast<std::uint64_t>(total));

  SubscriptionStats lossy_stats;
  for (const auto& s : bus.stats().subscriptions)
    if (s.name == "lossy") lossy_stats = s;
  EXPECT_EQ(lossy_stats.delivered + lossy_stats.dropped, static_cast<std::uint64_t>(total));
  EXPECT_EQ(lossy_stats.delivered, lossy_count.load());
  EXPECT_LE(lossy_stats_before.high_water, 8u);
}
