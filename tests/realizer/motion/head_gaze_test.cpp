// Head movements and gaze on the pose stream.
#include "motion_test_support.hpp"

namespace dubravka::realizer::motion::test {
namespace {

float head_pitch(const Frame& f) { return forward_angles(f.rot[index(Joint::Head)]).y; }
float head_yaw(const Frame& f) { return forward_angles(f.rot[index(Joint::Head)]).x; }

TEST(Head, NodPitchesTheHeadWithinItsWindowAndReturnsToRest) {
  for (const char* name : {"dubravka", "robot_expressive"}) {
    Harness h(name);
    h.submit(bml("<head id=\"h1\" lexeme=\"NOD\" amount=\"0.8\" start=\"0.5\"/>"));
    std::vector<Frame> frames = h.run(2.0, 1.0 / 60);
    double start = sync_time(frames, "h1", "start"), stroke = sync_time(frames, "h1", "stroke"), end = sync_time(frames, "h1", "end");
    float peak = 0;
    double peak_t = 0;
    for (const Frame& f : frames) {
      float p = head_pitch(f);
      if (f.t <= start || f.t >= end) {
        EXPECT_NEAR(p, 0.0f, 0.05f) << name << " t=" << f.t;
      }
      if (p > peak) peak = p, peak_t = f.t;
    }
    EXPECT_GT(peak, 0.8f * 22.0f * 0.9f) << name;  // pitched down by about amount * 22 degrees
    EXPECT_NEAR(peak_t, stroke, 1.0 / 60 + 1e-9) << name;
    EXPECT_LT(head_pitch(frames.back()), 0.05f);
  }
}

TEST(Head, RepeatedNodsAreSmallerEachTime) {
  Harness h("dubravka");
  h.submit(bml("<head id=\"h1\" lexeme=\"NOD\" repetition=\"3\" amount=\"1\"/>"));
  std::vector<Frame> frames = h.run(2.5, 1.0 / 120);
  std::vector<float> at;
  for (const char* s : {"stroke:1", "stroke:2", "stroke:3"}) {
    double ts = sync_time(frames, "h1", s);
    for (const Frame& f : frames)
      if (std::abs(f.t - ts) < 0.5 / 120) at.push_back(head_pitch(f));
  }
  ASSERT_EQ(at.size(), 3u);
  EXPECT_GT(at[0], at[1]);
  EXPECT_GT(at[1], at[2]);
  EXPECT_GT(at[2], 3.0f);
}

TEST(Head, ShakeTurnsBothWaysAndOrientationStays) {
  Harness h("dubravka");
  h.submit(bml("<head id=\"h1\" lexeme=\"SHAKE\" repetition=\"2\"/>"));
  std::vector<Frame> frames = h.run(2.0, 1.0 / 60);
  float lo = 0, hi = 0;
  for (const Frame& f : frames) lo = std::min(lo, head_yaw(f)), hi = std::max(hi, head_yaw(f));
  EXPECT_GT(hi, 5.0f);
  EXPECT_LT(lo, -5.0f);
  h.submit(bml("<head id=\"o1\" action=\"orientation\" orientation=\"left\" amount=\"1\"/>", "bml2"));
  frames = h.run(5.0, 0.1);
  EXPECT_NEAR(head_yaw(frames.back()), 25.0f, 0.5f);  // a direction shift stays
}

// A gaze 40 degrees to the left: eyes and head turn left, and the saccade lands at the scheduled ready time.
TEST(Gaze, FortyDegreesLeftTurnsEyesAndHeadAndLandsAtReady) {
  Harness h("dubravka");
  const Rig& r = h.rig_ref();
  glm::vec3 eyes = r.rest_position(Joint::Head) + r.eye_centre_offset();
  glm::vec3 target = eyes + 2.0f * glm::vec3(std::sin(glm::radians(40.0f)), 0, std::cos(glm::radians(40.0f)));
  h.targets().set("spot", target);
  h.submit(bml("<gaze id=\"g1\" target=\"spot\" start=\"0.5\"/>"));
  std::vector<Frame> frames = h.run(3.0, 1.0 / 240);
  double start = sync_time(frames, "g1", "start"), ready = sync_time(frames, "g1", "ready");
  auto gaze_error = [&](const Frame& f) {
    glm::vec3 eye = 0.5f * (f.p(Joint::LeftEye) + f.p(Joint::RightEye));
    glm::vec3 dir = f.rot[index(Joint::LeftEye)] * glm::vec3(0, 0, 1);
    return glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(dir), glm::normalize(target - eye)), -1.0f, 1.0f)));
  };
  const Frame* at_ready = nullptr;
  const Frame* before_ready = nullptr;
  for (const Frame& f : frames) {
    if (std::abs(f.t - ready) < 0.5 / 240) at_ready = &f;
    if (std::abs(f.t - (ready - 0.02)) < 0.5 / 240) before_ready = &f;
    if (f.t < start) {
      EXPECT_LT(std::abs(forward_angles(f.rot[index(Joint::LeftEye)]).x), 0.05f);
    }
  }
  ASSERT_TRUE(at_ready && before_ready);
  EXPECT_LT(gaze_error(*at_ready), 1.5f);     // on target at ready
  EXPECT_GT(gaze_error(*before_ready), 3.0f); // still moving just before
  const Frame& hold = frames[static_cast<std::size_t>((ready + 0.5) * 240)];
  EXPECT_LT(gaze_error(hold), 1.5f);          // stays on target while the head catches up
  float head = head_yaw(hold);
  float eye_in_head = forward_angles(glm::inverse(hold.rot[index(Joint::Head)]) * hold.rot[index(Joint::LeftEye)]).x;
  EXPECT_GT(head, 20.0f);                     // beyond 15 degrees the head follows
  EXPECT_GT(eye_in_head, 5.0f);               // and the eyes are turned left in the head
  EXPECT_LT(std::abs(head_yaw(frames.back())), 1.0f);  // gaze returns after relax
}

