#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera_model.h"
#include "engine/core/status.h"
#include "engine/sim/scenario.h"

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
  Status Validate() const;
};

// The layout a scenario file describes (everything but the camera poses and
// the script).
DeskLayout DeskLayoutFromScenario(const Scenario& scenario);

}  // namespace heed
