// Users from motion and faces together.
#include <gtest/gtest.h>

#include "dubravka/perception/user_fusion.hpp"

using namespace dubravka;
using namespace dubravka::perception;
using namespace std::chrono_literals;

namespace {

struct Feed {
  UserFusion fusion{{"left", "right"}};
  TimePoint t{};
  std::vector<Users> events;
  // One 100 ms frame.
  void frame(bool left_motion, bool right_motion, std::vector<FaceOrientation> faces = {}) {
    t += 100ms;
    std::vector<MotionArea> m = {{"cam", "left", left_motion, "", 0}, {"cam", "right", right_motion, "", 0}};
    for (auto& u : fusion.update(t, m, faces)) events.push_back(u);
  }
  void frames(int n, bool l, bool r, std::vector<FaceOrientation> faces = {}) {
    for (int i = 0; i < n; ++i) frame(l, r, faces);
  }
};

FaceOrientation face(const std::string& area, int track, const std::string& attention) {
  FaceOrientation f;
  f.camera = "cam";
  f.area = area;
  f.track = track;
  f.attention = attention;
  f.width = f.height = 80;
  return f;
}

}  // namespace

TEST(UserFusion, MotionAloneMakesUsersWithUnknownAttention) {
  Feed f;
  f.frames(3, false, false);
  f.frames(5, true, false);
  ASSERT_EQ(f.events.size(), 1u);
  EXPECT_EQ(f.events[0].event, "arrival");
  EXPECT_EQ(f.events[0].area, "left");
  EXPECT_EQ(f.events[0].count, 1);
  ASSERT_EQ(f.events[0].users.size(), 2u);
  EXPECT_TRUE(f.events[0].users[0].present);
  EXPECT_EQ(f.events[0].users[0].attention, "");
  EXPECT_EQ(f.events[0].users[0].track, -1);
  f.frames(5, true, true);
  ASSERT_EQ(f.events.size(), 2u);
  EXPECT_EQ(f.events[1].count, 2);
  f.frames(5, false, true);
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(f.events[2].event, "departure");
  EXPECT_EQ(f.events[2].area, "left");
  EXPECT_EQ(f.events[2].count, 1);
  EXPECT_FALSE(f.events[2].users[0].present);
}

TEST(UserFusion, TurningAwayKeepsTheUserAndMakesThemAway) {
  Feed f;
  f.frames(5, true, false, {face("left", 7, "agent")});
  ASSERT_EQ(f.events.size(), 1u);
  EXPECT_EQ(f.events[0].users[0].attention, "agent");
  EXPECT_EQ(f.events[0].users[0].track, 7);
  // The visitor turns away: the face is lost, motion still says they are there.
  f.frames(10, true, false);
  ASSERT_EQ(f.events.size(), 2u);
  EXPECT_EQ(f.events[1].event, "attention");
  EXPECT_EQ(f.events[1].users[0].attention, "away");
  EXPECT_TRUE(f.events[1].users[0].present);
  EXPECT_EQ(f.events[1].count, 1);
  // And back.
  f.frames(5, true, false, {face("left", 9, "agent")});
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(f.events[2].users[0].attention, "agent");
  EXPECT_EQ(f.events[2].users[0].track, 9);
}

TEST(UserFusion, AFaceKeepsAStillUserWhenMotionFades) {
  Feed f;
  f.frames(5, true, false, {face("left", 1, "agent")});
  f.frames(30, false, false, {face("left", 1, "agent")});
  ASSERT_EQ(f.events.size(), 1u);
  f.frames(10, false, false);  // now the face is gone too
  ASSERT_EQ(f.events.size(), 2u);
  EXPECT_EQ(f.events[1].event, "departure");
}

TEST(UserFusion, ShortAttentionFlickersAreIgnored) {
  Feed f;
  f.frames(5, true, true, {face("left", 1, "agent"), face("right", 2, "agent")});
  const std::size_t before = f.events.size();
  f.frame(true, true, {face("left", 1, "other"), face("right", 2, "agent")});  // one frame only
  f.frames(5, true, true, {face("left", 1, "agent"), face("right", 2, "agent")});
  EXPECT_EQ(f.events.size(), before);
  f.frames(6, true, true, {face("left", 1, "other"), face("right", 2, "other")});
  ASSERT_EQ(f.events.size(), before + 2);
  EXPECT_EQ(f.events.back().users[0].attention, "other");
  EXPECT_EQ(f.events.back().users[1].attention, "other");
}

TEST(UserFusion, FaceWithoutMotionArrivesAfterAWhile) {
  Feed f;
  f.frame(false, false, {face("right", 3, "agent")});
  EXPECT_TRUE(f.events.empty());
  f.frames(3, false, false, {face("right", 3, "agent")});
  ASSERT_EQ(f.events.size(), 1u);
  EXPECT_EQ(f.events[0].area, "right");
  EXPECT_EQ(f.events[0].users[1].attention, "agent");
}

// Thesis 5.6: somebody watching from the background (a whole upright figure, narrow since far back) is
// no user but an observer, published after a while; stepping in, she becomes a user. A visitor walking
// in off the picture's side looks narrow while cut, and counts as soon as what is in view is wide.
TEST(UserFusion, AFigureFarBackIsAnObserverUntilSheStepsIn) {
  UserFusion fusion{{"left", "right"}};
  TimePoint t{};
  std::vector<Users> events;
  auto frames = [&](int n, MotionArea right) {
    for (int i = 0; i < n; ++i) {
      t += 100ms;
      std::vector<MotionArea> m = {{"cam", "left", false, "", 0, 0, false}, right};
      for (auto& u : fusion.update(t, m, {})) events.push_back(u);
    }
  };
  frames(3, {"cam", "right", false, "", 0, 0, false});
  frames(5, {"cam", "right", true, "", 0.02, 0.10, true});   // walking in, cut by the picture's side
  frames(24, {"cam", "right", true, "", 0, 0.16, false});    // standing far back: 2.9 s in all
  EXPECT_TRUE(events.empty()) << events.size() << " events, first " << events[0].event;
  frames(2, {"cam", "right", true, "", 0, 0.16, false});
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].event, "observer");
  EXPECT_EQ(events[0].count, 0);
  EXPECT_TRUE(events[0].users[1].observer);
  EXPECT_FALSE(events[0].users[1].present);
  frames(3, {"cam", "right", true, "", 0.01, 0.30, false});  // steps in: wide
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].event, "arrival");
  EXPECT_EQ(events[1].count, 1);
  EXPECT_FALSE(events[1].users[1].observer);

  // A visitor walking in at the kiosk: counted while still cut, once what is in view is wide.
  UserFusion other{{"left", "right"}};
  t = {};
  std::vector<Users> got;
  for (double w : {0.05, 0.12, 0.22, 0.3}) {
    t += 100ms;
    std::vector<MotionArea> m = {{"cam", "left", true, "", 0.05, w, true}, {"cam", "right", false, "", 0, 0, false}};
    for (auto& u : other.update(t, m, {})) got.push_back(u);
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].event, "arrival");
  EXPECT_EQ(got[0].area, "left");
}
