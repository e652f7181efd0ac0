#include "engine/perception/ray_fusion.h"

#include <cmath>

#include <Eigen/Dense>

#include "engine/core/options_check.h"

namespace heed {

namespace {

constexpr double kPi = 3.14159265358979323846;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // Angle between lines, so direction sign does not matter: 0..90 degrees.
  const double c = std::abs(a.dot(b)) / (a.norm() * b.norm());
  return std::acos(std::min(1.0, c)) * 180.0 / kPi;
}

double DistanceToLine(const Eigen::Vector3d& p, const Ray3d& r) {
  const Eigen::Vector3d d = r.direction.normalized();
  const Eigen::Vector3d v = p - r.origin;
  return (v - d * d.dot(v)).norm();
}

}  // namespace

bool RayFusionOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(min_angle_deg > 0 && min_angle_deg < 90)) {
    return *error = "min_angle_deg must be in (0, 90)", false;
  }
  return true;
}

RayFusionResult ClosestPointOfTwoRays(const Ray3d& a, const Ray3d& b, const RayFusionOptions& options) {
  return LeastSquaresPointOfRays({a, b}, options);
}

RayFusionResult LeastSquaresPointOfRays(const std::vector<Ray3d>& rays, const RayFusionOptions& options) {
  CheckOptionsOrThrow(options, "RayFusionOptions");
  RayFusionResult result;
  if (rays.size() < 2) {
    result.status = Status::Error("ray fusion: needs at least 2 rays, has " + std::to_string(rays.size()));
    return result;
  }
  for (const Ray3d& r : rays) {
    if (!(r.direction.norm() > 1e-12) || !r.direction.allFinite() || !r.origin.allFinite()) {
      result.status = Status::Error("ray fusion: a ray has a zero or non-finite direction");
      return result;
    }
  }
  double max_pair_angle = 0;
  result.min_angle_deg = 90;
  for (size_t i = 0; i < rays.size(); ++i) {
    for (size_t j = i + 1; j < rays.size(); ++j) {
      const double angle = AngleDeg(rays[i].direction, rays[j].direction);
      max_pair_angle = std::max(max_pair_angle, angle);
      result.min_angle_deg = std::min(result.min_angle_deg, angle);
    }
  }
  if (max_pair_angle < options.min_angle_deg) {
    result.status =
        Status::Error("ray fusion: rays are nearly parallel (largest angle between them " +
                      std::to_string(max_pair_angle) + " deg < min_angle_deg " +
                      std::to_string(options.min_angle_deg) + "), so depth along them is undetermined");
    return result;
  }
  // Normal equations: sum (I - d d^T) p = sum (I - d d^T) o.
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Ray3d& r : rays) {
    const Eigen::Vector3d d = r.direction.normalized();
    const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += projector;
    rhs += projector * r.origin;
  }
  result.point = a.ldlt().solve(rhs);
  double sum_sq = 0;
  for (const Ray3d& r : rays) sum_sq += std::pow(DistanceToLine(result.point, r), 2);
  result.rms_distance_m = std::sqrt(sum_sq / rays.size());
  result.status = Status::Ok();
  return result;
}

}  // namespace heed
