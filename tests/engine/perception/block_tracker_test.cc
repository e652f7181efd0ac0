#include "engine/perception/block_tracker.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/perception/world_state_json.h"

namespace heed {
namespace {

DeskLayout TwoBlocks() {
  DeskLayout layout;
  layout.blocks = {{1, 0.06, {{10, BlockFace::kTop, 0.048}}}, {2, 0.06, {{20, BlockFace::kTop, 0.048}}}};
  return layout;
}

BlockMeasurement M(int id, const Eigen::Vector3d& position, int seen_by) {
  BlockMeasurement m;
  m.id = id;
  m.position_in_world = position;
  m.seen_by = seen_by;
  return m;
}

// The resting-height rule (BlockTrackerOptions::rest_band_m) at the value
// it was measured with; it is off by default.
BlockTrackerOptions RestingHeightOn() {
  BlockTrackerOptions options;
  options.rest_band_m = 0.015;
  return options;
}

const TrackedBlock& Block(const BlockTracker& t, int id) {
  for (const auto& b : t.blocks()) {
    if (b.id == id) return b;
  }
  throw std::out_of_range("no block");
}

TEST(BlockTracker, KeepsTheLastPositionAndFlagsStaleWhenUnseen) {
  BlockTracker tracker(TwoBlocks());
  EXPECT_TRUE(Block(tracker, 1).stale);
  EXPECT_FALSE(Block(tracker, 1).ever_seen);
  tracker.Update(0.0, {M(1, {0.1, 0.05, 0.03}, 2)});
  EXPECT_FALSE(Block(tracker, 1).stale);
  EXPECT_EQ(Block(tracker, 1).seen_by, 2);
  EXPECT_FALSE(Block(tracker, 2).ever_seen);
  tracker.Update(1.0 / 30, {});
  const TrackedBlock& b = Block(tracker, 1);
  EXPECT_TRUE(b.stale);
  EXPECT_EQ(b.seen_by, 0);
  EXPECT_TRUE(b.position_in_world.isApprox(Eigen::Vector3d(0.1, 0.05, 0.03)));
  ASSERT_EQ(tracker.blocks().size(), 2u);  // ids are kept, never dropped
}

TEST(BlockTracker, SmoothsVelocityInMetresPerSecond) {
  BlockTracker tracker(TwoBlocks());
  for (int i = 0; i < 30; ++i) tracker.Update(i / 30.0, {M(1, {0.1 * i / 30.0, 0, 0.03}, 2)});
  EXPECT_NEAR(Block(tracker, 1).velocity_mps.x(), 0.1, 1e-3);
  EXPECT_NEAR(Block(tracker, 1).velocity_mps.z(), 0.0, 1e-9);
}

TEST(BlockTracker, RejectsAnImplausibleOneCameraJumpButNotAFusedOne) {
  BlockTracker tracker(TwoBlocks());
  tracker.Update(0.0, {M(1, {0, 0, 0.03}, 2)});
  tracker.Update(1.0 / 30, {M(1, {0.3, 0, 0.03}, 1)});  // 9 m/s: a flipped pose
  EXPECT_TRUE(Block(tracker, 1).stale);
  EXPECT_TRUE(Block(tracker, 1).position_in_world.isApprox(Eigen::Vector3d(0, 0, 0.03)));
  EXPECT_EQ(tracker.rejected_count(), 1);
  tracker.Update(2.0 / 30, {M(1, {0.01, 0, 0.03}, 1)});  // plausible
  EXPECT_FALSE(Block(tracker, 1).stale);
  EXPECT_EQ(Block(tracker, 1).seen_by, 1);
  tracker.Update(3.0 / 30, {M(1, {0.3, 0, 0.03}, 2)});  // both cameras agree: trusted
  EXPECT_NEAR(Block(tracker, 1).position_in_world.x(), 0.3, 1e-12);
}

TEST(BlockTracker, OneCameraEstimateTakesItsDepthFromTheTrack) {
  BlockTracker tracker(TwoBlocks());
  const Eigen::Vector3d truth(0.1, 0.05, 0.03);
  tracker.Update(0.0, {M(1, truth, 2)});
  // The camera's depth is 5 cm off along its line of sight, which still
  // passes through the block.
  const Eigen::Vector3d camera(0.35, -0.6, 0.95);
  const Eigen::Vector3d view = (truth - camera).normalized();
  BlockMeasurement m{1, truth - 0.05 * view, 1, Ray3d{truth - 0.05 * view, view}};
  tracker.Update(1.0 / 30, {m});
  EXPECT_EQ(Block(tracker, 1).seen_by, 1);
  EXPECT_LT((Block(tracker, 1).position_in_world - truth).norm(), 0.0015);
}

// Hidden by the grasping hand from before the lift, then seen by one camera
// whose depth is 8 cm too near it (task1-sloppy-r1's lift): the block is
// where that camera's line meets the vertical through its last position.
TEST(BlockTracker, ABlockSeenByOneCameraAfterAHiddenLiftIsPutAboveWhereItRested) {
  BlockTracker tracker(TwoBlocks());
  const Eigen::Vector3d rest(0.2, 0.03, 0.03);
  tracker.Update(0.0, {M(1, rest, 2)});
  tracker.Update(0.5, {});  // hidden under the hand
  const Eigen::Vector3d lifted = rest + Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Vector3d camera(-0.38, -0.56, 0.96);
  const Eigen::Vector3d view = (lifted - camera).normalized();
  const BlockMeasurement m{1, lifted - 0.08 * view, 1, Ray3d{lifted - 0.08 * view, view}};
  tracker.Update(1.0, {m});
  EXPECT_FALSE(Block(tracker, 1).stale);
  EXPECT_LT((Block(tracker, 1).position_in_world - lifted).norm(), 0.001);

  // Off (max_lift_prior_depth_gap_m 0): the camera's own depth, 8 cm off.
  BlockTrackerOptions off;
  off.max_lift_prior_depth_gap_m = 0;
  BlockTracker camera_only(TwoBlocks(), off);
  camera_only.Update(0.0, {M(1, rest, 2)});
  camera_only.Update(1.0, {m});
  EXPECT_NEAR((Block(camera_only, 1).position_in_world - lifted).norm(), 0.08, 1e-9);
}

// Carried 25 cm while hidden: the camera's line passes nowhere near the
// vertical through where the block rested, and its estimate is taken as it is.
TEST(BlockTracker, ABlockCarriedWhileHiddenKeepsTheCamerasOwnEstimate) {
  const Eigen::Vector3d rest(0.2, 0.03, 0.03);
  const Eigen::Vector3d camera(-0.38, -0.56, 0.96);
  const Eigen::Vector3d seen(-0.05, 0.03, 0.13);
  BlockTracker tracker(TwoBlocks());
  tracker.Update(0.0, {M(1, rest, 2)});
  tracker.Update(1.0, {BlockMeasurement{1, seen, 1, Ray3d{seen, (seen - camera).normalized()}}});
  EXPECT_LT((Block(tracker, 1).position_in_world - seen).norm(), 1e-9);
}

// A block resting on the table, seen by one camera for 3 s whose depth
// wanders 12 mm along its line (a blurred, compressed webcam): its centre is
// half its edge above the table, so the camera's line fixes where it is.
TEST(BlockTracker, ARestingBlockSeenByOneCameraIsPutWhereTheCamerasLineMeetsItsRestingHeight) {
  const Eigen::Vector3d rest(0.2, 0.03, 0.03);  // edge 0.06 m
  const Eigen::Vector3d camera(-0.38, -0.56, 0.96);
  const Eigen::Vector3d view = (rest - camera).normalized();
  auto run = [&](const BlockTrackerOptions& options) {
    BlockTracker tracker(TwoBlocks(), options);
    double worst_m = 0;
    for (int i = 0; i < 90; ++i) {
      const Eigen::Vector3d seen = rest + 0.012 * std::sin(i * 0.3) * view;
      tracker.Update(i / 30.0, {BlockMeasurement{1, seen, 1, Ray3d{seen, view}}});
      // After the first second (rest_settle_s): a block seen for a moment
      // may be in a hand.
      if (i >= 30) worst_m = std::max(worst_m, (Block(tracker, 1).position_in_world - rest).norm());
    }
    return worst_m;
  };
  EXPECT_LT(run(RestingHeightOn()), 1e-9);
  EXPECT_GT(run({}), 0.01);  // off by default: the camera's own depth
}

// The same block lifted by the hand at 0.3 m/s from its rest, seen by the
// same camera with its depth right: it rises from the first frame it moves
// and is never pulled back to the table along the camera's line (which
// HAMMER would read as a carry towards or away from the camera).
TEST(BlockTracker, ABlockThatStartsToRiseIsNotHeldAtItsRestingHeight) {
  const Eigen::Vector3d rest(0.2, 0.03, 0.03);
  const Eigen::Vector3d camera(-0.38, -0.56, 0.96);
  BlockTracker tracker(TwoBlocks(), RestingHeightOn());
  // Resting for 2 s, seen 8 mm too near the camera: put at its height.
  const Eigen::Vector3d view = (rest - camera).normalized();
  const Eigen::Vector3d near = rest - 0.008 * view;
  for (int i = 0; i < 60; ++i) tracker.Update(i / 30.0, {BlockMeasurement{1, near, 1, Ray3d{near, view}}});
  ASSERT_LT((Block(tracker, 1).position_in_world - rest).norm(), 1e-9);
  for (int i = 1; i <= 10; ++i) {
    const Eigen::Vector3d lifted = rest + Eigen::Vector3d(0, 0, 0.01 * i);
    const Ray3d line{lifted, (lifted - camera).normalized()};
    tracker.Update((59 + i) / 30.0, {BlockMeasurement{1, lifted, 1, line}});
    EXPECT_LT((Block(tracker, 1).position_in_world - lifted).norm(), 1e-9) << i << " cm up";
  }
}

// Carried 20 cm to a new spot and set down there for 2 s: no longer the
// block that rests where it was first seen, so the camera's depth is kept (a block
// just set down settles, and its next lift starts there).
TEST(BlockTracker, ABlockCarriedAwayFromWhereItWasFirstSeenKeepsTheCamerasDepth) {
  const Eigen::Vector3d first(0.2, 0.03, 0.03);
  const Eigen::Vector3d placed(0.0, 0.03, 0.03);
  const Eigen::Vector3d camera(-0.38, -0.56, 0.96);
  BlockTracker tracker(TwoBlocks(), RestingHeightOn());
  tracker.Update(0.0, {M(1, first, 2)});
  tracker.Update(1.0, {M(1, placed, 2)});
  const Eigen::Vector3d view = (placed - camera).normalized();
  const Eigen::Vector3d seen = placed + 0.01 * view;
  for (int i = 1; i <= 60; ++i)
    tracker.Update(1.0 + i / 30.0, {BlockMeasurement{1, seen, 1, Ray3d{seen, view}}});
  EXPECT_LT((Block(tracker, 1).position_in_world - seen).norm(), 1e-9);
}

TEST(BlockTracker, AcceptsAPersistentOneCameraEstimateAfterMaxRejections) {
  BlockTrackerOptions options;
  options.max_rejections = 3;
  BlockTracker tracker(TwoBlocks(), options);
  tracker.Update(0.0, {M(1, {0, 0, 0.03}, 2)});
  for (int i = 1; i <= 3; ++i) tracker.Update(i * 0.001, {M(1, {0.5, 0, 0.03}, 1)});
  EXPECT_TRUE(Block(tracker, 1).stale);
  tracker.Update(0.004, {M(1, {0.5, 0, 0.03}, 1)});
  EXPECT_FALSE(Block(tracker, 1).stale);
  EXPECT_NEAR(Block(tracker, 1).position_in_world.x(), 0.5, 1e-12);
}

TEST(BlockTracker, ImageRegionIsTheProjectedCube) {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx = in.fy = 500;
  in.cx = 320;
  in.cy = 240;
  // Looking straight down from 1 m above the origin.
  const Rigid3d camera_from_world = CameraFromWorldLookAt({0, 0, 1}, {0, 0, 0}, {0, 1, 0});
  std::vector<cv::Point2f> hull;
  cv::Rect rect;
  ASSERT_TRUE(BlockImageRegion(in, camera_from_world, {0, 0, 0.03}, 0.06, &hull, &rect));
  // The top face (0.94 m away) spans 0.06 * 500 / 0.94 = 31.9 px.
  EXPECT_NEAR(rect.width, 32, 1.5);
  EXPECT_NEAR(rect.x + rect.width / 2.0, 320, 1.0);
  EXPECT_GE(hull.size(), 4u);
  EXPECT_FALSE(BlockImageRegion(in, camera_from_world, {0, 0, 2.0}, 0.06, &hull, &rect));  // behind
  EXPECT_TRUE(hull.empty());

  BlockTracker tracker(TwoBlocks());
  tracker.Update(0.0, {M(1, {0, 0, 0.03}, 2)});
  tracker.UpdateRegions({in, in}, {camera_from_world, std::nullopt});
  EXPECT_GT(Block(tracker, 1).image_rect[0].area(), 0);
  EXPECT_EQ(Block(tracker, 1).image_rect[1].area(), 0);  // pose unknown
  EXPECT_EQ(Block(tracker, 2).image_rect[0].area(), 0);  // never seen
}

TEST(WorldStateJson, WritesTheTrackFormat) {
  WorldState state;
  state.frame = 3;
  state.t_s = 0.1;
  TrackedBlock b;
  b.id = 4;
  b.position_in_world = {0.1, 0.2, 0.03};
  b.seen_by = 1;
  b.ever_seen = true;
  state.blocks.push_back(b);
  TrackedBlock never;
  never.id = 5;
  never.stale = true;
  state.blocks.push_back(never);
  const nlohmann::json j = WorldStateToJson(state);
  EXPECT_EQ(j["frame"], 3);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 0.1);
  EXPECT_EQ(j["blocks"][0]["id"], 4);
  EXPECT_DOUBLE_EQ(j["blocks"][0]["position"][1].get<double>(), 0.2);
  EXPECT_EQ(j["blocks"][0]["seen_by"], 1);
  EXPECT_EQ(j["blocks"][0]["stale"], false);
  EXPECT_TRUE(j["blocks"][1]["position"].is_null());
  EXPECT_EQ(j["blocks"][1]["stale"], true);
}

TEST(WorldStateJson, WritesAtomicallyAndReportsAnUnwritablePath) {
  const std::string path = ::testing::TempDir() + "/track_test.json";
  ASSERT_TRUE(WriteJsonFileAtomically({{"frames", nlohmann::json::array()}}, path).ok());
  std::ifstream in(path);
  EXPECT_EQ(nlohmann::json::parse(in)["frames"].size(), 0u);
  std::ifstream tmp(path + ".tmp");
  EXPECT_FALSE(tmp.good());
  const Status s = WriteJsonFileAtomically({}, "/nonexistent-dir/x.json");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent-dir/x.json"), std::string::npos);
}

}  // namespace
}  // namespace heed
