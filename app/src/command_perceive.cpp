// `dubravka perceive`: runs the perception pipeline (motion in the user areas, faces, head pose,
// attention, users) on a video file, a recorded session or a live camera, and prints the bus messages
// as JSON lines: {"time": seconds from the start, "type", "source", "area", "values": payload}.
#include <atomic>
#include <cmath>
#include <thread>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include "dubravka/app/commands.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/perception/camera.hpp"
#include "dubravka/perception/ground_truth.hpp"
#include "dubravka/perception/pipeline.hpp"
#include "dubravka/perception/user_areas.hpp"

namespace dubravka::app {
namespace {

using namespace dubravka::perception;

struct PerceiveArgs {
  std::string video;
  std::string session;
  std::string camera;      // a live source spec
  std::string camera_id;   // which camera of a session; the id of the others
  std::string areas;
  std::string annotate;
  std::string detector = FaceConfig{}.detector;  // the kiosk's
  std::string labelled;
  std::vector<std::string> only;
  bool no_faces = false;
  bool frames = false;
  bool changes = false;
  double fps = 0;
  double seconds = 0;      // stop after this much input (0: to the end)
  int detect_every = FaceConfig{}.detect_every;
  double retry_max = 30;
};

std::atomic<bool> interrupted{false};
extern "C" void on_signal(int) { interrupted = true; }

bool wanted(const PerceiveArgs& a, const Message& m) {
  if (m.type == AudioBlock::kType) return false;
  if (m.type == VideoFrame::kType && !a.frames) return false;
  if (!a.only.empty()) {
    bool any = false;
    for (const auto& o : a.only) any |= TopicPattern(o).matches(m.type);
    if (!any) return false;
  }
  if (a.changes) {
    if (const auto* mo = m.get<MotionArea>()) return !mo->event.empty();
    if (m.type == FaceOrientation::kType) return false;
  }
  return true;
}

std::string area_of(const Message& m) {
  if (const auto* mo = m.get<MotionArea>()) return mo->area;
  if (const auto* f = m.get<FaceOrientation>()) return f->area;
  if (const auto* u = m.get<Users>()) return u->area;
  return "";
}

int run_labelled(const PerceiveArgs& args) {
  FaceConfig config;
  config.detector = args.detector;
  FaceAnalyzer analyzer(config, std::make_shared<const LandmarkModel>());
  std::cout << evaluate_pose(analyzer, load_labelled_folder(args.labelled)).table();
  return 0;
}

int run_perceive(const PerceiveArgs& args) {
  const int inputs = !args.video.empty() + !args.session.empty() + !args.camera.empty() + !args.labelled.empty();
  if (inputs != 1) {
    std::cerr << "dubravka perceive: give exactly one of --video FILE, --session DIR, --camera SPEC, --labelled DIR\n";
    return 2;
  }
  try {
    if (!args.labelled.empty()) return run_labelled(args);
  } catch (const std::exception& e) {
    std::cerr << "dubravka perceive: " << e.what() << "\n";
    return 2;
  }

  // The source, its clock, and the user areas it comes with.
  const bool live = !args.camera.empty();
  TimePoint start = *parse_iso8601("2026-12-13T10:00:00Z");
  std::optional<Session> session;
  std::vector<UserArea> session_areas;
  std::string camera_id = args.camera_id.empty() ? "front" : args.camera_id;
  if (!args.session.empty()) {
    try {
      SessionLoadOptions load;
      load.decode_all_frames = false;
      session = load_session(args.session, load);
    } catch (const InputError& e) {
      std::cerr << "dubravka perceive: cannot use the session:\n";
      for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
      return 2;
    }
    if (session->cameras.empty()) {
      std::cerr << "dubravka perceive: session " << session->name << " has no camera\n";
      return 2;
    }
    const CameraSpec* cam = &session->cameras.front();
    if (!args.camera_id.empty()) {
      cam = nullptr;
      for (const auto& c : session->cameras)
        if (c.id == args.camera_id) cam = &c;
      if (!cam) {
        std::cerr << "dubravka perceive: session " << session->name << " has no camera '" << args.camera_id << "'\n";
        return 2;
      }
    }
    camera_id = cam->id;
    session_areas = cam->areas;
    start = session->start;
  }
  SystemClock system_clock;
  VirtualClock virtual_clock(start);
  Clock& clock = live ? static_cast<Clock&>(system_clock) : virtual_clock;
  if (live) start = system_clock.now();

  std::unique_ptr<FrameSource> source;
  try {
    if (session) {
      source = make_session_source(*session, camera_id, virtual_clock);
    } else if (live) {
      source = make_source(args.camera, camera_id, clock);
    } else {
      FileOptions fo;
      fo.start = start;
      fo.fps = args.fps;
      source = make_file_source(camera_id, args.video, fo);
    }
  } catch (const std::exception& e) {
    std::cerr << "dubravka perceive: " << e.what() << "\n";
    return 2;
  }

  PipelineConfig config;
  config.faces = !args.no_faces;
  config.face.detector = args.detector;
  config.face.detect_every = args.detect_every;
  std::shared_ptr<const LandmarkModel> landmarks;
  try {
    if (config.faces) {
      landmarks = std::make_shared<const LandmarkModel>();
      make_detector(args.detector);  // fail now, not on the first frame
    }
  } catch (const std::exception& e) {
    std::cerr << "dubravka perceive: " << e.what() << "\n";
    return 2;
  }

  LocalBus bus;
  std::unique_ptr<PerceptionPipeline> pipeline;
  std::unique_ptr<cv::VideoWriter> writer;
  std::string setup_error;
  std::int64_t frames = 0, users_events = 0;
  TimePoint last_origin = start;
  CameraRunner* running = nullptr;

  // Printing: every message but frames and audio, in publishing order.
  SubscribeOptions print_options;
  print_options.name = "perceive printer";
  print_options.delivery = Delivery::Inline;
  auto printer = bus.subscribe(
      "*",
      [&](const Message& m) {
        if (m.type == Users::kType) ++users_events;
        if (!wanted(args, m)) return;
        nlohmann::ordered_json j;
        j["time"] = std::round(to_seconds(m.origin - start) * 1000.0) / 1000.0;
        j["type"] = m.type;
        j["source"] = m.source;
        j["area"] = area_of(m);
        j["values"] = m.payload_json();
        std::cout << j.dump() << "\n";
      },
      print_options);

  SubscribeOptions frame_options;
  frame_options.name = "perceive pipeline";
  frame_options.delivery = live ? Delivery::Queued : Delivery::Inline;
  frame_options.capacity = 2;
  frame_options.overflow = Overflow::DropOldest;
  auto frames_sub = bus.subscribe(
      std::string(VideoFrame::kType),
      [&](const Message& m) {
        const auto* f = m.get<VideoFrame>();
        if (!f || f->image.empty() || !setup_error.empty()) return;
        if (!pipeline) {
          std::vector<UserArea> areas = session_areas;
          try {
            if (!args.areas.empty() || areas.empty()) areas = parse_areas(args.areas, f->image.cols, f->image.rows);
          } catch (const std::exception& e) {
            setup_error = std::string("--areas: ") + e.what();
            return;
          }
          pipeline = std::make_unique<PerceptionPipeline>(camera_id, areas, config, landmarks);
          if (!args.annotate.empty()) {
            const double fps = args.fps > 0 ? args.fps : (session ? session->cameras.front().fps : 0);
            writer = std::make_unique<cv::VideoWriter>(args.annotate, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                                                       fps > 0 ? fps : 15.0, f->image.size());
            if (!writer->isOpened()) {
              setup_error = "cannot write " + args.annotate;
              return;
            }
          }
        }
        ++frames;
        last_origin = m.origin;
        if (!live && args.seconds > 0 && m.origin - start >= from_seconds(args.seconds) && running) running->stop();
        const PipelineOutput out = pipeline->process(f->image, m.origin);
        pipeline->publish(out, m.origin, bus, clock);
        if (writer) {
          cv::Mat shown = f->image.clone();
          pipeline->annotate(shown);
          writer->write(shown);
        }
      },
      frame_options);

  CameraRunnerOptions ro;
  ro.retry_max = from_seconds(args.retry_max);
  if (!live && !session) ro.follow = &virtual_clock;
  CameraRunner runner(std::move(source), bus, clock, ro);
  running = &runner;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::atomic<bool> done{false};
  std::thread watcher;
  if (live) {
    watcher = std::thread([&] {
      const TimePoint until = args.seconds > 0 ? start + from_seconds(args.seconds) : TimePoint::max();
      while (!done && !interrupted && system_clock.now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      runner.stop();
      system_clock.interrupt();
    });
    runner.run();
  } else {
    runner.run();  // files and sessions: to the end, or --seconds of input (see the frame handler)
  }
  done = true;
  if (watcher.joinable()) watcher.join();
  bus.shutdown();
  if (writer) writer->release();
  std::cout.flush();

  const CameraRunnerStats st = runner.stats();
  if (!setup_error.empty()) {
    std::cerr << "dubravka perceive: " << setup_error << "\n";
    return 2;
  }
  if (st.frames == 0) {
    std::cerr << "dubravka perceive: no frames from " << runner.source().describe() << "\n";
    return 2;
  }
  std::cerr << "perceive: " << frames << " frames (" << st.black_frames << " black) over "
            << to_seconds(last_origin - start) << " s, " << users_events << " users changes";
  if (pipeline) {
    const Users u = pipeline->users();
    std::cerr << ", " << u.count << " user(s) at the end";
  }
  if (!args.annotate.empty()) std::cerr << ", annotated video " << args.annotate;
  std::cerr << "\n";
  if (st.failures > 0 && !live) {
    std::cerr << "dubravka perceive: the input ended early (see above)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_perceive_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<PerceiveArgs>();
  CLI::App* cmd = root.add_subcommand("perceive", "Detect visitors, faces and attention in a video and print bus messages as JSON lines");
  cmd->add_option("--video", args->video, "A video file (any container OpenCV's FFMPEG backend reads)");
  cmd->add_option("--session", args->session, "A recorded session folder (its camera and user areas)");
  cmd->add_option("--camera", args->camera,
                  "A live camera: v4l2:/dev/video0, libcamera[:ID], device:0 or device:URL (retried while absent)");
  cmd->add_option("--camera-id", args->camera_id, "Which camera of the session; the camera id in messages (default front)");
  cmd->add_option("--areas", args->areas,
                  "User areas: 'halves' (default), 'left=0,0,320,480;right=320,0,320,480', percentages "
                  "'left=0%,0%,50%,100%;...', or JSON {\"left\": [x,y,w,h], ...}; a session's own areas otherwise");
  cmd->add_option("--annotate", args->annotate, "Write the video with areas, faces, landmarks, head directions and attention");
  cmd->add_option("--detector", args->detector, "Face detector: dlib-up, dlib-up+profile, cascade, haar-default, lbp, dlib, profile (NAME@T moves a dlib threshold by T), or a cascade file")
      ->capture_default_str();
  cmd->add_option("--detect-every", args->detect_every, "Run the face detector on every n-th frame while faces are tracked")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--only", args->only, "Print only these message types (patterns such as input.users or input.*)");
  cmd->add_flag("--changes", args->changes, "Leave out per-frame motion without an event and the per-frame faces");
  cmd->add_flag("--frames", args->frames, "Print input.camera.frame messages too");
  cmd->add_flag("--no-faces", args->no_faces, "Motion and users only (no face detection)");
  cmd->add_option("--fps", args->fps, "Frame rate of --video when its container does not say (or to override it)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seconds", args->seconds, "Stop after this much input (live: wall time)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--retry-max", args->retry_max, "Longest wait between attempts to reopen a live camera, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--labelled", args->labelled,
                  "Measure detection and head pose on a folder of images with labels.csv (file,yaw,pitch[,condition])");
  cmd->callback([args, &exit_code] { exit_code = run_perceive(*args); });
}

}  // namespace dubravka::app
