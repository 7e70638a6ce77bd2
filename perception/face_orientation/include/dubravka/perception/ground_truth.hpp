#pragma once
// Measuring face detection and head pose against images whose head yaw and pitch are known: the hook
// for ground truth rendered from the visitor characters (render/), and for the synthetic rotations the
// tests make from photos. Angles are relative to the line from the head to the camera, as perception
// reports them.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dubravka/perception/face_tracker.hpp"

namespace dubravka::perception {

struct LabelledImage {
  cv::Mat image;           // BGR
  double yaw = 0;          // degrees, positive: the visitor turns to their left (image right)
  double pitch = 0;        // degrees, positive: up
  std::string condition;   // free text: character, distance, lighting, background ...
  std::string file;
};

// Reads FOLDER/labels.csv: "file,yaw,pitch[,condition]" per line (a header line and # comments are
// skipped; files relative to the folder). Throws std::runtime_error naming the bad line.
std::vector<LabelledImage> load_labelled_folder(const std::filesystem::path& folder);

// Whether a head at this yaw and pitch looks at the agent: true within 15 degrees, false beyond 35
// degrees of yaw or 30 of pitch, nullopt in between (neither answer is wrong there).
std::optional<bool> truth_at_agent(double yaw, double pitch);

struct AngleBin {
  double from = 0, to = 0;     // truth yaw range [from, to), centred on a multiple of the width; the outer bins take what lies beyond
  int images = 0, detected = 0;
  double yaw_error = 0;        // mean absolute, degrees, over the detected faces with a pose
  double pitch_error = 0;
  int posed = 0;               // detected faces with a valid pose
  int attention_judged = 0, attention_correct = 0;
};

// What the analyzer made of one labelled image.
struct ImageResult {
  double yaw = 0, pitch = 0;    // truth
  std::string condition;
  bool found = false, posed = false;
  double found_yaw = 0, found_pitch = 0;  // the estimate, when posed
  std::optional<bool> truth_agent;         // truth_at_agent()
  bool said_agent = false;                 // the analyzer's verdict with the configured thresholds
};

struct PoseEvaluation {
  std::vector<ImageResult> results;  // one per image, in order
  std::vector<AngleBin> bins;
  int images = 0;
  double detection_within_45 = 0;   // share of the images in the bins up to +-45 whose face is found
  double mean_yaw_error = 0;        // over every detected face with a pose (all angles)
  double mean_yaw_error_within_45 = 0;
  double mean_pitch_error = 0;
  double attention_accuracy = 0;    // over the images whose truth is not ambiguous (detection misses count as "not at agent")
  std::string table() const;        // a plain-text table, one line per bin, then the totals
};

// The table of a set of results (e.g. a subset of one evaluation's).
PoseEvaluation tally(std::vector<ImageResult> results, double bin_width = 15, double range = 75);

// The largest face of each image, analysed without tracking.
PoseEvaluation evaluate_pose(FaceAnalyzer& analyzer, const std::vector<LabelledImage>& images, double bin_width = 15,
                             double range = 75);

}  // namespace dubravka::perception
