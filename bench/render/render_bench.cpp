// bench_render: load time of dubravka.glb; offscreen (EGL, llvmpipe) frames at 1280x720 fully animated.
// bench_render_window: the same frames in a GLFW window (run it under `xvfb-run -a -s "-screen 0 1280x720x24"`).
// Counters: fps, cpu_ms (CPU time per frame in the renderer outside GL: pose, joints, sparse morphs), and
// submit_ms (issuing GL calls, driver included).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "dubravka/render/context.hpp"
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/rig.hpp"
#include "dubravka/render/scene.hpp"

namespace {

using namespace dubravka;
using namespace dubravka::render;

std::filesystem::path glb() {
  const char* s = std::getenv("DUBRAVKA_SHARED");
  return (s ? std::filesystem::path(s) / "assets" : std::filesystem::path(DUBRAVKA_SHARED_ASSETS)) / "characters/dubravka/dubravka.glb";
}

std::shared_ptr<const Model> model() {
  static auto m = std::make_shared<const Model>(load_model(glb()));
  return m;
}

// Every morph target and the head, eyes, arms and spine change every frame.
CharacterPose animated(const Model& m, int frame) {
  double t = frame / 30.0;
  CharacterPose p = relaxed_pose(m, "dubravka");
  int k = 0;
  for (const auto& [name, where] : m.morph_index) {
    set_morph(p, name, float(0.5 + 0.5 * std::sin(t * 3.0 + k * 0.7)) * 0.3f);
    ++k;
  }
  turn_head(m, p, float(15 * std::sin(t)), float(5 * std::sin(t * 1.3)));
  turn_eyes(m, p, float(10 * std::sin(t * 2.1)), 0.0f);
  rotate_joint(m, p, "RightArm", axis_angle({1, 0, 0}, float(-30 - 20 * std::sin(t * 1.7))));
  rotate_joint(m, p, "RightForeArm", axis_angle({1, 0, 0}, float(-40 - 20 * std::sin(t * 2.3))));
  rotate_joint(m, p, "LeftArm", axis_angle({1, 0, 0}, float(-10 * std::sin(t * 1.1))));
  rotate_joint(m, p, "Spine1", axis_angle({0, 1, 0}, float(4 * std::sin(t * 0.7))));
  return p;
}

void report(benchmark::State& state, double cpu_ms, double submit_ms, std::int64_t frames) {
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms"] = cpu_ms / double(std::max<std::int64_t>(frames, 1));
  state.counters["submit_ms"] = submit_ms / double(std::max<std::int64_t>(frames, 1));
}

#ifndef DUBRAVKA_BENCH_WINDOW
void BM_LoadDubravka(benchmark::State& state) {
  for (auto _ : state) {
    Model m = load_model(glb());
    benchmark::DoNotOptimize(m.nodes.data());
  }
}
BENCHMARK(BM_LoadDubravka)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_OffscreenAnimated(benchmark::State& state) {
  setenv("LP_NUM_THREADS", "2", 0);
  cv::Size size(int(state.range(0)), int(state.range(1)));
  RendererOptions opts;
  opts.msaa_samples = int(state.range(2));
  OffscreenRenderer off(size, opts);
  auto m = model();
  int id = off.renderer().add_character(m);
  off.renderer().set_backdrop(kiosk_backdrop());
  off.renderer().set_camera(frame_character(*m, relaxed_pose(*m), Framing::FullBody, float(size.width) / float(size.height)));
  std::vector<CharacterPose> poses;
  for (int f = 0; f < 60; ++f) poses.push_back(animated(*m, f));
  int frame = 0;
  double cpu = 0, submit = 0;
  for (auto _ : state) {
    off.renderer().set_pose(id, poses[std::size_t(frame++ % 60)]);
    off.render_and_wait();
    cpu += off.renderer().last_stats().cpu_ms;
    submit += off.renderer().last_stats().submit_ms;
  }
  report(state, cpu, submit, state.iterations());
}
BENCHMARK(BM_OffscreenAnimated)->Args({1280, 720, 4})->Args({1280, 720, 0})->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

void BM_PoseBuildAndEvaluate(benchmark::State& state) {
  auto m = model();
  std::vector<glm::mat4> world;
  int f = 0;
  for (auto _ : state) {
    CharacterPose p = animated(*m, f++);
    world_transforms(*m, p, world);
    benchmark::DoNotOptimize(world.data());
  }
}
BENCHMARK(BM_PoseBuildAndEvaluate)->Unit(benchmark::kMicrosecond);
#else
void BM_WindowAnimated(benchmark::State& state) {
  setenv("LP_NUM_THREADS", "2", 0);
  WindowOptions wo;
  wo.width = int(state.range(0));
  wo.height = int(state.range(1));
  wo.vsync = false;
  std::unique_ptr<Window> window;
  try {
    window = std::make_unique<Window>(wo);
  } catch (const ContextError& e) {
    state.SkipWithError(e.what());
    return;
  }
  RendererOptions opts;
  opts.msaa_samples = int(state.range(2));
  Renderer r(opts);
  auto m = model();
  int id = r.add_character(m);
  r.set_backdrop(kiosk_backdrop());
  r.set_camera(frame_character(*m, relaxed_pose(*m), Framing::FullBody, float(wo.width) / float(wo.height)));
  std::vector<CharacterPose> poses;
  for (int f = 0; f < 60; ++f) poses.push_back(animated(*m, f));
  int frame = 0;
  double cpu = 0, submit = 0;
  for (auto _ : state) {
    r.set_pose(id, poses[std::size_t(frame++ % 60)]);
    r.render(0, window->framebuffer_width(), window->framebuffer_height());
    window->swap_buffers();
    window->poll_events();
    cpu += r.last_stats().cpu_ms;
    submit += r.last_stats().submit_ms;
  }
  report(state, cpu, submit, state.iterations());
}
BENCHMARK(BM_WindowAnimated)->Args({1280, 720, 4})->Args({1280, 720, 0})->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
