// Gestures on both rigs: beat stroke timing, pointing, and every lexicon gesture within joint limits and
// outside the body.
#include "motion_test_support.hpp"
#include "dubravka/realizer/bml_parser.hpp"
#include "dubravka/realizer/planner.hpp"

namespace dubravka::realizer::motion::test {
namespace {

float distance_to_ray(const glm::vec3& p, const glm::vec3& origin, const glm::vec3& through) {
  glm::vec3 d = glm::normalize(through - origin);
  float along = std::max(0.0f, glm::dot(p - origin, d));
  return glm::distance(p, origin + along * d);
}

TEST(Gesture, LexiconHasTheThesisRepertoire) {
  const GestureLexicon& lex = lexicon();
  EXPECT_GE(lex.types().size(), 52u);
  for (const char* name : {"beat", "wave", "bow", "invite", "calm_down", "warning", "thinking", "scratch_head", "cross_arms",
                           "pray", "point", "shrug", "banzai", "clap"})
    EXPECT_NE(lex.find(name), nullptr) << name;
  EXPECT_EQ(lex.find("SCRATCHHEAD"), lex.find("scratch_head"));  // RealActor's spelling
  int with_variations = 0;
  for (const GestureType& g : lex.types()) with_variations += g.variations.empty() ? 0 : 1;
  EXPECT_GT(with_variations, 20);
}

TEST(Gesture, BadLexiconsAreReported) {
  EXPECT_THROW(GestureLexicon::parse("[]", "lex.json"), RigError);
  EXPECT_THROW(GestureLexicon::parse("{\"gestures\": [{\"name\": \"x\", \"phases\": [1, 0.5, 2, 3, 4, 5]}]}", "lex.json"), RigError);
  EXPECT_THROW(GestureLexicon::parse("{\"gestures\": [{\"name\": \"x\", \"pose\": {\"shape\": \"TENTACLE\"}}]}", "lex.json"), RigError);
  EXPECT_THROW(GestureLexicon::parse("{\"gestures\": [{\"name\": \"x\"}, {\"name\": \"X\"}]}", "lex.json"), RigError);
  try {
    GestureLexicon::parse("{\"gestures\": [{\"name\": \"x\", \"stroke\": {\"amplitude\": \"big\"}}]}", "lex.json");
    ADD_FAILURE();
  } catch (const RigError& e) {
    EXPECT_NE(std::string(e.what()).find("lex.json"), std::string::npos);
  }
}

// The stroke is the moment of peak hand velocity: it must fall within one frame of the scheduled stroke.
TEST(Gesture, BeatStrokeIsThePeakHandVelocity) {
  for (const char* name : {"dubravka", "robot_expressive"}) {
    Harness h(name);
    h.submit(bml("<gesture id=\"g1\" lexeme=\"BEAT\" mode=\"RIGHT_HAND\" start=\"0.4\"/>"));
    const double dt = 1.0 / 30;
    std::vector<Frame> frames = h.run(2.0, dt);
    double ready = sync_time(frames, "g1", "ready"), stroke = sync_time(frames, "g1", "stroke"), relax = sync_time(frames, "g1", "relax");
    double best_t = 0, best_v = 0;
    for (std::size_t i = 1; i < frames.size(); ++i) {
      double mid = 0.5 * (frames[i].t + frames[i - 1].t);
      if (mid < ready || mid > relax) continue;
      double v = glm::distance(frames[i].p(Joint::RightHand), frames[i - 1].p(Joint::RightHand)) / dt;
      if (v > best_v) best_v = v, best_t = mid;
    }
    EXPECT_GT(best_v, 0.05 * h.rig_ref().measures().arm) << name;
    EXPECT_LE(std::abs(best_t - stroke), dt + 1e-9) << name << " peak at " << best_t << ", stroke at " << stroke;
  }
}

TEST(Gesture, StrokeFollowsThePlannersSyncPoint) {
  Harness h("dubravka");
  h.submit(bml("<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"1.3\"/>"));
  const double dt = 1.0 / 60;
  std::vector<Frame> frames = h.run(2.5, dt);
  double best_t = 0, best_v = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    double v = glm::distance(frames[i].p(Joint::RightHand), frames[i - 1].p(Joint::RightHand));
    double mid = 0.5 * (frames[i].t + frames[i - 1].t);
    if (mid > sync_time(frames, "g1", "ready") && mid < sync_time(frames, "g1", "relax") && v > best_v) best_v = v, best_t = mid;
  }
  EXPECT_NEAR(best_t, 1.3, dt);
}

TEST(Gesture, PointingHandEndsOnTheRayToTheTarget) {
  for (const char* name : {"dubravka", "robot_expressive"}) {
    Harness h(name);
    const Rig& r = h.rig_ref();
    float scale = r.measures().height / 1.7f;  // 5 cm on a 1.7 m character
    glm::vec3 target = glm::vec3(1.5f, 1.2f, 2.0f) * scale;
    h.targets().set("fountain", target);
    h.submit(bml("<pointing id=\"p1\" target=\"fountain\" mode=\"LEFT_HAND\" start=\"0.2\"/>"));
    std::vector<Frame> frames = h.run(2.5, 1.0 / 30);
    double stroke = sync_time(frames, "p1", "stroke"), relax = sync_time(frames, "p1", "relax");
    int checked = 0;
    for (const Frame& f : frames) {
      if (f.t < stroke || f.t > relax) continue;
      glm::vec3 shoulder = f.p(Joint::LeftUpperArm);
      EXPECT_LT(distance_to_ray(f.p(Joint::LeftHand), shoulder, target), 0.05f * scale) << name << " t=" << f.t;
      glm::vec3 finger = f.p(Joint::LeftIndex2) - f.p(Joint::LeftIndex1);
      if (std::string(name) == "dubravka") {  // the robot's mitten fingers are bent in its bind pose
        EXPECT_GT(glm::dot(glm::normalize(finger), glm::normalize(target - shoulder)), 0.8f) << name;
      }
      ++checked;
    }
    EXPECT_GT(checked, 5);
  }
}

// Every gesture and variation of the lexicon on both rigs: no joint beyond its limit, no hand in the body.
TEST(Gesture, EveryLexiconGestureStaysWithinLimitsAndOutsideTheBody) {
  for (const char* name : {"dubravka", "robot_expressive"}) {
    const Rig& r = rig(name);
    float tolerance = 0.01f * r.measures().height / 1.7f;
    int played = 0;
    for (const GestureType& g : lexicon().types()) {
      std::vector<std::string> variants = {"none"};
      for (const GestureVariation& v : g.variations) variants.push_back(v.name);
      for (const std::string& variant : variants) {
        Harness h(name);
        h.submit(bml("<gesture id=\"g\" lexeme=\"" + g.name + "\" variant=\"" + variant + "\"/>"));
        std::vector<Frame> frames = h.run(g.phases[5] + 0.2, 1.0 / 25);
        bool moved = false;
        for (const Frame& f : frames) {
          for (std::size_t j = 0; j < kJointCount; ++j) {
            Joint joint = static_cast<Joint>(j);
            EXPECT_LE(angle_degrees(f.pose.rotation[j]), joint_limit_degrees(joint) + 0.5f)
                << name << " " << g.name << "/" << variant << " t=" << f.t << " " << joint_name(joint);
          }
          std::vector<PosedCapsule> body = posed_capsules(r, f.local_pos, f.rot);
          for (Side s : {Side::Left, Side::Right}) {
            const ArmJoints& a = arm_joints(s);
            for (const PosedCapsule& c : body) {
              EXPECT_GT(capsule_distance(c, f.local_pos[index(a.hand)]), 0.5f * r.measures().hand_radius - tolerance)
                  << name << " " << g.name << "/" << variant << " t=" << f.t << " wrist";
              if (r.has(a.fingers[2][0])) {
                EXPECT_GT(capsule_distance(c, f.local_pos[index(a.fingers[2][0])]), -tolerance)
                    << name << " " << g.name << "/" << variant << " t=" << f.t << " hand";
              }
            }
          }
          if (glm::distance(f.local_pos[index(Joint::RightHand)], frames.front().local_pos[index(Joint::RightHand)]) > 0.05f * r.measures().arm ||
              glm::distance(f.local_pos[index(Joint::LeftHand)], frames.front().local_pos[index(Joint::LeftHand)]) > 0.05f * r.measures().arm)
            moved = true;
        }
        EXPECT_TRUE(moved) << name << " " << g.name << "/" << variant << " does not move the hands";
        ++played;
      }
    }
    std::size_t expected = 0;
    for (const GestureType& g : lexicon().types()) expected += 1 + g.variations.size();
    EXPECT_EQ(static_cast<std::size_t>(played), expected) << name;
    EXPECT_GE(played, 90) << name;
  }
}

TEST(Gesture, InterruptedGestureBlendsAwayWithoutAPop) {
  Harness h("dubravka");
  h.submit(bml("<gesture id=\"g1\" lexeme=\"WAVE\"/>"));
  std::vector<Frame> frames = h.run(0.8, 1.0 / 60);
  ASSERT_TRUE(h.realizer().interrupt_block("bml1"));
  std::vector<Frame> after = h.run(1.6, 1.0 / 60);
  float biggest = 0;
  glm::vec3 last = frames.back().p(Joint::RightHand);
  for (const Frame& f : after) {
    biggest = std::max(biggest, glm::distance(f.p(Joint::RightHand), last));
    last = f.p(Joint::RightHand);
  }
  EXPECT_LT(biggest, 0.05f);  // under 3 m/s at 60 Hz
  EXPECT_LT(glm::distance(after.back().p(Joint::RightHand), frames.front().p(Joint::RightHand)), 0.01f);
}

}  // namespace
}  // namespace dubravka::realizer::motion::test

