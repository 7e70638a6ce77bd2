// Loading and replaying the bundled recorded session: how fast a test or the kiosk gets going.
#include <benchmark/benchmark.h>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session_reader.hpp"

using namespace dubravka;

namespace {

const std::filesystem::path kSession = std::filesystem::path(DUBRAVKA_TEST_DATA) / "recorded_sessions/synthetic_two_visitors";

void BM_LoadSession(benchmark::State& state) {
  SessionLoadOptions options;
  options.decode_all_frames = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(load_session(kSession, options));
  state.SetLabel(options.decode_all_frames ? "decode every frame" : "headers only");
}

void BM_ReplaySession(benchmark::State& state) {
  const Session session = load_session(kSession, SessionLoadOptions{false});
  for (auto _ : state) {
    VirtualClock clock;
    LocalBus bus;
    ReplayStats stats = replay_session(session, bus, clock);
    bus.shutdown();
    benchmark::DoNotOptimize(stats);
  }
  // Session seconds replayed per wall second.
  state.counters["x_realtime"] = benchmark::Counter(to_seconds(session.duration) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_LoadSession)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplaySession)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
