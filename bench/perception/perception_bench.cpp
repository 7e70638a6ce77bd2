// Perception benchmarks: each stage on 640x480 frames (decode, motion, detect, landmarks, pose), and
// two 640x480 streams processed together, one thread each, as the kiosk runs them (target: at least
// 15 frames/s each, 30 hoped for, on the 2-core machine). Stage times are thread CPU times, so they
// hold on a loaded machine; the two-stream figure is wall time.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "clip.hpp"
#include "dubravka/perception/camera.hpp"
#include "dubravka/perception/head_pose.hpp"
#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;
namespace t = dubravka::perception::test;

namespace {

std::shared_ptr<const LandmarkModel> model() {
  static auto m = std::make_shared<const LandmarkModel>();
  return m;
}

// Two visitors who walk in, stand and leave, 20 s at 30 fps, 640x480 H.264.
t::ClipSpec bench_spec(int variant) {
  t::ClipSpec spec;
  spec.fps = 30;
  spec.seconds = 20;
  spec.seed = static_cast<unsigned>(variant + 1);
  t::Walker a;
  a.face = t::face_photo();
  a.enter = 1 + variant, a.stand = 2 + variant, a.leave = 16, a.gone = 17, a.stand_x = 170, a.from_side = -1;
  t::Walker b = a;
  cv::flip(a.face, b.face, 1);
  b.colour = cv::Scalar(150, 110, 40);
  b.enter = 3, b.stand = 4, b.leave = 17, b.gone = 18.5, b.stand_x = 470, b.from_side = 1;
  a.turned = {{8, 9.5}};
  spec.walkers = {a, b};
  return spec;
}

const std::filesystem::path& clip(int variant) {
  static std::filesystem::path files[2];
  auto& f = files[variant];
  if (f.empty()) f = t::write_clip(t::temp_dir("bench") / ("stream" + std::to_string(variant) + ".mp4"), bench_spec(variant));
  return f;
}

const cv::Mat& still() {
  static cv::Mat m = t::render_clip_frame(bench_spec(0), 6.0, t::clip_background(640, 480));
  return m;
}

void BM_Decode(benchmark::State& state) {
  cv::VideoCapture cap(clip(0).string(), cv::CAP_FFMPEG);
  cv::Mat frame;
  for (auto _ : state) {
    if (!cap.read(frame)) {
      cap.set(cv::CAP_PROP_POS_FRAMES, 0);
      cap.read(frame);
    }
    benchmark::DoNotOptimize(frame.data);
  }
}
BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);

void BM_Motion(benchmark::State& state) {
  cv::VideoCapture cap(clip(0).string(), cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (frames.size() < 300 && cap.read(f)) frames.push_back(f.clone());
  MotionDetector det("front", default_areas(640, 480));
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = det.process(frames[i % frames.size()], TimePoint{} + from_seconds(static_cast<double>(i) / 30));
    benchmark::DoNotOptimize(r);
    ++i;
  }
}
BENCHMARK(BM_Motion)->Unit(benchmark::kMillisecond);

void detect(benchmark::State& state, const char* name) {
  auto det = make_detector(name);
  cv::Mat grey;
  cv::cvtColor(still(), grey, cv::COLOR_BGR2GRAY);
  std::size_t faces = 0;
  for (auto _ : state) faces = det->detect(grey, 40).size();  // full 640x480 frame, faces from 40 px
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK_CAPTURE(detect, haar_alt2, "cascade")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, lbp, "lbp")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dlib_hog, "dlib")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, dlib_hog_upsampled, "dlib-up")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(detect, profile_both_sides, "profile")->Unit(benchmark::kMillisecond);

void BM_Landmarks(benchmark::State& state) {
  cv::Mat grey;
  cv::cvtColor(still(), grey, cv::COLOR_BGR2GRAY);
  auto faces = make_detector("cascade")->detect(grey, 40);
  if (faces.empty()) {
    state.SkipWithError("no face in the still");
    return;
  }
  const auto landmarks = model();  // loaded before timing
  for (auto _ : state) benchmark::DoNotOptimize(landmarks->fit_from(grey, faces[0].box, "cascade"));
}
BENCHMARK(BM_Landmarks)->Unit(benchmark::kMicrosecond);

