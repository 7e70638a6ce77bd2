// Locomotion, posture and idle behaviour.
#include "motion_test_support.hpp"

namespace dubravka::realizer::motion::test {
namespace {

TEST(Locomotion, WalksToTheTargetWithoutSlidingFeet) {
  Harness h("dubravka");
  h.submit(bml("<locomotion id=\"l1\" target=\"1.0;0;2.0\" manner=\"walk\" start=\"0.2\"/>"));
  const double dt = 1.0 / 60;
  std::vector<Frame> frames = h.run(4.5, dt);
  double end = sync_time(frames, "l1", "end");
  EXPECT_GT(end, 2.0);  // distance / speed
  glm::vec3 root = frames.back().pose.root_position;
  EXPECT_NEAR(root.x, 1.0f, 0.02f);
  EXPECT_NEAR(root.z, 2.0f, 0.02f);
  // The ankles follow the planted feet; a foot on the ground does not move.
  std::array<glm::vec3, 2> previous{};
  bool first = true;
  float worst_slide = 0, worst_reach = 0;
  for (const Frame& f : frames) {
    h.engine();  // (frames were produced by the engine in order)
    std::array<glm::vec3, 2> ankle = {f.p(Joint::LeftFoot), f.p(Joint::RightFoot)};
    float ground = h.rig_ref().rest_position(Joint::LeftFoot).y;
    for (int k = 0; k < 2; ++k) {
      if (!first && ankle[k].y < ground + 0.002f && previous[k].y < ground + 0.002f)
        worst_slide = std::max(worst_slide, glm::distance(glm::vec2(ankle[k].x, ankle[k].z), glm::vec2(previous[k].x, previous[k].z)));
    }
    previous = ankle;
    first = false;
    (void)worst_reach;
  }
  EXPECT_LT(worst_slide, 0.004f);
  // Both feet end beside the root, facing front.
  const Frame& last = frames.back();
  EXPECT_NEAR(last.p(Joint::LeftFoot).z, 2.0f + h.rig_ref().rest_position(Joint::LeftFoot).z, 0.03f);
  EXPECT_NEAR(glm::angle(last.pose.root_rotation), 0.0f, 0.02f);
}

// Heading in degrees about +y from the root rotation (0 faces the visitors, +z).
float heading_of(const Frame& f) {
  const glm::vec3 fwd = f.pose.root_rotation * glm::vec3(0, 0, 1);
  return glm::degrees(std::atan2(fwd.x, fwd.z));
}

// A step to the side (to the other visitor, between both) is taken facing the visitors, not in profile;
// a walk cut short turns her back to face them where she stopped.
TEST(Locomotion, ASidestepFacesTheVisitorsAndACutWalkTurnsBack) {
  Harness h("dubravka");
  h.submit(bml(R"(<locomotion id="side" target="-0.7;0;0" manner="walk"/>)"));
  float worst = 0;
  for (const Frame& f : h.run(3.0, 1.0 / 30)) worst = std::max(worst, std::abs(heading_of(f)));
  EXPECT_LE(worst, 31.0f) << "she turned into profile for a 0.7 m sidestep";

  Harness cut("dubravka");
  cut.submit(bml(R"(<locomotion id="far" target="4.0;0;0" manner="walk"/>)", "long"));
  std::vector<Frame> walking = cut.run(1.5, 1.0 / 30);
  EXPECT_GT(std::abs(heading_of(walking.back())), 60.0f) << "a long walk turns into its direction";
  ASSERT_TRUE(cut.realizer().interrupt_block("long"));
  std::vector<Frame> after = cut.run(3.0, 1.0 / 30);
  EXPECT_LT(std::abs(heading_of(after.back())), 2.0f) << "she stayed in profile where the walk was cut";
}

TEST(Posture, LeanForwardAndPostureShiftStays) {
  Harness h("dubravka");
  h.submit(bml("<posture id=\"p1\" lexeme=\"LEAN_FORWARD\"/>"));
  std::vector<Frame> frames = h.run(1.5, 0.1);
  float lean = forward_angles(frames.back().rot[index(Joint::Spine2)]).y;
  EXPECT_GT(lean, 8.0f);
  h.run(4.5, 0.1);  // the posture holds torso and legs until it ends
  h.submit(bml("<postureShift id=\"p2\" lexeme=\"WEIGHT_LEFT\"/>", "bml2"));
  frames = h.run(8.0, 0.1);
  EXPECT_GT(h.engine().pose().root_position.x, 0.005f);  // pelvis over the left foot, and it stays
}

TEST(Idle, MoodIsContinuousOverTheDiscAndBreathes) {
  Harness sad("dubravka", true), glad("dubravka", true);
  sad.engine().set_emotion({-0.8f, -0.8f});
  glad.engine().set_emotion({0.8f, 0.8f});
  std::vector<Frame> a = sad.run(6.0, 1.0 / 30), b = glad.run(6.0, 1.0 / 30);
  float sad_head = 0, glad_head = 0, breath_lo = 1e9f, breath_hi = -1e9f;
  float sad_blinks = 0, glad_blinks = 0;
  for (const Frame& f : a) sad_head += forward_angles(f.rot[index(Joint::Head)]).y, sad_blinks += f.pose.channels[au_channel(45)];
  for (const Frame& f : b) {
    glad_head += forward_angles(f.rot[index(Joint::Head)]).y;
    glad_blinks += f.pose.channels[au_channel(45)];
    float chest = forward_angles(f.rot[index(Joint::Spine2)]).y;
    breath_lo = std::min(breath_lo, chest), breath_hi = std::max(breath_hi, chest);
  }
  EXPECT_GT(sad_head / a.size(), glad_head / b.size() + 3.0f);  // the sad head hangs lower
  EXPECT_GT(breath_hi - breath_lo, 0.5f);                        // breathing moves the chest
  EXPECT_GT(glad_blinks, 0.0f);
  EXPECT_GT(sad_blinks, 0.0f);
  // Continuous: nearby emotional states give nearby rates (no regions).
  IdleController& idle = sad.engine().idle();
  float previous = -1;
  for (float x = -1; x <= 1.0001f; x += 0.05f) {
    idle.set_emotion({x, 0.3f});
    float rate = idle.breathing_rate();
    if (previous >= 0) {
      EXPECT_LT(std::abs(rate - previous), 0.5f);
    }
    previous = rate;
  }
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
