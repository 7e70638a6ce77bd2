// Pose evaluation cost: MotionEngine::update plus the mapping onto the rig (node rotations, morph
// weights), for one character with gaze, head, face (two AUs and an expression), a two-handed gesture
// with IK and idle behaviour all active.
#include <benchmark/benchmark.h>

#include "dubravka/realizer/motion/engine.hpp"

namespace {

using namespace dubravka;
using namespace dubravka::realizer;
using namespace dubravka::realizer::motion;

ActiveBehaviour behaviour(const std::string& id, BehaviourType type, std::map<std::string, std::string> attributes,
                          std::vector<std::pair<std::string, double>> syncs) {
  ActiveBehaviour a;
  a.block = "bench";
  a.id = id;
  a.type = type;
  a.attributes = std::move(attributes);
  for (auto& [name, t] : syncs) a.syncs.push_back({name, t, true});
  return a;
}

// Everything at once, lasting 1000 s so the benchmark never runs out of behaviour.
std::vector<ActiveBehaviour> busy_character() {
  std::vector<std::pair<std::string, double>> nod = {{"start", 0}, {"ready", 0.1}, {"strokeStart", 0.2}, {"stroke", 0.3}};
  for (int k = 1; k <= 20; ++k) nod.push_back({"stroke:" + std::to_string(k), 0.3 + 0.5 * (k - 1)});
  nod.insert(nod.end(), {{"strokeEnd", 10.0}, {"relax", 999.0}, {"end", 1000.0}});
  return {
      behaviour("gaze", BehaviourType::Gaze, {{"target", "user.left"}}, {{"start", 0}, {"ready", 0.2}, {"relax", 999}, {"end", 1000}}),
      behaviour("nod", BehaviourType::Head, {{"lexeme", "NOD"}, {"amount", "0.5"}}, nod),
      behaviour("au12", BehaviourType::FaceFacs, {{"au", "12"}, {"amount", "0.6"}}, {{"start", 0}, {"attackPeak", 0.4}, {"relax", 999}, {"end", 1000}}),
      behaviour("joy", BehaviourType::FaceLexeme, {{"lexeme", "JOY"}, {"amount", "0.5"}}, {{"start", 0}, {"attackPeak", 0.4}, {"relax", 999}, {"end", 1000}}),
      behaviour("wave", BehaviourType::Gesture, {{"lexeme", "CALM_DOWN"}, {"mode", "BOTH_HANDS"}},
                {{"start", 0}, {"ready", 0.4}, {"strokeStart", 0.5}, {"stroke", 1.0}, {"strokeEnd", 998}, {"relax", 999}, {"end", 1000}}),
  };
}

struct Character {
  Rig rig;
  GestureLexicon lexicon;
  GazeTargets targets;
  std::unique_ptr<MotionEngine> engine;
  CharacterPose out;
  double t = 0;
  explicit Character(const std::string& name)
      : rig(Rig::load(Rig::profile_path(name))), lexicon(GestureLexicon::load(GestureLexicon::default_path())) {
    add_default_targets(targets);
    engine = std::make_unique<MotionEngine>(rig, lexicon, targets);
  }
  void frame(const std::vector<ActiveBehaviour>& active) {
    t += 1.0 / 60;
    engine->update(t, active);
    engine->to_character_pose(out);
  }
};

void BM_PoseEvaluation(benchmark::State& state, const char* rig) {
  Character c(rig);
  std::vector<ActiveBehaviour> active = busy_character();
  for (int i = 0; i < 60; ++i) c.frame(active);  // past the transitions
  for (auto _ : state) {
    c.frame(active);
    benchmark::DoNotOptimize(c.out);
  }
  state.counters["characters_per_16.7ms"] =
      benchmark::Counter(0.0167 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PoseEvaluation, dubravka, "dubravka")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PoseEvaluation, robot_expressive, "robot_expressive")->Unit(benchmark::kMicrosecond);

// 200 characters, one frame each: the whole frame must fit in 16.7 ms.
void BM_TwoHundredCharacters(benchmark::State& state) {
  std::vector<std::unique_ptr<Character>> crowd;
  for (int i = 0; i < 200; ++i) crowd.push_back(std::make_unique<Character>(i % 2 ? "robot_expressive" : "dubravka"));
  std::vector<ActiveBehaviour> active = busy_character();
  for (auto& c : crowd)
    for (int i = 0; i < 30; ++i) c->frame(active);
  for (auto _ : state)
    for (auto& c : crowd) c->frame(active);
}
BENCHMARK(BM_TwoHundredCharacters)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