void BM_Pose(benchmark::State& state) {
  cv::Mat grey;
  cv::cvtColor(still(), grey, cv::COLOR_BGR2GRAY);
  auto faces = make_detector("cascade")->detect(grey, 40);
  if (faces.empty()) {
    state.SkipWithError("no face in the still");
    return;
  }
  const Landmarks lm = model()->fit_from(grey, faces[0].box, "cascade");
  const CameraModel cam = CameraModel::from_fov(grey.size(), 60);
  HeadPose previous = estimate_head_pose(lm, cam);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_head_pose(lm, cam, {0, 0, 0}, &previous));
}
BENCHMARK(BM_Pose)->Unit(benchmark::kMicrosecond);

// Two streams at once, each on its own thread: decode + the whole pipeline, as fast as they go.
void BM_TwoStreams(benchmark::State& state) {
  // 0: the kiosk's default detector; 1: the haar cascade (the default before dlib-up).
  const std::string detector = state.range(0) == 0 ? FaceConfig{}.detector : "cascade";
  state.SetLabel(detector);
  clip(0);
  clip(1);
  double frames_total = 0, seconds_total = 0;
  PipelineTimes sum[2];
  Duration decode[2]{};
  for (auto _ : state) {
    std::int64_t frames[2] = {0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    std::thread threads[2];
    for (int k = 0; k < 2; ++k) {
      threads[k] = std::thread([&, k] {
        PipelineConfig config;
        config.face.detector = detector;
        PerceptionPipeline pipeline("cam" + std::to_string(k), default_areas(640, 480), config, model());
        auto src = make_file_source("cam" + std::to_string(k), clip(k));
        std::string error;
        if (!src->open(error)) return;
        CapturedFrame f;
        for (;;) {
          const auto d0 = ThreadCpuClock::now();
          if (src->read(f).status != ReadStatus::Frame) break;
          decode[k] += ThreadCpuClock::now() - d0;
          pipeline.process(f.image, f.time);
          ++frames[k];
        }
        const PipelineTimes pt = pipeline.times();
        sum[k].motion += pt.motion, sum[k].detect += pt.detect, sum[k].landmarks += pt.landmarks;
        sum[k].pose += pt.pose, sum[k].fusion += pt.fusion, sum[k].frames += pt.frames;
        sum[k].detections += pt.detections, sum[k].fits += pt.fits;
      });
    }
    for (auto& th : threads) th.join();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    frames_total += static_cast<double>(std::min(frames[0], frames[1]));
    seconds_total += wall;
    state.SetIterationTime(wall);
  }
  auto per_frame_ms = [&](Duration PipelineTimes::*field) {
    const double n = static_cast<double>(sum[0].frames + sum[1].frames);
    return n ? to_seconds(sum[0].*field + sum[1].*field) * 1000 / n : 0;
  };
  const double n = static_cast<double>(sum[0].frames + sum[1].frames);
  state.counters["fps_per_stream"] = frames_total / seconds_total;
  state.counters["decode_ms"] = n ? to_seconds(decode[0] + decode[1]) * 1000 / n : 0;
  state.counters["motion_ms"] = per_frame_ms(&PipelineTimes::motion);
  state.counters["detect_ms"] = per_frame_ms(&PipelineTimes::detect);
  state.counters["landmarks_ms"] = per_frame_ms(&PipelineTimes::landmarks);
  state.counters["pose_ms"] = per_frame_ms(&PipelineTimes::pose);
  state.counters["fusion_ms"] = per_frame_ms(&PipelineTimes::fusion);
  state.counters["detect_runs_per_frame"] = n ? static_cast<double>(sum[0].detections + sum[1].detections) / n : 0;
}
BENCHMARK(BM_TwoStreams)->Arg(0)->Arg(1)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