namespace dubravka::realizer::motion::test {
namespace {

// The planner takes a gesture's natural durations from the lexicon the motion engine plays: a bow
// (stroke at 1.0 s, end at 2.4 s in assets/gestures) is planned so, where the built-in table would
// give an average gesture (stroke 0.6 s, end 1.5 s).
TEST(LexiconPhases, ThePlannerUsesTheLexiconsDurations) {
  const GestureLexicon lexicon = GestureLexicon::load(GestureLexicon::default_path());
  const GestureType* bow = lexicon.find("bow");
  ASSERT_NE(bow, nullptr);
  EstimatedSpeechTiming speech;
  const std::string xml = bml("<gesture id=\"g\" lexeme=\"BOW\"/><gesture id=\"u\" lexeme=\"NO_SUCH_GESTURE\"/>");
  PlannerOptions with;
  with.defaults.gesture_phases = lexicon_phases(lexicon);
  PlannedBlock a = plan_block(std::move(parse_bml(xml).blocks.at(0)), speech, with);
  PlannedBlock b = plan_block(std::move(parse_bml(xml).blocks.at(0)), speech);
  EXPECT_NEAR(a.find("g")->find("stroke")->time - a.find("g")->start(), bow->phases[2], 1e-6);
  EXPECT_NEAR(a.find("g")->end() - a.find("g")->start(), bow->phases[5], 1e-6);
  EXPECT_NEAR(b.find("g")->find("stroke")->time - b.find("g")->start(), 0.6, 1e-6);
  // An unknown lexeme keeps the built-in average in both.
  EXPECT_NEAR(a.find("u")->end() - a.find("u")->start(), b.find("u")->end() - b.find("u")->start(), 1e-6);
}

}  // namespace
}  // namespace dubravka::realizer::motion::test
