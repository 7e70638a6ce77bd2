#pragma once
// Head pose from the 68 landmarks with solvePnP against a generic head, and the correction for the
// face's bearing from the camera: a visitor at the edge of the image who looks at the kiosk turns
// their head towards it, so "looking at the kiosk" is yaw and pitch relative to the line to the
// camera, not to the camera's axis.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "dubravka/perception/face_detector.hpp"

namespace dubravka::perception {

struct CameraModel {
  double fx = 500, fy = 500, cx = 320, cy = 240;
  // A pinhole camera with square pixels and the given horizontal field of view.
  static CameraModel from_fov(cv::Size image, double horizontal_fov_deg = 60.0);
};

struct HeadPose {
  bool valid = false;
  // In the camera's frame (x right, y down, z forward), degrees. Yaw positive: the face points to
  // the image's right (the visitor turns to their left); pitch positive: up.
  double camera_yaw = 0, camera_pitch = 0, roll = 0;
  // Direction from the camera to the face: positive yaw right of the axis, positive pitch above it.
  double bearing_yaw = 0, bearing_pitch = 0;
  // The same head turn relative to the line from the face to `target` (the camera, or the agent's
  // screen when it is elsewhere): 0, 0 is looking straight at it.
  double yaw = 0, pitch = 0;
  cv::Vec3d position;   // the head in camera coordinates, centimetres (from a generic head size)
  cv::Vec3d forward;    // unit vector the face points along, camera frame
  double reprojection_error = 0;  // mean, pixels
  cv::Mat rvec, tvec;   // solvePnP's, for the next frame's initial guess
};

// `target`: where the visitor should look to count as looking at the agent, in camera coordinates
// (centimetres); the camera itself by default. `previous` (optional) seeds the solver.
HeadPose estimate_head_pose(const Landmarks& points, const CameraModel& camera, cv::Vec3d target = {0, 0, 0},
                            const HeadPose* previous = nullptr);

// The yaw and pitch of a direction (camera frame), degrees, with the conventions above.
void direction_angles(const cv::Vec3d& d, double& yaw, double& pitch);

}  // namespace dubravka::perception
