#pragma once
// Ground truth for head pose: the visitor characters (shared/assets/characters/visitors/*.glb) rendered
// at a known head yaw and pitch, over a background, at a distance, lighting level and bearing from the
// camera. Shared by the pose test and bench/perception/perception_truth; perception itself never links
// the renderer.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "dubravka/perception/ground_truth.hpp"

namespace dubravka::render {
class VisitorRenderer;
}

namespace dubravka::perception::test {

struct RenderCondition {
  std::filesystem::path character;  // .glb
  std::string background = "plain";  // plain, dubrovnik, photo
  double distance = 1.0;             // metres from the camera, along its axis
  double lighting = 1.0;             // the renderer's level: 0 dark .. 1 normal .. 2 bright
  double bearing = 0;                // degrees, + to the image's right
  cv::Size size{640, 480};
  double horizontal_fov = 60;        // as perception's default camera model assumes
};

// The three visitor characters, sorted; empty when the shared assets are absent.
std::vector<std::filesystem::path> visitor_characters();
// A background plate by name: "plain" (empty: the renderer's grey room), "dubrovnik" (the project's
// backdrop), "photo" (opencv-doc's building.jpg). Throws naming the file when it cannot be read.
cv::Mat background_plate(const std::string& name);

// One frame: the visitor's body faces the camera, the head turned by (yaw, pitch) relative to the body.
// The label is the renderer's truth relative to the line from the eyes to the camera; the condition
// reads "char=..;bg=..;d=..;light=..;bearing=..". `in_view` is false when the eyes fall outside the frame.
LabelledImage render_labelled_face(render::VisitorRenderer& renderer, const RenderCondition& condition, const cv::Mat& plate,
                                   double head_yaw, double head_pitch, bool* in_view = nullptr);

}  // namespace dubravka::perception::test
