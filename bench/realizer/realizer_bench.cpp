// Planning latency (targets: median under 20 / 100 / 500 us for 5 / 20 / 100 behaviours with
// cross-references) and scheduler overhead per frame with 10 active blocks.
#include <algorithm>
#include <string>

#include <benchmark/benchmark.h>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/realizer.hpp"

namespace {

using namespace dubravka;
using namespace dubravka::realizer;

// A block of n behaviours: one speech with a sync mark per 4 words, and heads, gestures, gazes and
// faces tied to the speech marks and to each other (forward and backward), plus a synchronize.
std::string make_block(int n, const std::string& id = "bench") {
  std::string xml = R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\">";
  int marks = std::max(1, n / 4);
  xml += R"(<speech id="s"><text>)";
  for (int m = 0; m < marks; ++m) xml += "Welcome to the old town <sync id=\"m" + std::to_string(m) + "\"/> ";
  xml += "of Dubrovnik.</text></speech>";
  const char* kinds[] = {"head", "gesture", "gaze", "faceLexeme"};
  for (int i = 1; i < n; ++i) {
    std::string b = "b" + std::to_string(i);
    std::string kind = kinds[i % 4];
    std::string attrs = kind == "head" ? R"( lexeme="NOD")" : kind == "gesture" ? R"( lexeme="BEAT" mode="LEFT_HAND")"
                      : kind == "gaze" ? R"( target="visitor" influence="NECK")" : R"( lexeme="SMILE")";
    std::string timing;
    if (i % 3 == 0) timing = R"( stroke="s:m)" + std::to_string(i % marks) + "\"";
    else if (i % 3 == 1 && i + 1 < n) timing = R"( start="b)" + std::to_string(i + 1) + ":start+0.1\"";  // forward
    else if (i >= 3) timing = R"( start="b)" + std::to_string(i - 2) + ":end\"";  // backward
    else timing = R"( start="s:start")";
    xml += "<" + kind + " id=\"" + b + "\"" + attrs + timing + "/>";
  }
  xml += R"(<constraint><synchronize><sync ref="s:start"/><sync ref="1"/></synchronize></constraint>)";
  return xml + "</bml>";
}

void BM_Plan(benchmark::State& state) {
  static const EstimatedSpeechTiming speech;
  ParseResult parsed = parse_bml(make_block(static_cast<int>(state.range(0))));
  const BlockSpec& spec = parsed.blocks.at(0);
  // The benchmark is only meaningful if every behaviour gets planned. Behaviours of one kind overlap in
  // this block: they are merged (kept, with a warning each), which is part of the work measured.
  PlannedBlock check = plan_block(spec, speech);
  auto other = std::find_if(check.warnings.begin(), check.warnings.end(),
                            [](const Warning& w) { return w.text.find(" merged with ") == std::string::npos; });
  if (check.behaviours.size() != spec.behaviours.size() || other != check.warnings.end()) {
    state.SkipWithError((other == check.warnings.end() ? std::string("behaviours dropped") : other->text).c_str());
    return;
  }
  std::size_t planned = 0;
  for (auto _ : state) {
    PlannedBlock plan = plan_block(spec, speech);  // includes copying the parsed block
    planned = plan.behaviours.size();
    benchmark::DoNotOptimize(plan.duration);
  }
  state.counters["planned"] = static_cast<double>(planned);
}
BENCHMARK(BM_Plan)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_ParseAndPlan(benchmark::State& state) {
  static const EstimatedSpeechTiming speech;
  std::string xml = make_block(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ParseResult parsed = parse_bml(xml);
    PlannedBlock plan = plan_block(std::move(parsed.blocks.at(0)), speech);
    benchmark::DoNotOptimize(plan.duration);
  }
}
BENCHMARK(BM_ParseAndPlan)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// 20 face behaviours chained by references. Each block uses its own lexemes, so that 10 of them can
// run side by side without body-part conflicts dropping anything.
std::string make_face_block(const std::string& id) {
  std::string xml = R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id=")" + id + "\">";
  for (int i = 0; i < 20; ++i) {
    std::string timing = i == 0 ? "" : " start=\"f" + std::to_string(i - 1) + ":attackPeak\"";
    xml += "<faceLexeme id=\"f" + std::to_string(i) + "\" lexeme=\"" + id + "_" + std::to_string(i) + "\"" + timing + "/>";
  }
  return xml + "</bml>";
}

// One 60 Hz frame: advance the clock and update(), with 10 blocks of 20 behaviours running.
void BM_SchedulerFrame(benchmark::State& state) {
  static const EstimatedSpeechTiming speech;
  VirtualClock clock{TimePoint{}};
  RealizerOptions options;
  options.epoch = TimePoint{};
  Realizer realizer(clock, speech, options);
  std::size_t feedback = 0;
  realizer.add_observer([&](const Feedback&) { ++feedback; });
  int generation = 0;
  auto refill = [&] {
    for (int b = 0; b < 10; ++b)
      realizer.submit(make_face_block("g" + std::to_string(generation) + "b" + std::to_string(b)), BmlPriority::Merge);
    ++generation;
  };
  refill();
  realizer.update();
  if (realizer.active_behaviours().size() != 10) {
    state.SkipWithError("expected 10 running behaviours (one per block) at the start");
    return;
  }
  std::size_t active = 0, frames = 0;
  for (auto _ : state) {
    clock.advance(std::chrono::microseconds(16667));
    realizer.update();
    ++frames;
    if (frames % 64 == 0) active += realizer.active_behaviours().size();
    if (realizer.idle()) {
      state.PauseTiming();
      refill();
      state.ResumeTiming();
    }
  }
  state.counters["active_behaviours"] = frames >= 64 ? static_cast<double>(active) / static_cast<double>(frames / 64) : 0;
  state.counters["feedback/frame"] = benchmark::Counter(static_cast<double>(feedback), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SchedulerFrame)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
