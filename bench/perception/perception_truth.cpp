// Head pose against rendered ground truth (issue 7): the visitor characters rendered at known head yaw
// (-75..+75) and pitch (-30..+30) over several backgrounds, distances, lighting levels and bearings,
// analysed by each face detector with dlib's landmarks and the bearing-corrected solvePnP pose.
//   perception_truth [--detectors dlib-up@-0.6,dlib-up,cascade] [--per-angle N] [--yaw-step D] [--min-face PX]
//                    [--out DIR] [--seed S] [--misses]
// --per-angle: conditions sampled (fixed seed) for each character, yaw and pitch; --out also writes the
// frames and DIR/labels.csv, which `dubravka perceive --labelled DIR` reads.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "dubravka/core/paths.hpp"
#include "dubravka/perception/face_tracker.hpp"
#include "dubravka/perception/ground_truth.hpp"
#include "dubravka/render/visitor.hpp"
#include "rendered_faces.hpp"

using namespace dubravka;
using namespace dubravka::perception;
namespace fs = std::filesystem;
using steady = std::chrono::steady_clock;

namespace {

struct Options {
  std::vector<std::string> detectors{FaceConfig{}.detector, "dlib-up", "cascade"};
  int per_angle = 2;
  double yaw_step = 15;
  int min_face = 24;  // a face 2.5 m away is about 27 px (dlib box) in 640x480
  fs::path out;
  unsigned seed = 7;
  bool misses = false;  // list the frames within +-45 degrees whose face was not found
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, sep))
    if (!part.empty()) out.push_back(part);
  return out;
}

// The value of `key` in a condition string "k=v;k=v".
std::string condition_part(const std::string& condition, const std::string& key) {
  for (const auto& kv : split(condition, ';'))
    if (kv.rfind(key + "=", 0) == 0) return kv.substr(key.size() + 1);
  return "";
}

// "At the agent" as the kiosk decides it (the thresholds themselves as truth, nothing left unjudged).
double strict_attention(const std::vector<ImageResult>& results, const FaceConfig& c) {
  int correct = 0;
  for (const auto& r : results) {
    const bool truth = std::abs(r.yaw) <= c.agent_yaw && std::abs(r.pitch) <= c.agent_pitch;
    correct += truth == r.said_agent;
  }
  return results.empty() ? 0 : 100.0 * correct / static_cast<double>(results.size());
}

void summary_by(const std::string& key, const std::vector<ImageResult>& results) {
  std::map<std::string, std::vector<ImageResult>> groups;
  for (const auto& r : results) groups[condition_part(r.condition, key)].push_back(r);
  for (const auto& [value, group] : groups) {
    const PoseEvaluation e = tally(group);
    std::printf("  %-8s %-16s %4d images  detect(+-45) %5.1f%%  |yaw err| %4.1f (+-45: %4.1f)  |pitch err| %4.1f  attention %5.1f%%\n",
                key.c_str(), value.c_str(), e.images, 100 * e.detection_within_45, e.mean_yaw_error, e.mean_yaw_error_within_45,
                e.mean_pitch_error, 100 * e.attention_accuracy);
  }
}

