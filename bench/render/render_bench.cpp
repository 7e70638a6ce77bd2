// bench_render: load time of dubravka.glb; offscreen (EGL, llvmpipe) frames at 1280x720 fully animated.
// bench_render_window: the same frames in a GLFW window (run it under `xvfb-run -a -s "-screen 0 1280x720x24"`).
// Counters: fps, cpu_ms (CPU time per frame in the renderer outside GL: pose, joints, sparse morphs), and
// submit_ms (issuing GL calls, driver included).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sys/resource.h>
#include <memory>

#include "dubravka/render/context.hpp"
#include "dubravka/render/offscreen.hpp"
#include "dubravka/render/quality.hpp"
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

// CPU time of the whole process (every llvmpipe thread included), milliseconds: on a loaded machine it
// still says what a frame costs, when wall time does not.
double process_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto ms = [](const timeval& t) { return double(t.tv_sec) * 1e3 + double(t.tv_usec) / 1e3; };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

// CPU time of the calling thread, milliseconds: llvmpipe runs vertex shading, clipping, triangle setup and
// binning here (its rasteriser threads only shade fragments), so when this nears the wall time per frame the
// calling thread is what limits the frame rate.
double thread_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  auto ms = [](const timeval& t) { return double(t.tv_sec) * 1e3 + double(t.tv_usec) / 1e3; };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

void report(benchmark::State& state, double cpu_ms, double submit_ms, std::int64_t frames, double process_ms,
            double thread_ms) {
  state.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  state.counters["all_threads_cpu_ms"] = process_ms / double(std::max<std::int64_t>(frames, 1));
  state.counters["main_thread_cpu_ms"] = thread_ms / double(std::max<std::int64_t>(frames, 1));
  state.counters["cpu_ms"] = cpu_ms / double(std::max<std::int64_t>(frames, 1));
  state.counters["submit_ms"] = submit_ms / double(std::max<std::int64_t>(frames, 1));
}

#ifndef DUBRAVKA_BENCH_WINDOW
// Full-body frames of the animated character, drawn and waited for, with the renderer's counters.
void animate_offscreen(benchmark::State& state, OffscreenRenderer& off, const Model& m, int id, cv::Size size) {
  off.renderer().set_camera(frame_character(m, relaxed_pose(m), Framing::FullBody, float(size.width) / float(size.height)));
  std::vector<CharacterPose> poses;
  for (int f = 0; f < 60; ++f) poses.push_back(animated(m, f));
  int frame = 0;
  double cpu = 0, submit = 0;
  double process_start = process_cpu_ms(), thread_start = thread_cpu_ms();
  for (auto _ : state) {
    off.renderer().set_pose(id, poses[std::size_t(frame++ % 60)]);
    off.render_and_wait();
    cpu += off.renderer().last_stats().cpu_ms;
    submit += off.renderer().last_stats().submit_ms;
  }
  report(state, cpu, submit, state.iterations(), process_cpu_ms() - process_start, thread_cpu_ms() - thread_start);
  const FrameStats& last = off.renderer().last_stats();
  state.counters["triangles"] = double(last.triangles);
  state.counters["fxaa_px"] = double(last.smoothed_pixels);
  state.counters["ground_px"] = double(last.ground_pixels);
}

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
  opts.render_scale = float(state.range(3)) / 100.0f;
  OffscreenRenderer off(size, opts, state.range(4) ? Quality::Fast : Quality::Full);
  auto m = model();
  int id = off.renderer().add_character(m);
  off.renderer().set_backdrop(kiosk_backdrop());
  animate_offscreen(state, off, *m, id, size);
}
// scale: RendererOptions::render_scale in percent (50: the scene at 640x360, scaled up to 1280x720); fast: the
// Fast quality preset (quality.hpp) on top.
BENCHMARK(BM_OffscreenAnimated)->ArgNames({"w", "h", "msaa", "scale", "fast"})->Args({1280, 720, 0, 100, 0})->Args({1280, 720, 4, 100, 0})->Args({1280, 720, 0, 71, 0})->Args({1280, 720, 0, 50, 0})->Args({1280, 720, 0, 100, 1})->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

// Where a frame's time goes: the same frames with parts of the scene turned off.
// Args: msaa samples (0: FXAA, -1: no anti-aliasing), shadow map size (0 = no shadows), terrace on, backdrop
// image on, render scale in percent.
void BM_OffscreenParts(benchmark::State& state) {
  setenv("LP_NUM_THREADS", "2", 0);
  cv::Size size(1280, 720);
  RendererOptions opts;
  opts.msaa_samples = std::max(0, int(state.range(0)));
  opts.fxaa = state.range(0) == 0;
  opts.shadow_map_size = std::max(256, int(state.range(1)));
  opts.render_scale = float(state.range(4)) / 100.0f;
  OffscreenRenderer off(size, opts);
  auto m = model();
  int id = off.renderer().add_character(m);
  if (state.range(3)) off.renderer().set_backdrop(kiosk_backdrop());
  SceneOptions scene;
  scene.ground = state.range(2) != 0;
  off.renderer().set_scene(scene);
  Lighting light;
  light.shadows = state.range(1) > 0;
  off.renderer().set_lighting(light);
  animate_offscreen(state, off, *m, id, size);
}
BENCHMARK(BM_OffscreenParts)
    ->ArgNames({"msaa", "shadow", "ground", "backdrop", "scale"})
    ->Args({0, 1024, 1, 1, 100})   // the default
    ->Args({-1, 1024, 1, 1, 100})  // no anti-aliasing
    ->Args({4, 1024, 1, 1, 100})   // 4x multisampling instead of FXAA
    ->Args({0, 2048, 1, 1, 100})
    ->Args({0, 0, 1, 1, 100})      // no shadows
    ->Args({0, 0, 0, 1, 100})      // no terrace
    ->Args({0, 0, 0, 0, 100})      // procedural sky instead of the backdrop image
    ->Args({0, 1024, 1, 1, 50})    // the same at half size (a quarter of the pixels)
    ->Args({0, 512, 1, 1, 50})
    ->Args({0, 0, 1, 1, 50})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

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
  opts.render_scale = float(state.range(3)) / 100.0f;
  Renderer r(with_quality(opts, state.range(4) ? Quality::Fast : Quality::Full));
  auto m = model();
  int id = r.add_character(m);
  r.set_backdrop(kiosk_backdrop());
  r.set_camera(frame_character(*m, relaxed_pose(*m), Framing::FullBody, float(wo.width) / float(wo.height)));
  std::vector<CharacterPose> poses;
  for (int f = 0; f < 60; ++f) poses.push_back(animated(*m, f));
  int frame = 0;
  double cpu = 0, submit = 0;
  double process_start = process_cpu_ms(), thread_start = thread_cpu_ms();
  for (auto _ : state) {
    r.set_pose(id, poses[std::size_t(frame++ % 60)]);
    r.render(0, window->framebuffer_width(), window->framebuffer_height());
    window->swap_buffers();
    window->poll_events();
    cpu += r.last_stats().cpu_ms;
    submit += r.last_stats().submit_ms;
  }
  report(state, cpu, submit, state.iterations(), process_cpu_ms() - process_start, thread_cpu_ms() - thread_start);
}
BENCHMARK(BM_WindowAnimated)->ArgNames({"w", "h", "msaa", "scale", "fast"})->Args({1280, 720, 0, 100, 0})->Args({1280, 720, 4, 100, 0})->Args({1280, 720, 0, 71, 0})->Args({1280, 720, 0, 50, 0})->Args({1280, 720, 0, 100, 1})->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
