#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/message_registry.hpp"

using namespace dubravka;
using namespace std::chrono_literals;

namespace {

struct Ping {
  static constexpr std::string_view kType = "test.ping";
  int n = 0;
};
void to_json(nlohmann::json& j, const Ping& p) { j = {{"n", p.n}}; }
void from_json(const nlohmann::json& j, Ping& p) { p.n = j.at("n").get<int>(); }

Message ping(int n, const Clock& clock, std::string source = "test", TimePoint origin = {}) {
  return make_message(Ping{n}, std::move(source), origin, clock);
}

Message of_type(std::string type, const Clock& clock) {
  Message m = ping(0, clock);
  m.type = std::move(type);
  return m;
}

// Holds a queued handler until released, so that its queue fills up.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  void wait() {
    std::unique_lock l(m);
    cv.wait(l, [&] { return open; });
  }
  void release() {
    {
      std::lock_guard l(m);
      open = true;
    }
    cv.notify_all();
  }
};

}  // namespace

TEST(TopicPattern, ExactPrefixAndEverything) {
  EXPECT_TRUE(TopicPattern("input.motion.area").matches("input.motion.area"));
  EXPECT_FALSE(TopicPattern("input.motion.area").matches("input.motion.area.left"));
  EXPECT_TRUE(TopicPattern("input.*").matches("input.face.orientation"));
  EXPECT_FALSE(TopicPattern("input.*").matches("inputs.face"));
  EXPECT_FALSE(TopicPattern("input.*").matches("input"));
  EXPECT_TRUE(TopicPattern("*").matches("realizer.feedback"));
}

TEST(Bus, DeliversByTypeAndPrefix) {
  VirtualClock clock;
  LocalBus bus;
  std::vector<std::string> exact, prefix, all;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto a = bus.subscribe("input.motion.area", [&](const Message& m) { exact.push_back(m.type); }, inline_options);
  auto b = bus.subscribe("input.*", [&](const Message& m) { prefix.push_back(m.type); }, inline_options);
  auto c = bus.subscribe("*", [&](const Message& m) { all.push_back(m.type); }, inline_options);
  for (auto t : {"input.motion.area", "input.face.orientation", "output.bml", "inputx.y"}) bus.publish(of_type(t, clock));
  EXPECT_EQ(exact, (std::vector<std::string>{"input.motion.area"}));
  EXPECT_EQ(prefix, (std::vector<std::string>{"input.motion.area", "input.face.orientation"}));
  EXPECT_EQ(all.size(), 4u);
}

TEST(Bus, AssignsIncreasingSequenceNumbersAndKeepsPayloadType) {
  VirtualClock clock(from_ns(42));
  LocalBus bus;
  std::vector<Message> got;
  std::mutex mutex;
  auto s = bus.subscribe("test.*", [&](const Message& m) {
    std::lock_guard l(mutex);
    got.push_back(m);
  });
  for (int i = 0; i < 100; ++i) bus.publish(ping(i, clock, "src", from_ns(i)));
  bus.shutdown();
  ASSERT_EQ(got.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    ASSERT_NE(got[i].get<Ping>(), nullptr);
    EXPECT_EQ(got[i].get<Ping>()->n, i);  // one producer: its order is kept
    EXPECT_EQ(got[i].sequence, static_cast<std::uint64_t>(i + 1));
    EXPECT_EQ(to_ns(got[i].created), 42);
    EXPECT_EQ(got[i].get<VideoFrame>(), nullptr);
  }
}

// A queued subscriber whose worker is stuck on message 0 while messages 1..10 arrive.
struct StuckSubscriber {
  StuckSubscriber(LocalBus& bus, const Clock& clock, std::size_t capacity, Overflow overflow) {
    SubscribeOptions options;
    options.capacity = capacity;
    options.overflow = overflow;
    subscription = bus.subscribe("test.ping", [this](const Message& m) {
      if (first.exchange(false)) gate.wait();
      got.push_back(m.get<Ping>()->n);
    }, options);
    bus.publish(ping(0, clock));
    while (subscription.stats().queued != 0) std::this_thread::yield();  // the worker holds message 0
    for (int i = 1; i <= 10; ++i) bus.publish(ping(i, clock));
  }
  Gate gate;
  std::atomic<bool> first{true};
  std::vector<int> got;
  Subscription subscription;
};

TEST(Bus, DropOldestCountsEveryLostMessage) {
  VirtualClock clock;
  LocalBus bus;
  StuckSubscriber stuck(bus, clock, 4, Overflow::DropOldest);
  EXPECT_EQ(stuck.subscription.stats().dropped, 6u);
  stuck.gate.release();
  bus.shutdown();
  EXPECT_EQ(stuck.got, (std::vector<int>{0, 7, 8, 9, 10}));  // the newest four survived
  EXPECT_EQ(bus.stats().total_dropped(), 6u);
}

TEST(Bus, DropNewestKeepsTheQueuedOnes) {
  VirtualClock clock;
  LocalBus bus;
  StuckSubscriber stuck(bus, clock, 3, Overflow::DropNewest);
  stuck.gate.release();
  bus.shutdown();
  EXPECT_EQ(stuck.got, (std::vector<int>{0, 1, 2, 3}));
  const auto stats = bus.stats().subscriptions.at(0);
  EXPECT_EQ(stats.dropped, 7u);
  EXPECT_EQ(stats.delivered, 4u);
}