int run(const Options& o) {
  const auto characters = test::visitor_characters();
  if (characters.empty()) {
    std::cerr << "perception_truth: no visitor characters under " << (shared_assets_dir() / "characters/visitors") << "\n";
    return 2;
  }
  const std::vector<std::string> backgrounds{"plain", "dubrovnik", "photo"};
  std::map<std::string, cv::Mat> plates;
  for (const auto& b : backgrounds) plates[b] = test::background_plate(b);
  const std::vector<double> distances{1.0, 1.8, 2.5}, lights{0.6, 1.0, 1.5}, bearings{-20, 0, 20};
  const std::vector<double> pitches{-30, -15, 0, 15, 30};

  auto landmarks = std::make_shared<const LandmarkModel>();
  std::vector<std::unique_ptr<FaceAnalyzer>> analyzers;
  for (const auto& d : o.detectors) {
    FaceConfig c;
    c.detector = d;
    c.min_face = o.min_face;
    analyzers.push_back(std::make_unique<FaceAnalyzer>(c, landmarks));
  }
  std::vector<std::vector<ImageResult>> results(analyzers.size());
  std::vector<double> seconds(analyzers.size(), 0);

  if (!o.out.empty()) fs::create_directories(o.out);
  std::FILE* labels = o.out.empty() ? nullptr : std::fopen((o.out / "labels.csv").string().c_str(), "w");
  if (!o.out.empty() && !labels) {
    std::cerr << "perception_truth: cannot write " << (o.out / "labels.csv") << "\n";
    return 2;
  }
  if (labels) std::fprintf(labels, "file,yaw,pitch,condition\n");

  render::VisitorRenderer renderer;
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick3(0, 2);
  double render_s = 0;
  int n = 0, skipped = 0;
  for (const auto& ch : characters)
    for (double yaw = -75; yaw <= 75.0 + 1e-9; yaw += o.yaw_step)
      for (double pitch : pitches)
        for (int k = 0; k < o.per_angle; ++k) {
          test::RenderCondition c;
          c.character = ch;
          c.background = backgrounds[pick3(rng)];
          c.distance = distances[pick3(rng)];
          c.lighting = lights[pick3(rng)];
          c.bearing = bearings[pick3(rng)];
          const auto t0 = steady::now();
          bool in_view = false;
          LabelledImage li = test::render_labelled_face(renderer, c, plates[c.background], yaw, pitch, &in_view);
          render_s += std::chrono::duration<double>(steady::now() - t0).count();
          if (!in_view) {
            ++skipped;
            continue;
          }
          if (labels) {
            char name[32];
            std::snprintf(name, sizeof name, "%05d.jpg", n);
            li.file = name;
            cv::imwrite((o.out / name).string(), li.image, {cv::IMWRITE_JPEG_QUALITY, 90});
            std::fprintf(labels, "%s,%.2f,%.2f,%s\n", name, li.yaw, li.pitch, li.condition.c_str());
          }
          for (std::size_t a = 0; a < analyzers.size(); ++a) {
            const auto t1 = steady::now();
            auto e = evaluate_pose(*analyzers[a], {li});
            seconds[a] += std::chrono::duration<double>(steady::now() - t1).count();
            results[a].push_back(e.results.front());
          }
          if (++n % 50 == 0) std::fprintf(stderr, "%d images\n", n);
        }
  if (labels) std::fclose(labels);

  std::printf("%d rendered frames 640x480 (%d with the eyes out of view skipped), %.0f ms each to render\n", n, skipped,
              1000 * render_s / std::max(1, n + skipped));
  for (std::size_t a = 0; a < analyzers.size(); ++a) {
    const PoseEvaluation e = tally(results[a]);
    std::printf("\n== detector %s (min face %d px; %.0f ms per frame, wall)\n", o.detectors[a].c_str(), o.min_face,
                1000 * seconds[a] / std::max(1, n));
    std::cout << e.table();
    std::printf("attention with the kiosk's own thresholds as truth (|yaw| <= %.0f, |pitch| <= %.0f), every image: %.1f%%\n",
                analyzers[a]->config().agent_yaw, analyzers[a]->config().agent_pitch,
                strict_attention(results[a], analyzers[a]->config()));
    // By the pitch asked for (the truth rounded to the 15-degree steps rendered).
    std::vector<ImageResult> by_pitch = results[a];
    for (auto& r : by_pitch) r.condition = "pitch=" + std::to_string(static_cast<int>(std::lround(r.pitch / 15) * 15));
    summary_by("pitch", by_pitch);
    for (const char* key : {"d", "bearing", "light", "bg", "char"}) summary_by(key, results[a]);
    if (o.misses)
      for (const auto& r : results[a])
        if (!r.found && std::abs(r.yaw) <= 52.5) std::printf("  missed yaw %+5.1f pitch %+5.1f %s\n", r.yaw, r.pitch, r.condition.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    try {
      if (a == "--detectors" && has) o.detectors = split(argv[++i], ',');
      else if (a == "--per-angle" && has) o.per_angle = std::stoi(argv[++i]);
      else if (a == "--yaw-step" && has) o.yaw_step = std::stod(argv[++i]);
      else if (a == "--min-face" && has) o.min_face = std::stoi(argv[++i]);
      else if (a == "--out" && has) o.out = argv[++i];
      else if (a == "--seed" && has) o.seed = static_cast<unsigned>(std::stoul(argv[++i]));
      else if (a == "--misses") o.misses = true;
      else {
        std::cerr << "usage: perception_truth [--detectors D,D] [--per-angle N] [--yaw-step DEG] [--min-face PX] [--out DIR] [--seed S] [--misses]\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "perception_truth: " << a << " needs a number\n";
      return 2;
    }
  }
  if (o.per_angle < 1 || o.yaw_step <= 0 || o.detectors.empty()) {
    std::cerr << "perception_truth: --per-angle >= 1, --yaw-step > 0, at least one detector\n";
    return 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "perception_truth: " << e.what() << "\n";
    return 1;
  }
}
