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
  PoseEvaluation e;
  for (double from = -range; from < range - 1e-9; from += bin_width) e.bins.push_back({from, from + bin_width});
  int within = 0, within_found = 0, posed = 0, posed45 = 0, judged = 0, correct = 0;
  double yaw_err = 0, yaw_err45 = 0, pitch_err = 0;
  for (const auto& li : images) {
    ++e.images;
    const auto faces = analyzer.analyze(li.image);
    const bool found = !faces.empty();
    const bool has_pose = found && faces.front().pose.valid;
    AngleBin* bin = nullptr;
    for (auto& b : e.bins)
      if (li.yaw >= b.from && (li.yaw < b.to || (b.to >= range && li.yaw <= b.to))) bin = &b;
    if (std::abs(li.yaw) <= 45) {
      ++within;
      within_found += found;
    }
    if (bin) {
      ++bin->images;
      bin->detected += found;
    }
    if (has_pose) {
      const double ey = std::abs(faces.front().pose.yaw - li.yaw);
      const double ep = std::abs(faces.front().pose.pitch - li.pitch);
      yaw_err += ey;
      pitch_err += ep;
      ++posed;
      if (std::abs(li.yaw) <= 45) {
        yaw_err45 += ey;
        ++posed45;
      }
      if (bin) {
        bin->yaw_error += ey;
        bin->pitch_error += ep;
        ++bin->posed;
      }
    }
    if (auto truth = truth_at_agent(li.yaw, li.pitch)) {
      const FaceConfig& c = analyzer.config();
      const bool said = has_pose && std::abs(faces.front().pose.yaw) <= c.agent_yaw && std::abs(faces.front().pose.pitch) <= c.agent_pitch;
      ++judged;
      correct += said == *truth;
      if (bin) {
        ++bin->attention_judged;
        bin->attention_correct += said == *truth;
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
  return e;
}

std::string PoseEvaluation::table() const {
  std::string out = "yaw bin      images  detected  yaw err  pitch err  attention\n";
  char line[160];
  for (const auto& b : bins) {
    if (!b.images) continue;
    std::snprintf(line, sizeof line, "[%+4.0f,%+4.0f)  %6d  %7.1f%%  %7.1f  %9.1f  %s\n", b.from, b.to, b.images,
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