TEST(Gaze, SmallShiftsMoveOnlyTheEyesAndGazeShiftKeepsTheNewDefault) {
  Harness h("dubravka");
  h.submit(bml("<gazeShift id=\"g1\" target=\"user.left\" influence=\"NECK\"/>"));
  std::vector<Frame> frames = h.run(3.0, 1.0 / 30);
  EXPECT_GT(head_yaw(frames.back()), 5.0f);  // still looking at user.left long after the shift ended
  Harness small("dubravka");
  const Rig& r = small.rig_ref();
  glm::vec3 eyes = r.rest_position(Joint::Head) + r.eye_centre_offset();
  small.targets().set("near", eyes + glm::vec3(std::sin(glm::radians(10.0f)), 0, std::cos(glm::radians(10.0f))));
  small.submit(bml("<gaze id=\"g2\" target=\"near\"/>"));
  frames = small.run(0.6, 1.0 / 30);
  for (const Frame& f : frames) EXPECT_LT(std::abs(head_yaw(f)), 0.01f);
}

TEST(Gaze, FollowsATargetThatMovesAndUsesTheHeadOnARigWithoutEyes) {
  Harness h("robot_expressive");
  h.targets().set("visitor", {3, 3.3f, 6});
  h.submit(bml("<gaze id=\"g1\" target=\"visitor\" start=\"0\"/>"));
  h.run(0.8, 1.0 / 30);
  Frame a = h.step(0.9);
  h.targets().set("visitor", {-3, 3.3f, 6});
  h.run(1.2, 1.0 / 30);
  Frame b = h.step(1.25);
  EXPECT_GT(head_yaw(a), 15.0f);
  EXPECT_LT(head_yaw(b), head_yaw(a) - 10.0f);
}

TEST(Gaze, LargeShiftsBringABlink) {
  Harness h("dubravka");
  h.targets().set("far_left", {3, 1.6f, 1});
  h.submit(bml("<gaze id=\"g1\" target=\"far_left\" start=\"0.3\"/>"));
  std::vector<Frame> frames = h.run(0.8, 1.0 / 60);
  float blink = 0;
  for (const Frame& f : frames) blink = std::max(blink, f.pose.channels[au_channel(45)]);
  EXPECT_GT(blink, 0.9f);
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