TEST(Bus, BlockLosesNothingWithASlowSubscriber) {
  VirtualClock clock;
  LocalBus bus;
  std::vector<int> got;
  SubscribeOptions options;
  options.capacity = 2;
  options.overflow = Overflow::Block;
  auto s = bus.subscribe("test.ping", [&](const Message& m) {
    std::this_thread::sleep_for(50us);
    got.push_back(m.get<Ping>()->n);
  }, options);
  for (int i = 0; i < 200; ++i) bus.publish(ping(i, clock));
  bus.shutdown();
  ASSERT_EQ(got.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(got[i], i);
  EXPECT_EQ(bus.stats().total_dropped(), 0u);
  EXPECT_LE(bus.stats().subscriptions.at(0).high_water, 2u);
}

TEST(Bus, ShutdownDeliversWhatIsQueuedThenRejects) {
  VirtualClock clock;
  LocalBus bus;
  std::atomic<int> count{0};
  SubscribeOptions options;
  options.overflow = Overflow::Block;
  auto s = bus.subscribe("*", [&](const Message&) {
    std::this_thread::sleep_for(10us);
    ++count;
  }, options);
  for (int i = 0; i < 500; ++i) bus.publish(ping(i, clock));
  bus.shutdown();
  EXPECT_EQ(count.load(), 500);
  EXPECT_FALSE(bus.publish(ping(1, clock)));
  EXPECT_EQ(bus.stats().rejected, 1u);
  bus.shutdown();  // idempotent
  EXPECT_EQ(count.load(), 500);
}

TEST(Bus, UnsubscribeStopsDeliveryAtOnce) {
  VirtualClock clock;
  LocalBus bus;
  std::atomic<int> a{0}, b{0};
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto sa = bus.subscribe("*", [&](const Message&) { ++a; }, inline_options);
  auto sb = bus.subscribe("*", [&](const Message&) { ++b; });
  bus.publish(ping(1, clock));
  sa.unsubscribe();
  EXPECT_FALSE(sa.active());
  bus.publish(ping(2, clock));
  bus.shutdown();
  EXPECT_EQ(a.load(), 1);
  EXPECT_EQ(b.load(), 2);
}

TEST(Bus, DestroyedHandleUnsubscribes) {
  VirtualClock clock;
  LocalBus bus;
  int n = 0;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  {
    auto s = bus.subscribe("*", [&](const Message&) { ++n; }, inline_options);
    bus.publish(ping(1, clock));
  }
  bus.publish(ping(2, clock));
  EXPECT_EQ(n, 1);
}

TEST(Bus, HandlerExceptionsAreCountedAndDeliveryGoesOn) {
  VirtualClock clock;
  LocalBus bus;
  int n = 0;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  auto s = bus.subscribe("*", [&](const Message& m) {
    ++n;
    if (m.get<Ping>()->n == 1) throw std::runtime_error("boom");
  }, inline_options);
  for (int i = 0; i < 3; ++i) bus.publish(ping(i, clock));
  EXPECT_EQ(n, 3);
  EXPECT_EQ(s.stats().handler_errors, 1u);
}

TEST(Bus, HandlerMayPublishFromInside) {
  VirtualClock clock;
  LocalBus bus;
  std::atomic<int> echoes{0};
  auto relay = bus.subscribe("test.ping", [&](const Message& m) {
    if (m.get<Ping>()->n < 5) bus.publish(ping(m.get<Ping>()->n + 1, clock));
  });
  auto counter = bus.subscribe("test.ping", [&](const Message&) { ++echoes; });
  bus.publish(ping(0, clock));
  while (echoes.load() < 6) std::this_thread::yield();
  bus.shutdown();
  EXPECT_EQ(echoes.load(), 6);
}

TEST(Bus, MergesStreamsInOriginOrder) {
  VirtualClock clock;
  LocalBus bus;
  std::vector<std::int64_t> origins;
  SubscribeOptions options;
  options.order_by_origin = true;
  options.merge_sources = {"camera", "mic"};
  options.max_lag = 1s;
  auto s = bus.subscribe("*", [&](const Message& m) { origins.push_back(to_ns(m.origin)); }, options);
  // The camera runs ahead of the microphone; the merged stream must not.
  for (int t : {10, 20, 30, 40}) bus.publish(ping(t, clock, "camera", from_ns(t)));
  for (int t : {5, 15, 25, 35, 45}) bus.publish(ping(t, clock, "mic", from_ns(t)));
  bus.end_of_stream("camera");
  bus.end_of_stream("mic");
  bus.shutdown();
  EXPECT_EQ(origins, (std::vector<std::int64_t>{5, 10, 15, 20, 25, 30, 35, 40, 45}));
  EXPECT_EQ(bus.stats().subscriptions.at(0).late, 0u);
}

TEST(Bus, SubscribeAfterShutdownGivesAQuietHandle) {
  VirtualClock clock;
  LocalBus bus;
  bus.shutdown();
  int n = 0;
  auto s = bus.subscribe("*", [&](const Message&) { ++n; });
  EXPECT_FALSE(bus.publish(ping(1, clock)));
  EXPECT_EQ(n, 0);
}

TEST(MessageRegistry, DecodesKnownTypesAndKeepsUnknownOnesAsJson) {
  MessageRegistry registry;
  registry.add<Ping>();
  EXPECT_TRUE(registry.knows("test.ping"));
  Message m;
  m.payload = registry.decode("test.ping", {{"n", 5}});
  ASSERT_NE(m.get<Ping>(), nullptr);
  EXPECT_EQ(m.get<Ping>()->n, 5);
  m.payload = registry.decode("test.other", {{"n", 5}});
  EXPECT_EQ(m.get<Ping>(), nullptr);
  EXPECT_EQ(m.payload_json()["n"], 5);
  EXPECT_THROW(registry.decode("test.ping", {{"m", 1}}), nlohmann::json::exception);
}
