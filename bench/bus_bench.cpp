// Bus publish-to-delivery latency (median, p99) and throughput with four subscribers.
// Target (issue 2): median under 5 microseconds in-process, over 1 million messages/s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "dubravka/core/local_bus.hpp"

using namespace dubravka;

namespace {

// The benchmark's own stopwatch; components never read the OS clock, a benchmark must.
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Stamp {
  static constexpr std::string_view kType = "bench.stamp";
  std::int64_t sent_ns = 0;
};
void to_json(nlohmann::json& j, const Stamp& s) { j = {{"sent_ns", s.sent_ns}}; }

void report_percentiles(benchmark::State& state, std::vector<std::int64_t>& samples) {
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  state.counters["median_us"] = static_cast<double>(samples[samples.size() / 2]) / 1000.0;
  state.counters["p99_us"] = static_cast<double>(samples[samples.size() * 99 / 100]) / 1000.0;
}

// One message at a time, the publisher waiting for its delivery: pure latency, no queueing.
void latency(benchmark::State& state, Delivery delivery) {
  VirtualClock clock;
  LocalBus bus;
  std::atomic<std::int64_t> received_at{0};
  std::int64_t latency_ns = 0;
  SubscribeOptions options;
  options.delivery = delivery;
  auto sub = bus.subscribe("bench.*", [&](const Message& m) {
    latency_ns = steady_ns() - m.get<Stamp>()->sent_ns;
    received_at.store(1, std::memory_order_release);
  }, options);
  std::vector<std::int64_t> samples;
  samples.reserve(1 << 20);
  for (auto _ : state) {
    received_at.store(0, std::memory_order_relaxed);
    bus.publish(make_message(Stamp{steady_ns()}, "bench", {}, clock));
    // Yield while waiting: on two cores a tight spin would steal the delivery thread's core.
    while (received_at.load(std::memory_order_acquire) == 0) std::this_thread::yield();
    samples.push_back(latency_ns);
  }
  report_percentiles(state, samples);
  bus.shutdown();
}

void BM_LatencyInline(benchmark::State& state) { latency(state, Delivery::Inline); }
void BM_LatencyQueued(benchmark::State& state) { latency(state, Delivery::Queued); }

// A stream of messages to four subscribers; the time runs until the last one has everything.
void throughput(benchmark::State& state, Delivery delivery) {
  const int batch = static_cast<int>(state.range(0));
  VirtualClock clock;
  std::vector<std::int64_t> samples;
  for (auto _ : state) {
    state.PauseTiming();
    LocalBus bus;
    std::atomic<std::int64_t> delivered{0};
    std::vector<Subscription> subs;
    std::vector<std::vector<std::int64_t>> lat(4);
    for (int i = 0; i < 4; ++i) {
      SubscribeOptions options;
      options.delivery = delivery;
      options.capacity = 1 << 16;
      options.overflow = Overflow::Block;
      options.spin_yields = static_cast<int>(state.range(1));
      lat[i].reserve(static_cast<std::size_t>(batch) / 64 + 1);
      subs.push_back(bus.subscribe("bench.*", [&, i](const Message& m) {
        if ((m.sequence & 63) == 0) lat[i].push_back(steady_ns() - m.get<Stamp>()->sent_ns);
        delivered.fetch_add(1, std::memory_order_relaxed);
      }, options));
    }
    state.ResumeTiming();
    for (int n = 0; n < batch; ++n) bus.publish(make_message(Stamp{steady_ns()}, "bench", {}, clock));
    while (delivered.load(std::memory_order_relaxed) < 4LL * batch) std::this_thread::yield();
    state.PauseTiming();
    bus.shutdown();
    for (auto& l : lat) samples.insert(samples.end(), l.begin(), l.end());
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * batch);  // messages published (each to 4 subscribers)
  report_percentiles(state, samples);
}

void BM_Throughput4Inline(benchmark::State& state) { throughput(state, Delivery::Inline); }
void BM_Throughput4Queued(benchmark::State& state) { throughput(state, Delivery::Queued); }

}  // namespace

BENCHMARK(BM_LatencyInline)->Iterations(200000);
BENCHMARK(BM_LatencyQueued)->Iterations(20000)->UseRealTime();
// Second argument: the delivery threads' yield-spin before sleeping (SubscribeOptions::spin_yields).
BENCHMARK(BM_Throughput4Inline)->Args({200000, 0})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Throughput4Queued)->Args({200000, 0})->Args({200000, 4})->Args({200000, 32})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
