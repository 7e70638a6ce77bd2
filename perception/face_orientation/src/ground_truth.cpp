#include "dubravka/perception/ground_truth.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace dubravka::perception {

std::vector<LabelledImage> load_labelled_folder(const std::filesystem::path& folder) {
  const auto file = folder / "labels.csv";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<LabelledImage> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.rfind("file,", 0) == 0) continue;
    std::vector<std::string> parts;
    std::stringstream ss(line);
    std::string part;
    while (std::getline(ss, part, ',')) parts.push_back(part);
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    if (parts.size() < 3) throw std::runtime_error(where + "expected file,yaw,pitch[,condition]");
    LabelledImage li;
    li.file = parts[0];
    try {
      li.yaw = std::stod(parts[1]);
      li.pitch = std::stod(parts[2]);
    } catch (const std::exception&) {
      throw std::runtime_error(where + "yaw and pitch must be numbers");
    }
    if (parts.size() > 3) li.condition = parts[3];
    li.image = cv::imread((folder / li.file).string(), cv::IMREAD_COLOR);
    if (li.image.empty()) throw std::runtime_error(where + "cannot read the image " + li.file);
    out.push_back(std::move(li));
  }
  return out;
}

std::optional<bool> truth_at_agent(double yaw, double pitch) {
  if (std::abs(yaw) <= 15 && std::abs(pitch) <= 15) return true;
  if (std::abs(yaw) >= 35 || std::abs(pitch) >= 30) return false;
  return std::nullopt;
}

PoseEvaluation evaluate_pose(FaceAnalyzer& analyzer, const std::vector<LabelledImage>& images, double bin_width,
                             double range) {
  std::vector<ImageResult> results;
  const FaceConfig& c = analyzer.config();
  for (const auto& li : images) {
    ImageResult r;
    r.yaw = li.yaw;
    r.pitch = li.pitch;
    r.condition = li.condition;
    const auto faces = analyzer.analyze(li.image);
    r.found = !faces.empty();
    r.posed = r.found && faces.front().pose.valid;
    if (r.posed) {
      r.found_yaw = faces.front().pose.yaw;
      r.found_pitch = faces.front().pose.pitch;
    }
    r.truth_agent = truth_at_agent(li.yaw, li.pitch);
    r.said_agent = r.posed && std::abs(r.found_yaw) <= c.agent_yaw && std::abs(r.found_pitch) <= c.agent_pitch;
    results.push_back(std::move(r));
  }
  return tally(std::move(results), bin_width, range);
}

PoseEvaluation tally(std::vector<ImageResult> results, double bin_width, double range) {
  PoseEvaluation e;
  // Bins centred on the multiples of the width (the angles a sweep renders), the outer ones open-ended:
  // a rendered head's true angle strays a few degrees from the one asked for.
  for (double centre = -range; centre <= range + 1e-9; centre += bin_width)
    e.bins.push_back({centre - bin_width / 2, centre + bin_width / 2});
  int within = 0, within_found = 0, posed = 0, posed45 = 0, judged = 0, correct = 0;
  double yaw_err = 0, yaw_err45 = 0, pitch_err = 0;
  for (const auto& r : results) {
    ++e.images;
    AngleBin* bin = nullptr;
    for (auto& b : e.bins)
      if (r.yaw >= b.from && r.yaw < b.to) bin = &b;
    if (!bin && !e.bins.empty()) bin = r.yaw < 0 ? &e.bins.front() : &e.bins.back();
    // "Within 45" by the bin: a head asked to turn 45 degrees may truly turn 47.
    const bool in45 = bin ? std::abs((bin->from + bin->to) / 2) <= 45 + 1e-9 : std::abs(r.yaw) <= 45;
    if (in45) {
      ++within;
      within_found += r.found;
    }
    if (bin) {
      ++bin->images;
      bin->detected += r.found;
    }
    if (r.posed) {
      const double ey = std::abs(r.found_yaw - r.yaw);
      const double ep = std::abs(r.found_pitch - r.pitch);
      yaw_err += ey;
      pitch_err += ep;
      ++posed;
      if (in45) {
        yaw_err45 += ey;
        ++posed45;
      }
      if (bin) {
        bin->yaw_error += ey;
        bin->pitch_error += ep;
        ++bin->posed;
      }
    }
    if (r.truth_agent) {
      ++judged;
      correct += r.said_agent == *r.truth_agent;
      if (bin) {
        ++bin->attention_judged;
        bin->attention_correct += r.said_agent == *r.truth_agent;
      }
    }
  }
  for (auto& b : e.bins) {
    if (b.posed) {
      b.yaw_error /= b.posed;
      b.pitch_error /= b.posed;
    }
  }
  e.detection_within_45 = within ? static_cast<double>(within_found) / within : 0;
  e.mean_yaw_error = posed ? yaw_err / posed : 0;
  e.mean_yaw_error_within_45 = posed45 ? yaw_err45 / posed45 : 0;
  e.mean_pitch_error = posed ? pitch_err / posed : 0;
  e.attention_accuracy = judged ? static_cast<double>(correct) / judged : 0;
  e.results = std::move(results);
  return e;
}

std::string PoseEvaluation::table() const {
  std::string out = "yaw bin  images  detected  yaw err  pitch err  attention\n";
  char line[160];
  for (const auto& b : bins) {
    if (!b.images) continue;
    std::snprintf(line, sizeof line, "%+5.0f    %6d  %7.1f%%  %7.1f  %9.1f  %s\n", (b.from + b.to) / 2, b.images,
                  100.0 * b.detected / b.images, b.yaw_error, b.pitch_error,
                  b.attention_judged ? (std::to_string(b.attention_correct) + "/" + std::to_string(b.attention_judged)).c_str() : "-");
    out += line;
  }
  std::snprintf(line, sizeof line,
                "images %d; detection within +-45: %.1f%%; mean |yaw error| %.1f (within +-45: %.1f); mean |pitch error| %.1f; "
                "attention correct %.1f%%\n",
                images, 100 * detection_within_45, mean_yaw_error, mean_yaw_error_within_45, mean_pitch_error, 100 * attention_accuracy);
  out += line;
  return out;
}

}  // namespace dubravka::perception
