#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"

namespace heed {

// A 3-D line from `origin` along `direction` (need not be unit length).
struct Ray3d {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

struct RayFusionOptions {
  // Rays whose directions are closer than this angle (degrees) are refused:
  // their closest point is ill-conditioned along the common direction.
  // Default 1 degree.
  double min_angle_deg = 1.0;
  bool Check(std::string* error) const;
};

struct RayFusionResult {
  Status status;  // refused with a reason for parallel rays or too few rays
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  // Root mean square distance of `point` to the rays (metres): how well the
  // rays agree. For two rays, half the gap between them.
  double rms_distance_m = 0;
  // Smallest angle between any two of the rays, degrees.
  double min_angle_deg = 0;
};

// The point closest to two rays in the least-squares sense: the midpoint of
// the shortest segment joining the two lines (paper, section II-B: "a point
// such that the sum of the distances between the point and two lines are
// minimum", read as the sum of squared distances, whose minimiser is this
// midpoint and is unique for non-parallel lines).
RayFusionResult ClosestPointOfTwoRays(const Ray3d& a, const Ray3d& b, const RayFusionOptions& options = {});

// The least-squares point of N >= 2 rays: minimises sum_i |(I - d_i d_i^T)
// (p - o_i)|^2, the squared distances to the lines. Refused when all rays
// are within min_angle_deg of one another.
RayFusionResult LeastSquaresPointOfRays(const std::vector<Ray3d>& rays, const RayFusionOptions& options = {});

}  // namespace heed
