#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/block_face.h"
#include "engine/core/camera_model.h"
#include "engine/core/status.h"

namespace heed {

// What perception knows of the desk before it sees anything: which tags are
// the four table markers (where, how big), which tags sit on which face of
// which block, and each camera's intrinsics. Camera poses are NOT part of it:
// they are estimated from the table markers (paper, section II-B).
struct TableMarker {
  int tag = -1;
  Eigen::Vector2d center_on_table = Eigen::Vector2d::Zero();
  double size_m = 0;
};

struct BlockTag {
  int tag = -1;
  BlockFace face = BlockFace::kTop;
  double size_m = 0;  // black square edge
};

struct BlockLayout {
  int id = -1;
  double size_m = 0;  // cube edge
  std::vector<BlockTag> tags;
};

struct DeskLayout {
  std::vector<TableMarker> markers;
  std::vector<BlockLayout> blocks;
  std::array<CameraIntrinsics, 2> intrinsics;
  std::array<std::string, 2> camera_names{"left", "right"};

  // Checks ids are unique across markers and block faces; names the offender.
  // Also refuses fewer than 3 table markers, non-positive sizes, a tag larger
  // than its face, a block id named twice and intrinsics without a focal
  // length or image size.
  Status Validate() const;

  const BlockLayout* FindBlock(int id) const;
};

// The four corners of a tag's black square in the frame it sits in, in the
// order the AprilTag detector reports them (apriltag_detection_t::p): seen
// from the front with the tag's top edge up, bottom-left, bottom-right,
// top-right, top-left. Table markers lie flat on the table (world frame,
// z = 0) with their top edge towards +y; block tags sit on the block's faces
// (block frame: origin at the centre, axes along the edges) with their top
// edge towards +y on the top face and +z on the side faces
// (shared/spec/scenario.md, "Conventions").
std::array<Eigen::Vector3d, 4> MarkerCornersInWorld(const TableMarker& marker);
std::array<Eigen::Vector3d, 4> TagCornersInBlock(const BlockTag& tag, double block_size_m);

// Reads a desk layout file (docs/desk-layout.md), for real cameras. The
// intrinsics come from the calibration files, not the layout. Validates;
// every failure names the file and the JSON path.
struct DeskLayoutLoadResult {
  Status status;
  DeskLayout layout;
};
DeskLayoutLoadResult ParseDeskLayout(const std::string& text, const std::string& source,
                                     const std::array<CameraIntrinsics, 2>& intrinsics);
DeskLayoutLoadResult LoadDeskLayoutFile(const std::string& path,
                                        const std::array<CameraIntrinsics, 2>& intrinsics);

}  // namespace heed
