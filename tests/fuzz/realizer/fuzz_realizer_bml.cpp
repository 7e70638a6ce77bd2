// libFuzzer target: arbitrary bytes as BML (or RealActor <act>) text. Parses, plans every block,
// checks the planner's promises (finite times, ordered sync points, nothing before block start),
// then runs the blocks on a virtual clock to the end.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dubravka/core/clock.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/planner.hpp"
#include "dubravka/realizer/realizer.hpp"

using namespace dubravka;
using namespace dubravka::realizer;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const EstimatedSpeechTiming speech;
  const std::string text(reinterpret_cast<const char*>(data), size);

  ParseResult parsed = parse_bml(text, "fuzz.xml");
  for (BlockSpec& spec : parsed.blocks) {
    PlannedBlock plan = plan_block(spec, speech);
    for (const PlannedBehaviour& b : plan.behaviours) {
      double last = -1e-6;
      for (const PlannedSync& s : b.syncs) {
        if (!std::isfinite(s.time) || s.time < -1e-6) std::abort();  // a promise of the planner
        if (s.reported && s.time < last - 1e-6) std::abort();
        if (s.reported) last = s.time;
      }
    }
  }

  // The realizer on the same input: a few blocks at most run (bounded steps keep runs short).
  VirtualClock clock{TimePoint{}};
  RealizerOptions options;
  options.epoch = TimePoint{};
  Realizer realizer(clock, speech, options);
  std::size_t feedback = 0;
  realizer.add_observer([&](const Feedback&) { ++feedback; });
  realizer.submit(text, BmlPriority::Normal, "fuzz.xml");
  for (int step = 0; step < 10000; ++step) {
    auto next = realizer.next_event_time();
    if (!next) break;
    clock.set(*next);
    realizer.update();
  }
  (void)feedback;
  return 0;
}
