// BlockEstimator on synthetic tag corners (a block projected through a known
// camera): the estimate from every start and the warm start from last
// frame's pose give the same centre, and a warm start from a wrong pose
// falls back to the search.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "engine/perception/block_estimator.h"

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBlockSize = 0.057;

DeskLayout OneBlockLayout() {
  DeskLayout layout;
  CameraIntrinsics k;
  k.width_px = 640;
  k.height_px = 480;
  k.fx = k.fy = 460;
  k.cx = 320;
  k.cy = 240;
  layout.intrinsics = {k, k};
  BlockLayout block;
  block.id = 3;
  block.size_m = kBlockSize;
  block.tags = {{101, BlockFace::kTop, 0.04}, {468, BlockFace::kFront, 0.04}, {194, BlockFace::kRight, 0.04}};
  layout.blocks.push_back(block);
  return layout;
}

Rigid3d BlockPose(const Eigen::Vector3d& center, double yaw_deg) {
  Rigid3d pose = Rigid3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = center;
  return pose;
}

// The block's tags as the camera sees them (every tag facing the camera).
std::vector<TagDetection> Project(const DeskLayout& layout, const Rigid3d& camera_from_world,
                                  const Rigid3d& world_from_block) {
  std::vector<TagDetection> out;
  const Rigid3d camera_from_block = camera_from_world * world_from_block;
  for (const BlockTag& tag : layout.blocks[0].tags) {
    const auto corners = TagCornersInBlock(tag, kBlockSize);
    // The block frame is centred: the tag's centre is along its face's
    // outward normal.
    const Eigen::Vector3d outward = (corners[0] + corners[2]) / 2;
    const Eigen::Vector3d center = camera_from_block * outward;
    if ((camera_from_block.linear() * outward).dot(center) >= 0) continue;  // facing away
    TagDetection d;
    d.id = tag.tag;
    d.decision_margin = 100;
    for (int c = 0; c < 4; ++c) {
      EXPECT_TRUE(ProjectToPixel(layout.intrinsics[0], camera_from_block * corners[c], &d.corners_px[c]));
    }
    out.push_back(d);
  }
  return out;
}

class BlockEstimatorWarmStart : public ::testing::Test {
 protected:
  DeskLayout layout_ = OneBlockLayout();
  Rigid3d camera_from_world_ = CameraFromWorldLookAt(Eigen::Vector3d(0.3, -0.6, 0.9),
                                                     Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::UnitZ());
};

TEST_F(BlockEstimatorWarmStart, GivesTheSameCentreAsTheSearchFromEveryStart) {
  const BlockEstimator estimator(layout_);
  const Rigid3d before = BlockPose(Eigen::Vector3d(0.05, 0.02, kBlockSize / 2), 20);
  const std::vector<BlockObservation> first =
      estimator.Estimate(0, camera_from_world_, Project(layout_, camera_from_world_, before));
  ASSERT_EQ(first.size(), 1u);
  ASSERT_GE(first[0].tags_used, 2);
  EXPECT_LT((first[0].center_in_world - before.translation()).norm(), 1e-4);
  EXPECT_NE(first[0].tag_mask, 0u);

  // Lifted 5 mm and turned 2 degrees: the next frame.
  const Rigid3d after = BlockPose(Eigen::Vector3d(0.052, 0.02, kBlockSize / 2 + 0.005), 22);
  const std::vector<TagDetection> seen = Project(layout_, camera_from_world_, after);
  const std::vector<BlockObservation> cold = estimator.Estimate(0, camera_from_world_, seen);
  const std::vector<BlockObservation> warm = estimator.Estimate(0, camera_from_world_, seen, first);
  ASSERT_EQ(cold.size(), 1u);
  ASSERT_EQ(warm.size(), 1u);
  EXPECT_LT((warm[0].center_in_world - after.translation()).norm(), 1e-4);
  EXPECT_LT((warm[0].center_in_world - cold[0].center_in_world).norm(), 1e-5);
  EXPECT_LT(warm[0].tilt_deg, 0.5);
}

TEST_F(BlockEstimatorWarmStart, AWrongPreviousPoseFallsBackToTheSearch) {
  const BlockEstimator estimator(layout_);
  const Rigid3d truth = BlockPose(Eigen::Vector3d(-0.04, 0.06, kBlockSize / 2), -15);
  const std::vector<TagDetection> seen = Project(layout_, camera_from_world_, truth);
  std::vector<BlockObservation> previous = estimator.Estimate(0, camera_from_world_, seen);
  ASSERT_EQ(previous.size(), 1u);
  // Last frame's pose tipped on its side: a refinement from there fits
  // worse than warm_start_max_rms_px or tilts the block, so every start is
  // tried again and the upright pose is found.
  previous[0].world_from_block = truth * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  const std::vector<BlockObservation> warm = estimator.Estimate(0, camera_from_world_, seen, previous);
  ASSERT_EQ(warm.size(), 1u);
  EXPECT_LT((warm[0].center_in_world - truth.translation()).norm(), 1e-4);
  EXPECT_LT(warm[0].tilt_deg, 0.5);
}

TEST(BlockEstimatorOptions, NegativeWarmStartThresholdIsRefusedByName) {
  BlockEstimatorOptions options;
  options.warm_start_max_rms_px = -1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("warm_start_max_rms_px"), std::string::npos);
}

}  // namespace
}  // namespace heed
