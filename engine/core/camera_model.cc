#include "engine/core/camera_model.h"

#include <stdexcept>

namespace heed {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

bool CameraIntrinsics::HasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Rigid3d CameraFromWorldLookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& look_at,
                              const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (look_at - position).normalized();
  const Eigen::Vector3d right_unnormalised = forward.cross(up);
  if (right_unnormalised.norm() < 1e-9) {
    throw std::invalid_argument("camera: up vector is parallel to the optical axis");
  }
  const Eigen::Vector3d x_axis = right_unnormalised.normalized();
  const Eigen::Vector3d y_axis = forward.cross(x_axis);  // image y points down
  Eigen::Matrix3d world_from_camera_rotation;
  world_from_camera_rotation.col(0) = x_axis;
  world_from_camera_rotation.col(1) = y_axis;
  world_from_camera_rotation.col(2) = forward;
  Rigid3d world_from_camera = Rigid3d::Identity();
  world_from_camera.linear() = world_from_camera_rotation;
  world_from_camera.translation() = position;
  return world_from_camera.inverse();
}

bool ProjectToPixel(const CameraIntrinsics& in, const Eigen::Vector3d& p, Eigen::Vector2d* pixel) {
  if (p.z() <= 1e-9) return false;
  const double x = p.x() / p.z();
  const double y = p.y() / p.z();
  const double k1 = in.distortion[0], k2 = in.distortion[1];
  const double p1 = in.distortion[2], p2 = in.distortion[3];
  const double k3 = in.distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  *pixel = Eigen::Vector2d(in.fx * xd + in.cx, in.fy * yd + in.cy);
  return true;
}

}  // namespace heed
