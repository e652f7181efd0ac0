#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/camera_model.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/ray_fusion.h"
#include "engine/perception/world_state.h"

namespace heed {

// This frame's estimate of one block's centre, as perception measured it.
struct BlockMeasurement {
  int id = -1;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  int seen_by = 0;  // 2 = fused from both cameras, 1 = one camera's estimate
  // For a one-camera estimate: the line on which the true centre lies up to
  // that camera's depth error (BlockObservation::ray_in_world).
  std::optional<Ray3d> ray_in_world;
};

struct BlockTrackerOptions {
  // Weight of the newest velocity sample in the smoothed velocity (0..1].
  // Default 0.3 (about a 3-frame time constant at 30 fps).
  double velocity_smoothing = 0.3;
  // A one-camera estimate whose line passes within gate_margin_m of the
  // last known position (plus max_speed_mps * elapsed while the track is
  // fresh, see depth_prior_max_age_s) takes its depth from the track. One
  // that passes farther from a fresh track is an outlier (a flipped pose, a
  // misread tag) and is ignored; from a track older than that, the block
  // moved while unseen and the estimate is taken as it is. Defaults 1.5 m/s
  // (faster than a hand carries a block) and 0.02 m.
  double max_speed_mps = 1.5;
  double gate_margin_m = 0.02;
  // After this many one-camera outliers in a row the estimate is accepted
  // anyway, so a block moved while unseen is picked up again. Default 8.
  int max_rejections = 8;
  // A single camera's depth is its weak part (paper, section II-B: it comes
  // from the tag's apparent size). Mostly it is good to a millimetre or two,
  // but while the hand covers part of a block's tags it can be off by 2-4 cm
  // for many frames, and it jumps when a tag comes into or out of view. For
  // a tracked block whose line passes the last position (see gate_margin_m):
  // when the camera's depth lies within max_depth_jump_m of the point of the
  // line nearest the last position, it is taken as it is (the block moves
  // along the camera's line: lowered or lifted in its line of sight);
  // farther, it is a jump, and that nearest point is moved only
  // single_camera_depth_weight of the way towards it (0 = depth from the
  // track alone, 1 = the camera's depth). Defaults 0.015 m and 0.02.
  double max_depth_jump_m = 0.015;
  double single_camera_depth_weight = 0.02;
  // A track seen within this many seconds is fresh: a one-camera estimate
  // may differ from it by max_speed_mps * elapsed before it counts as an
  // outlier. Older tracks (the hand covers a held block while carrying it)
  // allow only gate_margin_m. Default 0.2 s.
  double depth_prior_max_age_s = 0.2;
  // A block hidden since before it was picked up and then seen by one
  // camera: the track's point is no prior any more (it was lifted or
  // carried), but a hand lifts a block before it carries it, so while the
  // camera's line passes within gate_margin_m of the vertical line through
  // the last position, the block is taken where the camera's line meets
  // that vertical (lifted or lowered in place) when the camera's own depth
  // lies within max_lift_prior_depth_gap_m of it; farther, the block was
  // carried along the camera's line of sight and the camera's depth is
  // taken. On the development set the one-camera depth of a block whose
  // tags the grasping hand half covers was 7-9 cm too near the camera at
  // the lift (a sloppy and a slow teacher's grasp), which cut the carry short
  // or reversed it. Default 0.12 m; 0 = off.
  double max_lift_prior_depth_gap_m = 0.12;
  // Blocks rest on the table most of the time, and a resting block's centre
  // is half its edge above the table top. With rest_band_m > 0, a
  // one-camera estimate whose centre lies within rest_band_m of that height
  // is taken where the camera's line meets it: the line's direction is good
  // to a fraction of a pixel while its depth is not (section II-B). On the
  // webcam development set (blurred, compressed) one-camera centres of
  // resting blocks lay within +-14 mm of that height; blocks in the hand
  // were above it. Only a block that has been still for rest_settle_s is
  // taken at that height, and only within rest_home_radius_m of where it
  // was first seen. Still: its smoothed speed across the camera's line at
  // most rest_max_speed_mps; this frame's estimate (for one camera, its
  // line) off its last position by at most rest_max_step_speed_mps over the
  // time since (one frame's step is noisier than the smoothed speed; a lift
  // starting under one camera stepped 0.23 m/s off the line); after a gap,
  // within gate_margin_m of where it was last and slow when last seen; and
  // its last position within rest_band_m of the resting height. Otherwise a
  // block starting a lift or being lowered slides along the camera's line
  // as the rule switches on or off (read as a carry); a block under a
  // grasping hand, still one moment and not the next, jumps between the
  // two depths (read as a shake); and a block set down at a new spot is
  // about to be lifted again. Off by default (rest_band_m 0): tracking the
  // webcam set's recorded measurements again with 0.015 m (`heed eval
  // --replay-dir --retrack`) cut the untouched blocks' p95 error from a
  // median of 7.1 mm to 1.5 mm with no result changed, but from pixels a
  // slow task-2 development demonstration registered the block the teacher
  // was about to grasp by a shake nobody made. Other defaults 0.05 m/s,
  // 0.15 m/s, 3 cm and 1 s.
  double rest_band_m = 0.0;
  double rest_max_speed_mps = 0.05;
  double rest_home_radius_m = 0.03;
  double rest_settle_s = 1.0;
  double rest_max_step_speed_mps = 0.15;
  bool Check(std::string* error) const;
};

// Keeps every block of the layout with its id for the whole stream: its
// position (held when unseen, flagged stale), smoothed velocity, how many
// cameras saw it, and its image region in each camera through hand
// occlusion and motion blur. Ids never change: each block's tags name it.
class BlockTracker {
 public:
  BlockTracker(const DeskLayout& layout, BlockTrackerOptions options = {});

  // Feeds one frame's measurements (at most one per block id; unknown ids
  // are ignored). Blocks without one keep their last position and go stale.
  void Update(double t_s, const std::vector<BlockMeasurement>& measurements);

  // Recomputes each block's projected box in each camera with a known pose
  // (std::nullopt = pose unknown: the region is left empty).
  void UpdateRegions(const std::array<CameraIntrinsics, 2>& intrinsics,
                     const std::array<std::optional<Rigid3d>, 2>& camera_from_world);

  const std::vector<TrackedBlock>& blocks() const { return blocks_; }
  // The last position of a block, or nullopt if it was never seen.
  std::optional<Eigen::Vector3d> LastPosition(int id) const;
  // One-camera estimates refused as outliers since the start.
  int rejected_count() const { return rejected_total_; }

 private:
  struct Track {
    double last_seen_t_s = 0;
    int rejections_in_a_row = 0;
    double speed_when_seen_mps = 0;                            // smoothed speed at the last sighting
    double still_since_t_s = 0;                                // start of its current stillness
    Eigen::Vector3d first_position = Eigen::Vector3d::Zero();  // where it was first seen
  };
  BlockTrackerOptions options_;
  std::vector<TrackedBlock> blocks_;
  std::vector<Track> tracks_;
  double last_t_s_ = 0;
  bool has_frame_ = false;
  int rejected_total_ = 0;
};

// The image region of an axis-aligned cube of edge size_m centred at
// center_in_world: the convex hull of its 8 projected corners and the hull's
// bounding rectangle clipped to the image. False (and both empty) when a
// corner is behind the camera or the box is wholly outside the image.
bool BlockImageRegion(const CameraIntrinsics& intrinsics, const Rigid3d& camera_from_world,
                      const Eigen::Vector3d& center_in_world, double size_m, std::vector<cv::Point2f>* hull,
                      cv::Rect* rect);

}  // namespace heed
