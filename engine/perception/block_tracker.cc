#include "engine/perception/block_tracker.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "engine/core/options_check.h"

namespace heed {

bool BlockTrackerOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(velocity_smoothing > 0 && velocity_smoothing <= 1)) {
    return *error = "velocity_smoothing must be in (0, 1]", false;
  }
  if (!(max_speed_mps > 0)) return *error = "max_speed_mps must be positive", false;
  if (!(gate_margin_m >= 0)) return *error = "gate_margin_m must be >= 0", false;
  if (max_rejections < 0) return *error = "max_rejections must be >= 0", false;
  if (!(depth_prior_max_age_s >= 0)) return *error = "depth_prior_max_age_s must be >= 0", false;
  if (!(max_depth_jump_m >= 0)) return *error = "max_depth_jump_m must be >= 0", false;
  if (!(max_lift_prior_depth_gap_m >= 0)) return *error = "max_lift_prior_depth_gap_m must be >= 0", false;
  if (!(rest_band_m >= 0)) return *error = "rest_band_m must be >= 0", false;
  if (!(rest_max_speed_mps >= 0)) return *error = "rest_max_speed_mps must be >= 0", false;
  if (!(rest_home_radius_m >= 0)) return *error = "rest_home_radius_m must be >= 0", false;
  if (!(rest_settle_s >= 0)) return *error = "rest_settle_s must be >= 0", false;
  if (!(rest_max_step_speed_mps >= 0)) return *error = "rest_max_step_speed_mps must be >= 0", false;
  if (!(single_camera_depth_weight >= 0 && single_camera_depth_weight <= 1)) {
    return *error = "single_camera_depth_weight must be in [0, 1]", false;
  }
  return true;
}

BlockTracker::BlockTracker(const DeskLayout& layout, BlockTrackerOptions options) : options_(options) {
  CheckOptionsOrThrow(options_, "BlockTrackerOptions");
  for (const BlockLayout& b : layout.blocks) {
    TrackedBlock tb;
    tb.id = b.id;
    tb.size_m = b.size_m;
    tb.stale = true;
    blocks_.push_back(tb);
    tracks_.push_back({});
  }
}

std::optional<Eigen::Vector3d> BlockTracker::LastPosition(int id) const {
  for (const auto& b : blocks_) {
    if (b.id == id && b.ever_seen) return b.position_in_world;
  }
  return std::nullopt;
}

namespace {

// Where the camera's line meets the vertical line through `point` (the
// point of the camera's line nearest it), when they pass within margin_m of
// each other and that point is in front of the camera.
bool OnVerticalThrough(const Ray3d& ray, const Eigen::Vector3d& point, double margin_m,
                       Eigen::Vector3d* out) {
  const Eigen::Vector3d d = ray.direction.normalized();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double b = d.dot(up);
  const double denom = 1.0 - b * b;
  if (denom < 1e-6) return false;  // the camera looks straight down the vertical
  const Eigen::Vector3d w = ray.origin - point;
  const double s = (b * up.dot(w) - d.dot(w)) / denom;  // along the camera's line
  const double t = (up.dot(w) - b * d.dot(w)) / denom;  // along the vertical
  if (s <= 0) return false;                             // behind the camera
  if (ray.origin.z() + s * d.z() <= 0) return false;    // below the table top
  const Eigen::Vector3d on_ray = ray.origin + s * d;
  if ((on_ray - (point + t * up)).norm() > margin_m) return false;
  *out = on_ray;
  return true;
}

double DistanceToLine(const Ray3d& line, const Eigen::Vector3d& point) {
  const Eigen::Vector3d d = line.direction.normalized();
  const Eigen::Vector3d w = point - line.origin;
  return (w - d * d.dot(w)).norm();
}

// Where the line through `estimate` along `direction` meets the height
// `rest_z` (a resting block's centre), when the estimate lies within band_m
// of that height. A line nearly parallel to the table (a camera looking
// along it) is left alone: its depth would decide the point.
bool OnRestHeight(const Eigen::Vector3d& estimate, const Eigen::Vector3d& direction, double rest_z,
                  double band_m, Eigen::Vector3d* out) {
  const Eigen::Vector3d d = direction.normalized();
  if (std::abs(estimate.z() - rest_z) > band_m || std::abs(d.z()) < 0.2) return false;
  *out = estimate + d * ((rest_z - estimate.z()) / d.z());
  return true;
}

}  // namespace

