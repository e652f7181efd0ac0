#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace heed {

// Pinhole intrinsics with OpenCV's distortion model (k1, k2, p1, p2, k3):
// u = fx * x' + cx, v = fy * y' + cy after distorting the normalised
// coordinates, exactly as cv::projectPoints does.
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};

  Eigen::Matrix3d K() const;
  bool HasDistortion() const;
};

// Rigid transform. Names follow house style: `camera_from_world` maps a
// point in world coordinates to camera coordinates (OpenCV camera frame:
// x right, y down, z along the optical axis).
using Rigid3d = Eigen::Isometry3d;

// The camera pose a scenario describes: optical axis from `position` towards
// `look_at`, image x along forward x up, image y downwards.
Rigid3d CameraFromWorldLookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at,
                              const Eigen::Vector3d& up);

// Projects a point given in camera coordinates to pixels with distortion.
// Returns false when the point is behind the camera.
bool ProjectToPixel(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& point_in_camera,
                    Eigen::Vector2d* pixel);

}  // namespace heed
