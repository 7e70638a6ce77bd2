#pragma once
// Test clips made with OpenCV: visitors (a real face photo on a textured body) walk into the user
// areas, stand, turn their back, and leave at known times.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace dubravka::perception::test {

struct Walker {
  cv::Mat face;                 // BGR head image (the face photo)
  double enter = 0;             // starts walking in from outside the frame
  double stand = 0;             // reaches the standing place
  double leave = 0;             // starts walking out
  double gone = 0;              // out of the frame
  double stand_x = 0;           // centre x where they stand, pixels
  int from_side = -1;           // -1 comes from (and goes back to) the left edge, +1 the right
  std::vector<std::pair<double, double>> turned;  // intervals with the back of the head to the camera
  cv::Scalar colour{60, 90, 180};
};

struct ClipSpec {
  int width = 640, height = 480;
  double fps = 15;
  double seconds = 12;
  int head_width = 110;         // pixels
  std::vector<Walker> walkers;
  unsigned seed = 3;
  double noise = 3;             // sensor noise sigma
};

// The centre x of a walker at time t, or nullopt when out of the frame.
std::optional<double> walker_x(const Walker& w, const ClipSpec& spec, double t);
// The frame at time t.
cv::Mat render_clip_frame(const ClipSpec& spec, double t, const cv::Mat& background);
// A background: a real photo (opencv-doc) when there is one, else a drawn wall.
cv::Mat clip_background(int width, int height);
// Writes the clip as H.264 MP4; returns the path.
std::filesystem::path write_clip(const std::filesystem::path& file, const ClipSpec& spec);
// When the walker's centre crosses into [x0, x1) and out again (the ground truth of arrival and departure).
std::pair<double, double> crossing_times(const Walker& w, const ClipSpec& spec, int x0, int x1);

// The bundled face photo (a crop of skimage's astronaut image, a NASA photo in the public domain).
cv::Mat face_photo();
std::filesystem::path data_dir();
std::filesystem::path temp_dir(const std::string& name);

}  // namespace dubravka::perception::test