void BlockTracker::Update(double t_s, const std::vector<BlockMeasurement>& measurements) {
  for (size_t i = 0; i < blocks_.size(); ++i) {
    TrackedBlock& b = blocks_[i];
    Track& track = tracks_[i];
    const BlockMeasurement* m = nullptr;
    for (const auto& candidate : measurements) {
      if (candidate.id == b.id && candidate.seen_by > 0) m = &candidate;
    }
    bool accept = m != nullptr;
    // One camera's estimate, its depth fixed by the resting height where
    // the block rests (see rest_band_m).
    Eigen::Vector3d camera_estimate = accept ? m->position_in_world : Eigen::Vector3d::Zero();
    // Still (see rest_band_m): slow by its smoothed velocity and by how far
    // this frame's estimate (for one camera, its line) lies from where the
    // block was last (the velocity lags a block that starts to move); after
    // a gap, near where it was last and slow when it was last seen (a
    // hidden block's velocity is zeroed); and last seen at its resting
    // height. The resting height is applied only after the block has been
    // still for rest_settle_s: a block under a grasping hand is still one
    // moment and not the next, and switching between its resting height
    // and the camera's depth every few frames reads as a shake.
    if (accept && options_.rest_band_m > 0) {
      bool still = true;
      if (b.ever_seen) {
        const double off_m = m->ray_in_world ? DistanceToLine(*m->ray_in_world, b.position_in_world)
                                             : (m->position_in_world - b.position_in_world).norm();
        const double dt = std::max(t_s - track.last_seen_t_s, 1e-3);
        // One camera's depth wanders along its line (and the resting
        // height moves the block along it): only the motion across the
        // line tells it moves.
        Eigen::Vector3d v = b.velocity_mps;
        if (m->ray_in_world) {
          const Eigen::Vector3d d = m->ray_in_world->direction.normalized();
          v -= d * d.dot(v);
        }
        still =
            b.stale
                ? off_m <= options_.gate_margin_m && track.speed_when_seen_mps <= options_.rest_max_speed_mps
                : v.norm() <= options_.rest_max_speed_mps && off_m / dt <= options_.rest_max_step_speed_mps;
      }
      const double z = b.ever_seen ? b.position_in_world.z() : m->position_in_world.z();
      still = still && std::abs(z - b.size_m / 2) <= options_.rest_band_m;
      if (!still || !b.ever_seen) track.still_since_t_s = t_s;
      const bool settled = still && t_s - track.still_since_t_s >= options_.rest_settle_s;
      const bool home =
          b.ever_seen && (b.position_in_world - track.first_position).norm() <= options_.rest_home_radius_m;
      if (m->seen_by == 1 && m->ray_in_world && settled && home) {
        OnRestHeight(m->position_in_world, m->ray_in_world->direction, b.size_m / 2, options_.rest_band_m,
                     &camera_estimate);
      }
    }
    Eigen::Vector3d measured = camera_estimate;
    const double elapsed = b.ever_seen ? std::max(0.0, t_s - track.last_seen_t_s) : 0.0;
    const bool fresh = b.ever_seen && elapsed <= options_.depth_prior_max_age_s;
    if (accept && b.ever_seen && m->seen_by == 1) {
      // Where the camera's line passes the last position: the two
      // well-measured directions from the camera, the depth from the track.
      Eigen::Vector3d on_line = m->position_in_world;
      if (m->ray_in_world) {
        const Eigen::Vector3d d = m->ray_in_world->direction.normalized();
        const Eigen::Vector3d& o = m->ray_in_world->origin;
        on_line = o + d * d.dot(b.position_in_world - o);
      }
      const double allowed = options_.gate_margin_m + (fresh ? options_.max_speed_mps * elapsed : 0.0);
      if ((on_line - b.position_in_world).norm() <= allowed) {
        // A jump is in the camera's own depth; where it is steady, the
        // resting height (when it applies) places the block on its line.
        const Eigen::Vector3d& raw = m->position_in_world;
        const bool depth_jump = (raw - on_line).norm() > options_.max_depth_jump_m;
        measured =
            depth_jump ? on_line + options_.single_camera_depth_weight * (raw - on_line) : camera_estimate;
      } else if (fresh && track.rejections_in_a_row < options_.max_rejections) {
        // Seen a moment ago somewhere else: an implausible jump.
        accept = false;
        ++track.rejections_in_a_row;
        ++rejected_total_;
      } else if (!fresh && m->ray_in_world) {
        // The block moved while unseen (lifted or carried under the hand).
        Eigen::Vector3d lifted;
        if (OnVerticalThrough(*m->ray_in_world, b.position_in_world, options_.gate_margin_m, &lifted) &&
            (m->position_in_world - lifted).norm() <= options_.max_lift_prior_depth_gap_m) {
          measured = lifted;
        }
        // Otherwise the camera's own estimate is all there is.
      }
    }
    if (!accept) {
      b.seen_by = 0;
      b.single_camera_line.setZero();
      b.stale = true;
      b.velocity_mps.setZero();
      continue;
    }
    track.rejections_in_a_row = 0;
    if (b.ever_seen) {
      const double dt = t_s - track.last_seen_t_s;
      if (dt > 1e-9) {
        const Eigen::Vector3d sample = (measured - b.position_in_world) / dt;
        const double w = b.stale ? 1.0 : options_.velocity_smoothing;
        b.velocity_mps = (1 - w) * b.velocity_mps + w * sample;
      }
    }
    if (!b.ever_seen) track.first_position = measured;
    b.position_in_world = measured;
    track.speed_when_seen_mps = b.velocity_mps.norm();
    b.seen_by = m->seen_by;
    b.single_camera_line = m->seen_by == 1 && m->ray_in_world ? m->ray_in_world->direction.normalized()
                                                              : Eigen::Vector3d::Zero();
    b.stale = false;
    b.ever_seen = true;
    track.last_seen_t_s = t_s;
  }
  last_t_s_ = t_s;
  has_frame_ = true;
}

