#pragma once

#include <string>
#include <vector>

#include "engine/core/camera_model.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/ray_fusion.h"
#include "engine/perception/tag_detector.h"

namespace heed {

struct BlockEstimatorOptions {
  // A block pose whose reprojection error over its tag corners exceeds this
  // (pixels, root mean square) is dropped as a bad detection. Default 2 px.
  double max_reprojection_rms_px = 2.0;
  // A square tag seen small has two poses that fit nearly equally (a
  // "flip"); among candidate poses within this factor of the best
  // reprojection error (plus 0.3 px), the one closest to upright is taken:
  // blocks rest and are carried upright on the desk. Default 1.5.
  double ambiguity_ratio = 1.5;
  // The line along which a single camera's estimate is uncertain: true =
  // through the estimate along the viewing direction of the block's visible
  // tags (the direction of PnP's depth error, so the true centre lies on
  // it); false = the paper's literal line from the camera centre through the
  // estimate (section II-B). Default true.
  bool ray_along_tag_view = true;
  // A fit from last frame's pose is kept when its reprojection error (root
  // mean square, pixels) is at most this; otherwise every start is tried.
  // 0 = never start from last frame's pose. Default 0.5 px.
  double warm_start_max_rms_px = 0.5;
  bool Check(std::string* error) const;
};

// One camera's estimate of one block's centre from the block's visible tags.
struct BlockObservation {
  int block_id = -1;
  int camera = 0;
  int tags_used = 0;
  // Which of the block's tags were used: bit i = the layout's tags[i].
  unsigned tag_mask = 0;
  Eigen::Vector3d center_in_world = Eigen::Vector3d::Zero();
  Rigid3d world_from_block = Rigid3d::Identity();
  double reprojection_rms_px = 0;
  // Tilt of the block's up axis from the world's +z, degrees.
  double tilt_deg = 0;
  // The line on which the true centre lies up to this camera's depth error;
  // fused with the other camera's (paper, section II-B).
  Ray3d ray_in_world;
};

// Estimates each block's centre as one camera sees it: all visible tags of
// the block in one PnP with the known cube geometry (face centre -> block
// centre via the face normal and the block's edge), starting from each tag's
// two IPPE_SQUARE solutions and an upright-block guess, refined by
// Levenberg-Marquardt, and the best fit kept (see ambiguity_ratio). The
// depth of such an estimate is the weak part (paper, section II-B), which
// the two cameras' rays fix.
class BlockEstimator {
 public:
  BlockEstimator(const DeskLayout& layout, BlockEstimatorOptions options = {});

  std::vector<BlockObservation> Estimate(int camera, const Rigid3d& camera_from_world,
                                         const std::vector<TagDetection>& detections) const;
  // The same, with last frame's observations of this camera (`previous`):
  // a block seen again by the same tags is refined from last frame's pose
  // alone, and searched from every start (as above) only when that fit's
  // reprojection error is above warm_start_max_rms_px. The cameras are
  // static and blocks mostly rest or move a little between frames, so this
  // is one Levenberg-Marquardt refinement instead of up to eleven.
  std::vector<BlockObservation> Estimate(int camera, const Rigid3d& camera_from_world,
                                         const std::vector<TagDetection>& detections,
                                         const std::vector<BlockObservation>& previous) const;

 private:
  bool EstimateBlock(int camera, const BlockLayout& block, const Rigid3d& camera_from_world,
                     const std::vector<const TagDetection*>& tags,
                     const std::vector<const BlockTag*>& layout_tags, const BlockObservation* previous,
                     BlockObservation* observation) const;

  DeskLayout layout_;
  BlockEstimatorOptions options_;
};

}  // namespace heed
