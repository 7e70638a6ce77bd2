// The split figures (issue 20): one hop component to component through the broker, the far component
// being another process (ping-pong: the echo process sends each ping back on another kiosk's topics,
// half the round trip is one hop), and the kiosk's real traffic mix sustained from one process to
// another (the far process counts and says when it has all of them). bench/README.md has the figures.
#include <benchmark/benchmark.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "broker.hpp"
#include "dubravka/core/behaviour_messages.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/time.hpp"

using namespace dubravka;

namespace {

// The benchmark's own stopwatch (components never read the OS clock; a benchmark must).
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

testing::Broker* g_broker = nullptr;
std::vector<Message> g_traffic;  // loaded before the echo process is forked

Message note(const std::string& source, const std::string& text) {
  Utterance u;
  u.text = text;
  u.addressee = "left";
  Message m;
  m.type = std::string(Utterance::kType);
  m.source = source;
  m.origin = m.created = from_ns(steady_ns());
  m.payload = std::make_shared<TypedPayload<Utterance>>(std::move(u));
  return m;
}

// The far component: pings on kiosk bench-a go back on bench-b at once; the mix is counted and, once
// complete, answered with one "done" on bench-b.
[[noreturn]] void echo_process(std::size_t mix_size) {
  mqtt::MqttBus in(g_broker->client("bench-a"));
  mqtt::MqttBus out(g_broker->client("bench-b"));
  std::atomic<std::size_t> counted{0};
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  auto sub = in.subscribe("*", [&](const Message& m) {
    if (m.source == "ping") {
      Message back = m;
      back.source = "pong";
      out.publish(std::move(back));
    } else if (counted.fetch_add(1) + 1 == mix_size) {
      counted = 0;
      out.publish(note("done", "all"));
    }
  }, now);
  for (;;) ::pause();  // until the benchmark ends it (SIGTERM)
}

struct Far {
  std::mutex mutex;
  std::condition_variable changed;
  std::int64_t pong_ns = 0;
  int pongs = 0, dones = 0;
};

void BM_SplitHopProcessToProcess(benchmark::State& state) {
  mqtt::MqttBus to(g_broker->client("bench-a"));
  mqtt::MqttBus from(g_broker->client("bench-b"));
  Far far;
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  auto sub = from.subscribe(std::string(Utterance::kType), [&](const Message& m) {
    if (m.source != "pong") return;
    std::lock_guard lock(far.mutex);
    far.pong_ns = steady_ns() - to_ns(m.created);
    ++far.pongs;
    far.changed.notify_all();
  }, now);
  // The echo process may still be connecting: pings until one comes back.
  {
    std::unique_lock lock(far.mutex);
    for (int i = 0; i < 50 && far.pongs == 0; ++i) {
      lock.unlock();
      to.publish(note("ping", "are you there?"));
      lock.lock();
      far.changed.wait_for(lock, std::chrono::milliseconds(200), [&] { return far.pongs > 0; });
    }
  }
  std::vector<std::int64_t> hops;
  for (auto _ : state) {
    std::unique_lock lock(far.mutex);
    const int before = far.pongs;
    lock.unlock();
    to.publish(note("ping", "The walls of Dubrovnik are nearly two kilometres long."));
    lock.lock();
    if (!far.changed.wait_for(lock, std::chrono::seconds(5), [&] { return far.pongs > before; })) {
      state.SkipWithError("no answer from the echo process within 5 s");
      break;
    }
    hops.push_back(far.pong_ns / 2);
  }
  std::sort(hops.begin(), hops.end());
  if (!hops.empty()) {
    state.counters["hop_median_us"] = static_cast<double>(hops[hops.size() / 2]) / 1000.0;
    state.counters["hop_p99_us"] = static_cast<double>(hops[hops.size() * 99 / 100]) / 1000.0;
  }
  sub.unsubscribe();
}

void BM_SplitSessionMixProcessToProcess(benchmark::State& state) {
  if (g_traffic.empty()) {
    state.SkipWithError("set DUBRAVKA_BENCH_EVENTS to an event log (bench/README.md)");
    return;
  }
  mqtt::MqttBusOptions options = g_broker->client("bench-a");
  options.queue_capacity = g_traffic.size() + 1;  // the transport, not the queue's drops
  mqtt::MqttBus to(options);
  mqtt::MqttBus from(g_broker->client("bench-b"));
  Far far;
  SubscribeOptions now;
  now.delivery = Delivery::Inline;
  auto sub = from.subscribe(std::string(Utterance::kType), [&](const Message& m) {
    if (m.source != "done") return;
    std::lock_guard lock(far.mutex);
    ++far.dones;
    far.changed.notify_all();
  }, now);
  std::int64_t bytes = 0;
  for (const auto& m : g_traffic) bytes += static_cast<std::int64_t>(m.payload_json().dump().size());
  for (auto _ : state) {
    std::unique_lock lock(far.mutex);
    const int before = far.dones;
    lock.unlock();
    for (const auto& m : g_traffic) to.publish(m);
    lock.lock();
    if (!far.changed.wait_for(lock, std::chrono::seconds(30), [&] { return far.dones > before; })) {
      state.SkipWithError("the echo process did not get every message within 30 s (QoS 0 lost?)");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g_traffic.size()));
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["messages"] = static_cast<double>(g_traffic.size());
  sub.unsubscribe();
}

}  // namespace

BENCHMARK(BM_SplitHopProcessToProcess)->Iterations(3000)->UseRealTime();
BENCHMARK(BM_SplitSessionMixProcessToProcess)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  testing::Broker broker;
  g_broker = &broker;
  if (const char* path = std::getenv("DUBRAVKA_BENCH_EVENTS")) {
    const MessageRegistry registry = MessageRegistry::with_core_types();
    EventLogReader reader(path, registry);
    const mqtt::MqttBusOptions defaults;
    while (auto m = reader.next())
      if (!defaults.local_only.count(m->type)) g_traffic.push_back(std::move(*m));
  }
  // Forked before this process has any thread of its own (no bus yet).
  const pid_t echo = ::fork();
  if (echo == 0) echo_process(g_traffic.size());
  benchmark::RunSpecifiedBenchmarks();
  ::kill(echo, SIGTERM);
  int status = 0;
  ::waitpid(echo, &status, 0);
  benchmark::Shutdown();
  return 0;
}
