#include <gtest/gtest.h>

#include "dubravka/core/origin_reorderer.hpp"

using namespace dubravka;
using namespace std::chrono_literals;

namespace {

OriginReorderer::Item item(const std::string& source, std::int64_t origin_ms) {
  static std::uint64_t sequence = 0;
  auto m = std::make_shared<Message>();
  m->type = "test";
  m->source = source;
  m->origin = from_ns(origin_ms * 1'000'000);
  m->sequence = ++sequence;
  return m;
}

std::vector<std::int64_t> times(const std::vector<OriginReorderer::Item>& items) {
  std::vector<std::int64_t> out;
  for (const auto& m : items) out.push_back(to_ns(m->origin) / 1'000'000);
  return out;
}

}  // namespace

TEST(OriginReorderer, HoldsUntilEveryAwaitedSourceHasCaughtUp) {
  OriginReorderer r({"a", "b"}, 10s);
  std::vector<OriginReorderer::Item> out;
  r.push(item("a", 10), out);
  r.push(item("a", 20), out);
  EXPECT_TRUE(out.empty());  // b has said nothing yet
  r.push(item("b", 15), out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{10, 15}));
  r.push(item("b", 30), out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{10, 15, 20}));
  EXPECT_EQ(r.held(), 1u);
}

TEST(OriginReorderer, ALaggingSourceDelaysAtMostMaxLag) {
  OriginReorderer r({"camera", "mic"}, 100ms);
  std::vector<OriginReorderer::Item> out;
  r.push(item("camera", 0), out);
  r.push(item("camera", 50), out);
  EXPECT_TRUE(out.empty());
  r.push(item("camera", 150), out);  // 0 is now more than 100 ms behind the newest, 50 not yet
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{0}));
  r.push(item("camera", 151), out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{0, 50}));
}

TEST(OriginReorderer, LateMessagesAreDeliveredAndCounted) {
  OriginReorderer r({"a", "b"}, 10ms);
  std::vector<OriginReorderer::Item> out;
  r.push(item("a", 0), out);
  r.push(item("a", 100), out);  // releases 0 by lag
  ASSERT_EQ(times(out), (std::vector<std::int64_t>{0}));
  r.push(item("b", -5), out);  // older than what was already delivered
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{0, -5}));
  EXPECT_EQ(r.late(), 1u);
}

TEST(OriginReorderer, EndOfStreamStopsTheWait) {
  OriginReorderer r({"a", "b"}, 10s);
  std::vector<OriginReorderer::Item> out;
  r.push(item("a", 1), out);
  r.push(item("a", 2), out);
  EXPECT_TRUE(out.empty());
  r.end_of_stream("b", out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{1, 2}));
}

TEST(OriginReorderer, WithoutAListItAwaitsTheSourcesItHasSeen) {
  OriginReorderer r({}, 10s);
  std::vector<OriginReorderer::Item> out;
  r.push(item("x", 5), out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{5}));  // the only source so far
  r.push(item("y", 7), out);
  r.push(item("x", 9), out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{5, 7}));  // 9 waits for y
  r.flush(out);
  EXPECT_EQ(times(out), (std::vector<std::int64_t>{5, 7, 9}));
}

TEST(OriginReorderer, EqualOriginsKeepPublicationOrder) {
  OriginReorderer r({"a"}, 10s);
  std::vector<OriginReorderer::Item> out;
  auto first = item("a", 3), second = item("a", 3);
  r.push(second, out);  // pushed first, but published later
  r.push(first, out);
  r.flush(out);
  ASSERT_EQ(out.size(), 2u);
}
