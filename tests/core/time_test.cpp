#include <gtest/gtest.h>

#include <cmath>

#include "dubravka/core/time.hpp"

using namespace dubravka;

TEST(Time, ParsesUtcWithFraction) {
  auto t = parse_iso8601("2026-12-13T10:00:00.25Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(to_ns(*t), 1797156000LL * 1'000'000'000 + 250'000'000);
}

TEST(Time, AppliesOffsets) {
  auto utc = parse_iso8601("2026-12-13T10:00:00Z");
  auto zagreb = parse_iso8601("2026-12-13T11:00:00+01:00");
  ASSERT_TRUE(utc && zagreb);
  EXPECT_EQ(*utc, *zagreb);
}

TEST(Time, FormatRoundTripsToTheNanosecond) {
  const TimePoint t = from_ns(1797156000123456789LL);
  EXPECT_EQ(format_iso8601(t), "2026-12-13T10:00:00.123456789Z");
  EXPECT_EQ(parse_iso8601(format_iso8601(t)), t);
}

TEST(Time, RejectsMalformedText) {
  for (const char* bad : {"", "2026-12-13", "2026-13-01T00:00:00Z", "2026-02-30T00:00:00Z", "2026-12-13T10:00:00",
                          "2026-12-13T25:00:00Z", "2026-12-13T10:00:00.Z", "2026-12-13T10:00:00Zjunk", "yesterday"})
    EXPECT_FALSE(parse_iso8601(bad)) << bad;
}

TEST(Time, SecondsConversionRounds) {
  EXPECT_EQ(from_seconds(0.1).count(), 100'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(std::chrono::milliseconds(1500)), 1.5);
}

TEST(Time, YearsOutsideTheNanosecondRangeAreRefused) {
  // Found by fuzzing: year 4055 overflowed the 64-bit nanosecond count.
  EXPECT_FALSE(parse_iso8601("4055-01-01T00:00:00Z"));
  EXPECT_FALSE(parse_iso8601("1900-01-01T00:00:00Z"));
  EXPECT_TRUE(parse_iso8601("2200-12-31T23:59:59Z"));
}

TEST(Time, HugeSecondCountsSaturate) {
  EXPECT_GT(from_seconds(1e300).count(), 0);
  EXPECT_LT(from_seconds(-1e300).count(), 0);
  EXPECT_EQ(from_seconds(std::nan("")).count(), 0);
}
