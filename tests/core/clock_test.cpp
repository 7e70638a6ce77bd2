#include <gtest/gtest.h>

#include <thread>

#include "dubravka/core/clock.hpp"

using namespace dubravka;
using namespace std::chrono_literals;

TEST(VirtualClock, MovesOnlyWhenTold) {
  VirtualClock clock(from_ns(1000));
  EXPECT_EQ(to_ns(clock.now()), 1000);
  clock.advance(5ns);
  EXPECT_EQ(to_ns(clock.now()), 1005);
  EXPECT_TRUE(clock.set(from_ns(2000)));
  EXPECT_EQ(to_ns(clock.now()), 2000);
}

TEST(VirtualClock, NeverGoesBackwards) {
  VirtualClock clock(from_ns(2000));
  EXPECT_FALSE(clock.set(from_ns(1999)));
  EXPECT_EQ(to_ns(clock.now()), 2000);
  clock.advance(-5ns);
  EXPECT_EQ(to_ns(clock.now()), 2000);
}

TEST(VirtualClock, SleeperWakesWhenTimeIsReached) {
  VirtualClock clock(from_ns(0));
  std::atomic<bool> woke{false};
  std::thread sleeper([&] {
    EXPECT_TRUE(clock.sleep_until(from_ns(100)));
    EXPECT_GE(to_ns(clock.now()), 100);
    woke = true;
  });
  clock.advance(50ns);
  std::this_thread::sleep_for(20ms);  // the sleeper must still be waiting at t=50
  EXPECT_FALSE(woke.load());
  clock.set(from_ns(100));
  sleeper.join();
  EXPECT_TRUE(woke.load());
}

TEST(VirtualClock, SleepUntilThePastReturnsAtOnce) {
  VirtualClock clock(from_ns(500));
  EXPECT_TRUE(clock.sleep_until(from_ns(100)));
}

TEST(VirtualClock, InterruptWakesSleepersWithFalse) {
  VirtualClock clock(from_ns(0));
  std::thread sleeper([&] { EXPECT_FALSE(clock.sleep_until(from_ns(1'000'000))); });
  std::this_thread::sleep_for(10ms);
  clock.interrupt();
  sleeper.join();
  EXPECT_FALSE(clock.sleep_until(from_ns(1'000'000'000)));  // later sleeps do not block either
}

TEST(SystemClock, FollowsWallTimeAndCanBeInterrupted) {
  SystemClock clock;
  const TimePoint a = clock.now();
  EXPECT_TRUE(clock.sleep_until(a + 2ms));
  EXPECT_GE(clock.now() - a, 2ms);
  std::thread sleeper([&] { EXPECT_FALSE(clock.sleep_until(clock.now() + 60s)); });
  clock.interrupt();
  sleeper.join();
}
