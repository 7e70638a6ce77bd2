// Users across two cameras (issue 17, item 2): the rules, without pixels. The replay of a two-camera
// session with rendered visitors is in two_cameras_test.cpp.
#include <gtest/gtest.h>

#include "dubravka/perception/camera_fusion.hpp"

using namespace dubravka;
using namespace dubravka::perception;

namespace {

Users seen(std::vector<UserState> users) {
  Users u;
  u.users = std::move(users);
  return u;
}
UserState here(const std::string& area, const std::string& attention = "", int track = -1) {
  return UserState{area, true, attention, track, false};
}
UserState gone(const std::string& area) { return UserState{area, false, "", -1, false}; }

// "wide" sees both areas, "near" only the right one.
CameraFusion two() { return CameraFusion({{"wide", {"left", "right"}}, {"near", {"right"}}}); }

}  // namespace

TEST(CameraFusion, AVisitorSeenByBothCamerasIsOneUser) {
  CameraFusion f = two();
  auto c = f.update("near", seen({here("right")}));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].event, "arrival");
  EXPECT_EQ(c[0].area, "right");
  EXPECT_EQ(c[0].count, 1);
  ASSERT_EQ(c[0].users.size(), 2u);
  EXPECT_EQ(c[0].users[0].area, "left");
  EXPECT_TRUE(f.update("wide", seen({gone("left"), here("right")})).empty()) << "the same user, no second arrival";
  EXPECT_EQ(f.state().count, 1);
  // She leaves the near camera's view first: still seen by the wide one.
  EXPECT_TRUE(f.update("near", seen({gone("right")})).empty());
  c = f.update("wide", seen({gone("left"), gone("right")}));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].event, "departure");
  EXPECT_EQ(c[0].count, 0);
}

TEST(CameraFusion, ACameraThatStopsLeavesTheOtherWorking) {
  CameraFusion f = two();
  f.update("wide", seen({here("left"), here("right")}));
  f.update("near", seen({here("right")}));
  EXPECT_EQ(f.state().count, 2);
  // The near camera stops: the wide one still sees both.
  EXPECT_TRUE(f.stopped("near").empty());
  EXPECT_EQ(f.working(), std::vector<std::string>{"wide"});
  EXPECT_EQ(f.state().count, 2);
  // The near one comes back, then the wide one stops:
  f.started("near");
  f.update("near", seen({here("right")}));
  EXPECT_TRUE(f.stopped("wide").empty()) << "right is still seen by near; left is seen by nobody and holds";
  EXPECT_EQ(f.state().count, 2);
  // The right visitor leaves: the near camera alone says so.
  auto c = f.update("near", seen({gone("right")}));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].event, "departure");
  EXPECT_EQ(c[0].area, "right");
  EXPECT_EQ(c[0].count, 1);
}

TEST(CameraFusion, AStoppedCameraThatStillSaidPresentNoLongerCounts) {
  CameraFusion f = two();
  f.update("wide", seen({gone("left"), gone("right")}));
  f.update("near", seen({here("right")}));
  EXPECT_EQ(f.state().count, 1);
  // near's last word was "present", but it stopped and wide, working, sees nobody there.
  auto c = f.stopped("near");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].event, "departure");
}

TEST(CameraFusion, AttentionComesFromTheCameraThatTracksTheFace) {
  CameraFusion f = two();
  f.update("wide", seen({gone("left"), here("right")}));  // motion only: attention unknown
  auto c = f.update("near", seen({here("right", "agent", 4)}));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].event, "attention");
  EXPECT_EQ(c[0].users[1].attention, "agent");
  EXPECT_EQ(c[0].users[1].track, 4);
  // Both track a face: the first camera (wide) decides.
  c = f.update("wide", seen({gone("left"), here("right", "away", 2)}));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].users[1].attention, "away");
  // Neither has a judgement any more: the last one stands.
  f.update("near", seen({here("right")}));
  f.update("wide", seen({gone("left"), here("right")}));
  EXPECT_EQ(f.state().users[1].attention, "away");
}
