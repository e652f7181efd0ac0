#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/perception/world_state.h"

namespace heed {
namespace testing {

constexpr int kWidth = 320;
constexpr int kHeight = 240;

// A square hull of side `side_px` with its top-left at (x, y).
inline std::vector<cv::Point2f> SquareHull(float x, float y, float side_px) {
  return {{x, y}, {x + side_px, y}, {x + side_px, y + side_px}, {x, y + side_px}};
}

// A block seen by both cameras at the same square region.
inline TrackedBlock BlockAt(int id, float x, float y, float side_px = 20) {
  TrackedBlock block;
  block.id = id;
  block.size_m = 0.06;
  block.seen_by = 2;
  block.ever_seen = true;
  for (int c = 0; c < 2; ++c) {
    block.image_hull[c] = SquareHull(x, y, side_px);
    block.image_rect[c] = cv::Rect(static_cast<int>(x), static_cast<int>(y), static_cast<int>(side_px),
                                   static_cast<int>(side_px));
  }
  return block;
}

inline WorldState World(int frame, std::vector<TrackedBlock> blocks, double fps = 30) {
  WorldState world;
  world.frame = frame;
  world.t_s = frame / fps;
  world.camera_pose_valid = {true, true};
  world.blocks = std::move(blocks);
  return world;
}

inline cv::Mat Map(float value) { return cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(value)); }

inline std::array<cv::Mat, 2> Maps(float value) { return {Map(value), Map(value)}; }

}  // namespace testing
}  // namespace heed
