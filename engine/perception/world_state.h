#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace heed {

// A block as perception tracks it: estimated from the pixels, never from
// simulator truth.
struct TrackedBlock {
  int id = -1;
  double size_m = 0;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();  // centre
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  int seen_by = 0;     // cameras that saw one of its tags this frame: 0, 1, 2
  bool stale = false;  // not seen this frame: position is the last known
  // Not seen this frame, but seen again within StaleGapBridge's lag: the
  // position is interpolated between the sightings on either side of the
  // gap (stale is then false and seen_by 0).
  bool interpolated = false;
  bool ever_seen = false;
  // Seen by one camera: the unit direction of that camera's line through
  // the block. The position is sure across the line and unsure along it
  // (the depth of a single camera); zero otherwise.
  Eigen::Vector3d single_camera_line = Eigen::Vector3d::Zero();
  // The projected 3-D box in each camera (convex hull, pixels) and its
  // bounding rectangle; empty when the camera's pose is unknown.
  std::array<std::vector<cv::Point2f>, 2> image_hull;
  std::array<cv::Rect, 2> image_rect;
};

struct WorldState {
  int frame = 0;
  double t_s = 0;
  std::array<bool, 2> camera_pose_valid{false, false};
  // Camera c's table markers disagree with its held pose this frame (it
  // was knocked, TableRegistration::moving): its block observations are
  // left out until it is re-registered.
  std::array<bool, 2> camera_moving{false, false};
  // Camera c was re-registered at its new pose in this frame;
  // camera_moved_at_s[c] is when its move was first seen.
  std::array<bool, 2> camera_reregistered{false, false};
  std::array<double, 2> camera_moved_at_s{0, 0};
  std::vector<TrackedBlock> blocks;  // layout order
  const TrackedBlock* Find(int id) const {
    for (const auto& b : blocks) {
      if (b.id == id) return &b;
    }
    return nullptr;
  }
};

}  // namespace heed
