#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/io/frame_source.h"
#include "engine/perception/desk_layout.h"

namespace heed::testing {

// A layout that validates, for tests fed hand-made frames (no rendering):
// four table markers at the corners of a 0.4 m x 0.3 m rectangle, one
// block with a top tag, and 64x48 intrinsics for both cameras.
inline DeskLayout TinyDeskLayout() {
  DeskLayout layout;
  for (int i = 0; i < 4; ++i)
    layout.markers.push_back({i, Eigen::Vector2d(0.4 * (i % 2) - 0.2, 0.3 * (i / 2)), 0.05});
  BlockLayout block;
  block.id = 1;
  block.size_m = 0.05;
  block.tags.push_back({10, BlockFace::kTop, 0.04});
  layout.blocks.push_back(block);
  for (auto& k : layout.intrinsics) {
    k.width_px = 64;
    k.height_px = 48;
    k.fx = k.fy = 50;
    k.cx = 32;
    k.cy = 24;
  }
  return layout;
}

// Frame pair `i` at 30 frames/s, both images black (nothing to detect).
inline StereoFrame BlackFrame(int i, int width = 64, int height = 48) {
  StereoFrame f;
  f.index = i;
  f.t_s = {i / 30.0, i / 30.0};
  for (auto& image : f.image) image = cv::Mat(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  return f;
}

}  // namespace heed::testing