void BlockTracker::UpdateRegions(const std::array<CameraIntrinsics, 2>& intrinsics,
                                 const std::array<std::optional<Rigid3d>, 2>& camera_from_world) {
  for (TrackedBlock& b : blocks_) {
    for (int c = 0; c < 2; ++c) {
      b.image_hull[c].clear();
      b.image_rect[c] = cv::Rect();
      if (!b.ever_seen || !camera_from_world[c]) continue;
      BlockImageRegion(intrinsics[c], *camera_from_world[c], b.position_in_world, b.size_m, &b.image_hull[c],
                       &b.image_rect[c]);
    }
  }
}

bool BlockImageRegion(const CameraIntrinsics& intrinsics, const Rigid3d& camera_from_world,
                      const Eigen::Vector3d& center_in_world, double size_m, std::vector<cv::Point2f>* hull,
                      cv::Rect* rect) {
  hull->clear();
  *rect = cv::Rect();
  std::vector<cv::Point2f> corners;
  const double h = size_m / 2;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner =
        center_in_world + Eigen::Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
    Eigen::Vector2d pixel;
    if (!ProjectToPixel(intrinsics, camera_from_world * corner, &pixel)) return false;
    corners.emplace_back(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()));
  }
  cv::convexHull(corners, *hull);
  const cv::Rect image_rect(0, 0, intrinsics.width_px, intrinsics.height_px);
  *rect = cv::boundingRect(*hull) & image_rect;
  if (rect->area() == 0) {
    hull->clear();
    *rect = cv::Rect();
    return false;
  }
  return true;
}

}  // namespace heed
