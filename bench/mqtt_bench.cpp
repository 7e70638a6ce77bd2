// The bus over MQTT on loopback, beside the in-process bus: one hop client -> Mosquitto -> client
// (median, p99; target median under 1 ms) and sustained messages per second with the kiosk's real
// traffic mix (an event log of the bundled session; see bench/README.md for how it is made).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include "broker.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/core/time.hpp"

using namespace dubravka;

namespace {

// The benchmark's own stopwatch; components never read the OS clock, a benchmark must.
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void report_percentiles(benchmark::State& state, std::vector<std::int64_t>& samples) {
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  state.counters["median_us"] = static_cast<double>(samples[samples.size() / 2]) / 1000.0;
  state.counters["p99_us"] = static_cast<double>(samples[samples.size() * 99 / 100]) / 1000.0;
}

testing::Broker& broker() {
  static testing::Broker b;
  return b;
}

// A message of type T whose creation time is the send time (carried across the broker).
template <class T>
Message stamped(T value) {
  Message m;
  m.type = std::string(T::kType);
  m.source = "bench";
  m.origin = m.created = from_ns(steady_ns());
  m.payload = std::make_shared<TypedPayload<T>>(std::move(value));
  return m;
}

// One message at a time, the publisher waiting for it on the far side: latency without queueing.
template <class T>
void hop(benchmark::State& state, T value, bool mqtt) {
  std::unique_ptr<Bus> from, to;
  if (mqtt) {
    from = std::make_unique<mqtt::MqttBus>(broker().client("bench"));
    to = std::make_unique<mqtt::MqttBus>(broker().client("bench"));
  } else {
    from = std::make_unique<LocalBus>();
  }
  Bus& far = mqtt ? *to : *from;
  std::atomic<int> arrived{0};
  std::int64_t latency_ns = 0;
  SubscribeOptions options;
  options.delivery = Delivery::Inline;
  auto sub = far.subscribe(std::string(T::kType), [&](const Message& m) {
    latency_ns = steady_ns() - to_ns(m.created);
    arrived.store(1, std::memory_order_release);
  }, options);
  std::vector<std::int64_t> samples;
  for (auto _ : state) {
    arrived.store(0, std::memory_order_relaxed);
    from->publish(stamped(value));
    while (arrived.load(std::memory_order_acquire) == 0) std::this_thread::yield();
    samples.push_back(latency_ns);
  }
  report_percentiles(state, samples);
  from->shutdown();
  if (to) to->shutdown();
}

Utterance utterance() {
  Utterance u;
  u.text = "The walls of Dubrovnik are nearly two kilometres long.";
  u.addressee = "left";
  u.state = "tour";
  return u;
}

void BM_HopLocalInline(benchmark::State& state) { hop(state, utterance(), false); }
void BM_HopMqttQos1Utterance(benchmark::State& state) { hop(state, utterance(), true); }
void BM_HopMqttQos0Motion(benchmark::State& state) {
  MotionArea m;
  m.camera = "front";
  m.area = "left";
  m.present = true;
  m.activity = 0.12;
  hop(state, m, true);
}

// The messages of the bundled session that cross the broker (raw media stay local), from an event log.
const std::vector<Message>& traffic() {
  static const std::vector<Message> messages = [] {
    std::vector<Message> out;
    const char* path = std::getenv("DUBRAVKA_BENCH_EVENTS");
    if (!path) return out;
    const MessageRegistry registry = MessageRegistry::with_core_types();
    EventLogReader reader(path, registry);
    const mqtt::MqttBusOptions defaults;
    while (auto m = reader.next())
      if (!defaults.local_only.count(m->type)) out.push_back(std::move(*m));
    return out;
  }();
  return messages;
}

// The session's traffic published as fast as the far side takes it; items: messages, bytes: JSON sent.
void mix(benchmark::State& state, bool mqtt) {
  const std::vector<Message>& messages = traffic();
  if (messages.empty()) {
    state.SkipWithError("set DUBRAVKA_BENCH_EVENTS to an event log (bench/README.md)");
    return;
  }
  std::int64_t bytes = 0;
  std::size_t lost = 0;
  for (const auto& m : messages) bytes += static_cast<std::int64_t>(m.payload_json().dump().size());
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Bus> from, to;
    mqtt::MqttBusOptions options = broker().client("bench");
    options.queue_capacity = messages.size() + 1;  // measure the transport, not the queue's drops
    if (mqtt) {
      from = std::make_unique<mqtt::MqttBus>(options);
      to = std::make_unique<mqtt::MqttBus>(options);
    } else {
      from = std::make_unique<LocalBus>();
    }
    Bus& far = mqtt ? *to : *from;
    std::atomic<std::size_t> arrived{0};
    SubscribeOptions sub_options;
    sub_options.delivery = Delivery::Inline;
    auto sub = far.subscribe("*", [&](const Message&) { arrived.fetch_add(1, std::memory_order_relaxed); }, sub_options);
    state.ResumeTiming();
    for (const auto& m : messages) from->publish(m);
    // Everything, or what QoS 0 lost (counted below) once the far side has been quiet for a second.
    std::size_t last = 0;
    for (int quiet = 0; arrived.load(std::memory_order_relaxed) < messages.size() && quiet < 1000;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const std::size_t now = arrived.load(std::memory_order_relaxed);
      quiet = now == last ? quiet + 1 : 0;
      last = now;
    }
    lost += messages.size() - arrived.load();
    state.PauseTiming();
    from->shutdown();
    if (to) to->shutdown();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(messages.size()));
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["messages"] = static_cast<double>(messages.size());
  state.counters["lost"] = static_cast<double>(lost);
}

void BM_SessionMixLocal(benchmark::State& state) { mix(state, false); }
void BM_SessionMixMqtt(benchmark::State& state) { mix(state, true); }

}  // namespace

BENCHMARK(BM_HopLocalInline)->Iterations(20000)->UseRealTime();
BENCHMARK(BM_HopMqttQos1Utterance)->Iterations(5000)->UseRealTime();
BENCHMARK(BM_HopMqttQos0Motion)->Iterations(5000)->UseRealTime();
BENCHMARK(BM_SessionMixLocal)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SessionMixMqtt)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
