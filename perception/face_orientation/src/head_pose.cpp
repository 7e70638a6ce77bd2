#include "dubravka/perception/head_pose.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/calib3d.hpp>

namespace dubravka::perception {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// A generic head (an anthropometric model; units are about centimetres) at 14 of dlib's 68 points,
// in a right-handed frame that matches the camera's when the face looks straight into it: x to the
// image's right (the visitor's left), y down, z away from the camera.
const std::vector<cv::Point3d>& model_points() {
  static const std::vector<cv::Point3d> points = {
      {-6.825897, -6.760612, -4.402142},  // 17 brow, outer end (image left)
      {-1.330353, -7.122144, -6.903745},  // 21 brow, inner end
      {1.330353, -7.122144, -6.903745},   // 22 brow, inner end (image right)
      {6.825897, -6.760612, -4.402142},   // 26 brow, outer end
      {-5.311432, -5.485328, -3.987654},  // 36 eye, outer corner
      {-1.789930, -5.393625, -4.413414},  // 39 eye, inner corner
      {1.789930, -5.393625, -4.413414},   // 42 eye, inner corner
      {5.311432, -5.485328, -3.987654},   // 45 eye, outer corner
      {-2.005628, -1.409845, -6.165652},  // 31 nostril
      {2.005628, -1.409845, -6.165652},   // 35 nostril
      {-2.774015, 2.080775, -5.048531},   // 48 mouth corner
      {2.774015, 2.080775, -5.048531},    // 54 mouth corner
      {0.000000, 3.116408, -6.097667},    // 57 lower lip
      {0.000000, 7.415691, -4.070434},    // 8 chin
  };
  return points;
}
constexpr int kModelIndex[14] = {17, 21, 22, 26, 36, 39, 42, 45, 31, 35, 48, 54, 57, 8};

double wrap(double deg) {
  while (deg > 180) deg -= 360;
  while (deg < -180) deg += 360;
  return deg;
}

}  // namespace

CameraModel CameraModel::from_fov(cv::Size image, double fov) {
  CameraModel c;
  c.fx = c.fy = image.width / 2.0 / std::tan(fov / 2.0 / kDeg);
  c.cx = image.width / 2.0;
  c.cy = image.height / 2.0;
  return c;
}

void direction_angles(const cv::Vec3d& d, double& yaw, double& pitch) {
  yaw = std::atan2(d[0], -d[2]) * kDeg;
  pitch = std::atan2(-d[1], std::hypot(d[0], d[2])) * kDeg;
}

HeadPose estimate_head_pose(const Landmarks& points, const CameraModel& camera, cv::Vec3d target, const HeadPose* previous) {
  HeadPose pose;
  std::vector<cv::Point2d> image;
  image.reserve(14);
  for (int i : kModelIndex) image.emplace_back(points[static_cast<std::size_t>(i)].x, points[static_cast<std::size_t>(i)].y);
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  bool ok = false;
  if (previous && previous->valid && !previous->rvec.empty()) {
    rvec = previous->rvec.clone();
    tvec = previous->tvec.clone();
    ok = cv::solvePnP(model_points(), image, k, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  }
  if (!ok || tvec.at<double>(2) <= 0) {
    // Start from a frontal head at the distance the face's size suggests.
    const double eye_span = std::hypot(points[45].x - points[36].x, points[45].y - points[36].y);
    const double z = eye_span > 1 ? camera.fx * 10.62 / eye_span : 60.0;
    const cv::Point2f c = (points[36] + points[45]) * 0.5f;
    rvec = (cv::Mat_<double>(3, 1) << 0, 0, 0);
    tvec = (cv::Mat_<double>(3, 1) << (c.x - camera.cx) * z / camera.fx, (c.y - camera.cy) * z / camera.fy + 0, z);
    ok = cv::solvePnP(model_points(), image, k, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  }
  if (!ok) return pose;
  const cv::Vec3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  if (!(t[2] > 0) || !std::isfinite(t[0] + t[1] + t[2])) return pose;
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  const cv::Vec3d forward = r * cv::Vec3d(0, 0, -1);
  const cv::Vec3d right = r * cv::Vec3d(1, 0, 0);
  if (forward[2] > 0.2) return pose;  // the face would point away from the camera: a bad fit

  std::vector<cv::Point2d> projected;
  cv::projectPoints(model_points(), rvec, tvec, k, cv::noArray(), projected);
  double err = 0;
  for (std::size_t i = 0; i < projected.size(); ++i) err += std::hypot(projected[i].x - image[i].x, projected[i].y - image[i].y);

  pose.valid = true;
  pose.position = t;
  pose.forward = forward;
  pose.reprojection_error = err / static_cast<double>(projected.size());
  direction_angles(forward, pose.camera_yaw, pose.camera_pitch);
  pose.roll = std::atan2(right[1], right[0]) * 180.0 / std::numbers::pi;
  pose.bearing_yaw = std::atan2(t[0], t[2]) * kDeg;
  pose.bearing_pitch = std::atan2(-t[1], std::hypot(t[0], t[2])) * kDeg;
  double target_yaw = 0, target_pitch = 0;
  direction_angles(target - t, target_yaw, target_pitch);
  // direction_angles measures from "towards the camera" (-z): the line to the target is the reference.
  pose.yaw = wrap(pose.camera_yaw - target_yaw);
  pose.pitch = wrap(pose.camera_pitch - target_pitch);
  pose.rvec = rvec;
  pose.tvec = tvec;
  return pose;
}

}  // namespace dubravka::perception
