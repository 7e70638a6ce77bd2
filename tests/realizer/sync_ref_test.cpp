#include "dubravka/realizer/sync_ref.hpp"

#include <gtest/gtest.h>

namespace dubravka::realizer {
namespace {

TEST(SyncRef, AbsoluteTimes) {
  auto r = parse_sync_ref("6");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->absolute());
  EXPECT_DOUBLE_EQ(r->offset, 6);
  auto q = parse_sync_ref(" bml2:1.5 ");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->block, "bml2");
  EXPECT_DOUBLE_EQ(q->offset, 1.5);
}

TEST(SyncRef, BehaviourSyncWithOffsets) {
  auto a = parse_sync_ref("s1:tm3+0.5");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->behaviour, "s1");
  EXPECT_EQ(a->sync, "tm3");
  EXPECT_DOUBLE_EQ(a->offset, 0.5);
  auto b = parse_sync_ref("g1:stroke-0.2");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->sync, "stroke");
  EXPECT_DOUBLE_EQ(b->offset, -0.2);
  auto c = parse_sync_ref("bml1:speech1:s1");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->block, "bml1");
  EXPECT_EQ(c->behaviour, "speech1");
  EXPECT_EQ(c->sync, "s1");
}

TEST(SyncRef, DashesInsideNamesAreNotOffsets) {
  auto r = parse_sync_ref("my-nod:start-1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->behaviour, "my-nod");
  EXPECT_EQ(r->sync, "start");
  EXPECT_DOUBLE_EQ(r->offset, -1);
}

TEST(SyncRef, IndexedStroke) {
  auto r = parse_sync_ref("nod1:stroke:2+0.1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->behaviour, "nod1");
  EXPECT_EQ(r->sync, "stroke:2");
  EXPECT_NEAR(r->offset, 0.1, 1e-12);
  auto q = parse_sync_ref("bml1:nod1:stroke:3");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->block, "bml1");
  EXPECT_EQ(q->sync, "stroke:3");
}

TEST(SyncRef, RejectsBadSyntaxWithAReason) {
  std::string error;
  EXPECT_FALSE(parse_sync_ref("nod1:relax:2", &error));
  EXPECT_NE(error.find("only stroke"), std::string::npos) << error;
  for (const char* bad : {"", ":", "a:b:c:d:e", "nod1:", "1x", "nod1:stroke:0", "a b:start", "nan", "inf"})
    EXPECT_FALSE(parse_sync_ref(bad, &error)) << bad;
}

TEST(SyncRef, Numbers) {
  EXPECT_EQ(parse_number(" 2.5 "), 2.5);
  EXPECT_EQ(parse_number("-1e1"), -10);
  EXPECT_FALSE(parse_number("2.5s"));
  EXPECT_FALSE(parse_number("1e400"));
}

}  // namespace
}  // namespace dubravka::realizer
