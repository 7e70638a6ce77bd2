#pragma once
// Visitor rendering for perception ground truth (issue 6, item 5): any character (e.g. the VALID visitors in
// shared/assets/characters/visitors/*.glb) seen from a camera, with a known head yaw and pitch.
//
// Conventions (glTF axes, metres): y is up; a visitor with body_yaw_deg = 0 faces +z. head_yaw_deg > 0 turns
// the head towards the visitor's own left (counter-clockwise seen from above), head_pitch_deg > 0 tips it up;
// both are relative to the body and split 30/70 between the Neck and Head joints. A camera at (0, 1.6, 2.5)
// looking at (0, 1.6, 0) therefore sees a visitor at the origin face on; the visitor's head then points at
// yaw body_yaw + head_yaw about +y in world space.
#include <filesystem>
#include <memory>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace dubravka::render {

struct CameraPose {
  glm::vec3 position{0.0f, 1.6f, 2.5f};
  glm::vec3 target{0.0f, 1.6f, 0.0f};  // the point it looks at
  float fov_y_deg = 45.0f;             // vertical field of view
};

struct VisitorPlacement {
  std::filesystem::path character;     // .glb
  glm::vec3 position{0.0f};            // feet, on the floor
  float body_yaw_deg = 0.0f;           // 0: facing +z
  float head_yaw_deg = 0.0f;           // + towards the visitor's left
  float head_pitch_deg = 0.0f;         // + up
};

struct VisitorScene {
  std::vector<VisitorPlacement> visitors;
  CameraPose camera;
  cv::Size size{640, 480};
  float lighting = 1.0f;  // 0 dark .. 1 normal .. 2 bright
  cv::Mat background;     // BGR plate stretched over the frame; empty: a plain grey wall and floor
  bool floor = false;     // draw the paved floor with shadows (useful without a background plate)
};

// Ground truth for each placed visitor, in the scene's camera.
struct VisitorTruth {
  cv::Point2f head_pixel;       // the Head joint projected into the image (may lie outside it)
  cv::Point2f eyes_pixel;       // midpoint of the eyes
  float yaw_to_camera_deg = 0;  // head direction vs. the line from the head to the camera: 0 = looking at it,
                                // + = turned towards the visitor's left
  float pitch_to_camera_deg = 0;  // + = above the line to the camera
  bool in_front = false;        // the head is in front of the camera
};
std::vector<VisitorTruth> visitor_truth(const VisitorScene& scene);

// One visitor: returns a BGR image of `size`.
cv::Mat render_visitor(const std::filesystem::path& character, const CameraPose& camera, float head_yaw_deg,
                       float head_pitch_deg, cv::Size size, float lighting = 1.0f, const cv::Mat& background = {});
// Any number of visitors. Thread-safe (one shared offscreen context, models cached by path). Throws
// LoadError for a bad character file and ContextError when no OpenGL is available.
cv::Mat render_visitors(const VisitorScene& scene);

// The same with a renderer of one's own (no shared state): keeps its context and loaded models.
class VisitorRenderer {
 public:
  VisitorRenderer();
  ~VisitorRenderer();
  cv::Mat render(const VisitorScene& scene);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dubravka::render
