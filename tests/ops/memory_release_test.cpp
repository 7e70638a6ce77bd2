// A kiosk that runs for months gives back what a visit used: glibc keeps freed heap pages resident
// below any block still in use above them, so each visit's peak would otherwise stay (issue 19 soak).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/perception_messages.hpp"
#include "dubravka/kiosk/health.hpp"
#include "dubravka/kiosk/kiosk.hpp"
#include "ops_support.hpp"

using namespace dubravka;
using namespace dubravka::kiosk;
using namespace std::chrono_literals;

namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define DUBRAVKA_OWN_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(DUBRAVKA_OWN_ALLOCATOR)
constexpr bool kOwnAllocator = true;  // a sanitizer's allocator: glibc's trimming does not apply
#else
constexpr bool kOwnAllocator = false;
#endif

// 80 MB in small blocks, all freed but the last: the freed pages stay resident until released.
TEST(ReleaseFreeMemory, GivesBackFreedHeapPinnedBelowABlockInUse) {
  if (kOwnAllocator) GTEST_SKIP() << "not glibc's allocator";
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < 160'000; ++i) {
    blocks.emplace_back(new char[500]);
    for (int k = 0; k < 500; k += 64) blocks.back()[k] = static_cast<char>(i);  // resident
  }
  std::unique_ptr<char[]> pin(new char[500]);
  pin[0] = 1;
  blocks.clear();
  const double released = release_free_memory();
  EXPECT_GT(released, 40) << "MB given back";
  EXPECT_LT(release_free_memory(), 5) << "nothing left to give back";
}

Users visitors(int count) {
  Users u;
  u.count = count;
  u.event = count > 0 ? "arrival" : "departure";
  u.area = "left";
  u.users = {{"left", count > 0, "agent", count > 0 ? 1 : -1}, {"right", false, "", -1}};
  return u;
}

// The visit ends when the last visitor has gone and she has finished speaking: once per visit.
TEST(KioskVisits, AVisitEndsWhenTheLastVisitorHasGoneAndSheIsSilent) {
  VirtualClock clock(TimePoint(0s));
  LocalBus bus;
  KioskOptions options;
  options.script = test::kTests / "../scripts/dubrovnik.aiml";
  options.timing = "estimated";
  Kiosk kiosk(bus, clock, options);
  auto run = [&](int ticks) {
    for (int k = 0; k < ticks; ++k) {
      clock.advance(100ms);
      kiosk.tick();
    }
  };
  for (int visit = 1; visit <= 2; ++visit) {
    bus.publish(make_message(visitors(1), "test", clock.now(), clock));
    for (int k = 0; k < 300 && kiosk.realizer_idle(); ++k) run(1);  // she greets
    ASSERT_FALSE(kiosk.realizer_idle());
    bus.publish(make_message(visitors(0), "test", clock.now(), clock));
    run(1);
    EXPECT_EQ(kiosk.visits_ended(), visit - 1) << "still speaking: the visit has not ended";
    run(300);
    EXPECT_EQ(kiosk.visits_ended(), visit);
  }
  EXPECT_GE(kiosk.memory_released_mb(), 0);
}

}  // namespace
