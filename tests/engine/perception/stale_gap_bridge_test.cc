#include "engine/perception/stale_gap_bridge.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace heed {
namespace {

// One block, frame i at t = i / 30 s; `z` its tracked height, stale where
// `seen` is false (the tracker then holds the last position).
std::vector<WorldState> Track(const std::vector<double>& z, const std::vector<bool>& seen) {
  std::vector<WorldState> states;
  double held = z.front();
  for (size_t i = 0; i < z.size(); ++i) {
    WorldState w;
    w.frame = static_cast<int>(i);
    w.t_s = i / 30.0;
    TrackedBlock b;
    b.id = 1;
    b.ever_seen = true;
    b.stale = !seen[i];
    b.seen_by = seen[i] ? 2 : 0;
    if (seen[i]) held = z[i];
    b.position_in_world = Eigen::Vector3d(0.1, 0.05, held);
    w.blocks.push_back(b);
    states.push_back(w);
  }
  return states;
}

std::vector<WorldState> RunThrough(StaleGapBridge* bridge, const std::vector<WorldState>& in) {
  std::vector<WorldState> out;
  for (const auto& w : in) {
    if (auto lagged = bridge->Push(w)) out.push_back(*lagged);
  }
  for (auto& w : bridge->Flush()) out.push_back(w);
  return out;
}

// `in` through a bridge whose window is `lag_frames` (the other options
// their defaults).
std::vector<WorldState> RunWithLag(int lag_frames, const std::vector<WorldState>& in) {
  StaleGapBridgeOptions options;
  options.lag_frames = lag_frames;
  StaleGapBridge bridge(options);
  return RunThrough(&bridge, in);
}

// Every one of `frames` frames of `out` within `tolerance_m` of `truth(i)`
// (a fatal failure when `out` has another number of frames).
template <typename TruthAt>
void ExpectEveryFrameAt(const std::vector<WorldState>& out, int frames, const TruthAt& truth,
                        double tolerance_m) {
  ASSERT_EQ(out.size(), static_cast<size_t>(frames));
  for (int i = 0; i < frames; ++i) {
    const Eigen::Vector3d p = out[i].blocks[0].position_in_world;
    EXPECT_NEAR((p - truth(i)).norm(), 0.0, tolerance_m) << i << ": " << p.transpose();
  }
}

// Frame i (t = i / 30 s) of one 6 cm block seen at `position`: by both
// cameras, or with `line` non-zero by one camera along that line.
WorldState Sighting(int i, const Eigen::Vector3d& position, const Eigen::Vector3d& line) {
  WorldState w;
  w.frame = i;
  w.t_s = i / 30.0;
  TrackedBlock b;
  b.id = 1;
  b.size_m = 0.06;
  b.ever_seen = true;
  b.seen_by = line.isZero() ? 2 : 1;
  b.single_camera_line = line;
  b.position_in_world = position;
  w.blocks.push_back(b);
  return w;
}

TEST(StaleGapBridge, FillsALiftHiddenUnderTheHandWithAStraightLine) {
  // Seen on the table (z = 0.03), hidden for frames 5..14 while lifted,
  // seen again at z = 0.13.
  std::vector<double> z(25, 0.03);
  std::vector<bool> seen(25, true);
  for (int i = 5; i < 15; ++i) seen[i] = false;
  for (int i = 15; i < 25; ++i) z[i] = 0.13;
  const auto out = RunWithLag(12, Track(z, seen));
  ASSERT_EQ(out.size(), 25u);
  for (int i = 0; i < 25; ++i) EXPECT_EQ(out[i].frame, i);
  for (int i = 5; i < 15; ++i) {
    const TrackedBlock& b = out[i].blocks[0];
    EXPECT_FALSE(b.stale) << i;
    EXPECT_TRUE(b.interpolated) << i;
    // Straight line from frame 4 (0.03) to frame 15 (0.13).
    EXPECT_NEAR(b.position_in_world.z(), 0.03 + 0.1 * (i - 4) / 11.0, 1e-9) << i;
    EXPECT_NEAR(b.velocity_mps.z(), 0.1 / (11 / 30.0), 1e-9);
  }
  EXPECT_FALSE(out[4].blocks[0].interpolated);
  EXPECT_FALSE(out[15].blocks[0].interpolated);
}

// Frames 0..25 of a 6 cm block seen by both cameras at `from` up to frame
// 4, hidden (held at `from`) for frames 5..24, seen at `to` from frame 25.
std::vector<WorldState> HiddenCarry(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  std::vector<WorldState> in;
  for (int i = 0; i < 27; ++i) {
    in.push_back(Sighting(i, i < 25 ? from : to, Eigen::Vector3d::Zero()));
    if (i >= 5 && i < 25) {
      in.back().blocks[0].stale = true;
      in.back().blocks[0].seen_by = 0;
    }
  }
  return in;
}

// HiddenCarry(from, to) through a bridge whose window holds the whole gap.
std::vector<WorldState> BridgedCarry(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return RunWithLag(30, HiddenCarry(from, to));
}

TEST(StaleGapBridge, ABlockHiddenFromTheTableIntoTheAirIsLiftedFirstThenCarried) {
  // 10 cm up and 10 cm across over a gap from frame 4 to frame 25 (21
  // steps): the up leg takes the first half of the time, the carry the
  // second (equal lengths).
  const auto out = BridgedCarry(Eigen::Vector3d(0.1, 0.05, 0.03), Eigen::Vector3d(0.0, 0.05, 0.13));
  ASSERT_EQ(out.size(), 27u);
  for (int i = 5; i < 25; ++i) {
    const TrackedBlock& b = out[i].blocks[0];
    ASSERT_TRUE(b.interpolated) << i;
    const double a = (i - 4) / 21.0;
    if (a <= 0.5) {
      EXPECT_NEAR(b.position_in_world.x(), 0.1, 1e-12) << i;  // straight up
      EXPECT_NEAR(b.position_in_world.z(), 0.03 + 0.1 * a / 0.5, 1e-9) << i;
      if (a + 1 / 21.0 <= 0.5) {
        EXPECT_GT(b.velocity_mps.z(), 0.0) << i;
      }
    } else {
      EXPECT_NEAR(b.position_in_world.z(), 0.13, 1e-12) << i;  // then across
      EXPECT_NEAR(b.position_in_world.x(), 0.1 - 0.1 * (a - 0.5) / 0.5, 1e-9) << i;
      EXPECT_LT(b.velocity_mps.x(), 0.0) << i;
    }
  }
}

TEST(StaleGapBridge, ABlockHiddenFromTheAirOntoTheTableIsCarriedFirstThenSetDown) {
  // Carried at 13 cm, seen again resting 20 cm to the right: across for
  // the first two thirds of the time (20 of 30 cm), then down.
  const auto out = BridgedCarry(Eigen::Vector3d(0.0, 0.05, 0.13), Eigen::Vector3d(0.2, 0.05, 0.03));
  for (int i = 5; i < 25; ++i) {
    const Eigen::Vector3d p = out[i].blocks[0].position_in_world;
    const double a = (i - 4) / 21.0;
    if (a <= 2.0 / 3.0) {
      EXPECT_NEAR(p.z(), 0.13, 1e-12) << i;
      EXPECT_NEAR(p.x(), 0.2 * a / (2.0 / 3.0), 1e-9) << i;
    } else {
      EXPECT_NEAR(p.x(), 0.2, 1e-12) << i;
      EXPECT_NEAR(p.z(), 0.13 - 0.1 * (a - 2.0 / 3.0) / (1.0 / 3.0), 1e-9) << i;
    }
  }
  // Between two points at one height the path stays a straight line:
  // nothing says how high the block went.
  const auto flat = BridgedCarry(Eigen::Vector3d(0.0, 0.05, 0.03), Eigen::Vector3d(0.2, 0.05, 0.03));
  for (int i = 5; i < 25; ++i) {
    EXPECT_NEAR(flat[i].blocks[0].position_in_world.x(), 0.2 * (i - 4) / 21.0, 1e-9) << i;
    EXPECT_NEAR(flat[i].blocks[0].position_in_world.z(), 0.03, 1e-12) << i;
  }
}

TEST(StaleGapBridge, LeavesAGapLongerThanTheLagStale) {
  std::vector<double> z(40, 0.03);
  std::vector<bool> seen(40, true);
  for (int i = 5; i < 30; ++i) seen[i] = false;
  for (int i = 30; i < 40; ++i) z[i] = 0.13;
  const auto out = RunWithLag(10, Track(z, seen));
  ASSERT_EQ(out.size(), 40u);
  // The first frames of the gap left the window before the block was seen
  // again: they stay stale at the last position.
  EXPECT_TRUE(out[6].blocks[0].stale);
  EXPECT_DOUBLE_EQ(out[6].blocks[0].position_in_world.z(), 0.03);
}

TEST(StaleGapBridge, AHiddenBlockThatDidNotMoveIsAtRestThroughTheGap) {
  // Hidden for frames 5..9 and seen again where it was: by default the gap
  // is filled (recognition then sees a block at rest, not a hidden one).
  std::vector<double> z(20, 0.03);
  std::vector<bool> seen(20, true);
  for (int i = 5; i < 10; ++i) seen[i] = false;
  StaleGapBridge bridge;
  const auto out = RunThrough(&bridge, Track(z, seen));
  ASSERT_EQ(out.size(), 20u);
  for (int i = 5; i < 10; ++i) {
    EXPECT_FALSE(out[i].blocks[0].stale) << i;
    EXPECT_TRUE(out[i].blocks[0].interpolated) << i;
    EXPECT_DOUBLE_EQ(out[i].blocks[0].position_in_world.z(), 0.03) << i;
  }
  // With a minimum motion the frozen position is kept as it was.
  StaleGapBridgeOptions options;
  options.min_gap_motion_m = 0.005;
  StaleGapBridge keeping(options);
  const auto kept = RunThrough(&keeping, Track(z, seen));
  for (int i = 5; i < 10; ++i) {
    EXPECT_TRUE(kept[i].blocks[0].stale) << i;
    EXPECT_FALSE(kept[i].blocks[0].interpolated) << i;
  }
}

TEST(StaleGapBridge, RefusesBadOptionsNamingTheField) {
  StaleGapBridgeOptions options;
  options.lag_frames = 1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("lag_frames"), std::string::npos);
  EXPECT_THROW(StaleGapBridge{options}, std::invalid_argument);
}

}  // namespace
TEST(StaleGapBridge, SpreadsTheOneCameraDepthErrorBackWhenBothCamerasSeeTheBlockAgain) {
  // Seen by both cameras on the table at frame 0..4, then by one camera for
  // frames 5..14 whose depth the tracker held too near the camera (the
  // block was really set 3 cm farther along the line), then by both again.
  const Eigen::Vector3d truth(0.1, 0.05, 0.03);
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.5, -0.76).normalized();
  std::vector<WorldState> in;
  for (int i = 0; i < 20; ++i) {
    const bool one_camera = i >= 5 && i < 15;
    in.push_back(one_camera ? Sighting(i, truth - 0.03 * line, line)
                            : Sighting(i, truth, Eigen::Vector3d::Zero()));
  }
  StaleGapBridgeOptions options;
  options.lag_frames = 16;
  // The ramp alone: a block that rests where both cameras saw it on the
  // table and whose line meets the table there would otherwise be put on
  // the table outright (PutsABlockSlidUnderOneCameraBackOnTheTable).
  options.slide_margin_m = 1.0;
  StaleGapBridge bridge(options);
  const auto out = RunThrough(&bridge, in);
  ASSERT_EQ(out.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p = out[i].blocks[0].position_in_world;
    if (i < 5 || i >= 15) {
      EXPECT_TRUE(p.isApprox(truth)) << i;  // fused frames are left alone
      continue;
    }
    // Corrected along the line only, by a ramp from the fused frame 4 to
    // the last one-camera frame 14, which gets the whole 3 cm.
    const double moved = (p - (truth - 0.03 * line)).dot(line);
    EXPECT_NEAR(moved, 0.03 * (i - 4) / 10.0, 1e-9) << i;
    EXPECT_NEAR((p - (truth - 0.03 * line) - moved * line).norm(), 0.0, 1e-12) << i;
  }
}

TEST(StaleGapBridge, PutsTheOneCameraDepthCorrectionWhereTheBlockMoved) {
  // One camera only for frames 5..19: the block moves 4 cm across the
  // line in frames 5..8 (1 cm a frame) and then lies still; the fused
  // sighting at frame 20 is 3 cm further along the line. The depth changed
  // while the block moved, so frames 8..19 get all of it and frames 5..7
  // their share of the motion.
  const Eigen::Vector3d line = Eigen::Vector3d(0.0, 0.6, -0.8);
  const Eigen::Vector3d start(0.1, 0.05, 0.03);
  auto at = [&](int i) -> Eigen::Vector3d {
    return start + Eigen::Vector3d(0.01 * std::clamp(i - 4, 0, 4), 0, 0);
  };
  std::vector<WorldState> in;
  for (int i = 0; i < 22; ++i) {
    const bool one_camera = i >= 5 && i < 20;
    in.push_back(one_camera ? Sighting(i, at(i), line)
                            : Sighting(i, at(i) + (i >= 20 ? 0.03 : 0.0) * line, Eigen::Vector3d::Zero()));
  }
  StaleGapBridgeOptions options;
  options.lag_frames = 24;
  StaleGapBridge bridge(options);
  const auto out = RunThrough(&bridge, in);
  ASSERT_EQ(out.size(), 22u);
  const double noise = options.across_line_noise_m;
  for (int i = 5; i < 20; ++i) {
    const double moved = (out[i].blocks[0].position_in_world - at(i)).dot(line);
    const double share = i >= 8 ? 1.0 : (i - 4) * (0.01 - noise) / (4 * (0.01 - noise));
    EXPECT_NEAR(moved, 0.03 * share, 1e-9) << i;
  }
}

TEST(StaleGapBridge, LeavesOneCameraDepthAloneWhenTheBlockMovedAcrossTheLine) {
  // The fused sighting is 5 cm across the last one-camera line: the block
  // moved, and the offset says nothing about the camera's depth.
  const Eigen::Vector3d line = Eigen::Vector3d::UnitY();
  std::vector<WorldState> in;
  for (int i = 0; i < 12; ++i) {
    const bool one_camera = i >= 3 && i < 11;
    in.push_back(Sighting(i, i < 11 ? Eigen::Vector3d(0.1, 0.05, 0.03) : Eigen::Vector3d(0.15, 0.08, 0.03),
                          one_camera ? line : Eigen::Vector3d::Zero()));
  }
  const auto out = RunWithLag(14, in);
  for (int i = 3; i < 11; ++i) {
    EXPECT_TRUE(out[i].blocks[0].position_in_world.isApprox(Eigen::Vector3d(0.1, 0.05, 0.03))) << i;
  }
}

TEST(StaleGapBridge, LiftsAOneCameraPositionOutOfTheTableAlongItsLine) {
  // One camera puts a 6 cm block 1.5 cm into the table: it is moved along
  // that camera's line until it rests on the table.
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.5, -0.76).normalized();
  std::vector<WorldState> in;
  for (int i = 0; i < 5; ++i)
    in.push_back(Sighting(i, Eigen::Vector3d(0.1, 0.05, i == 2 ? 0.015 : 0.03), line));
  const auto out = RunWithLag(3, in);
  const Eigen::Vector3d p = out[2].blocks[0].position_in_world;
  EXPECT_NEAR(p.z(), 0.03, 1e-12);
  const Eigen::Vector3d moved = p - Eigen::Vector3d(0.1, 0.05, 0.015);
  EXPECT_NEAR(moved.cross(line).norm(), 0.0, 1e-12);  // along the line
  EXPECT_TRUE(out[1].blocks[0].position_in_world.isApprox(Eigen::Vector3d(0.1, 0.05, 0.03)));
}

TEST(StaleGapBridge, PutsABlockSlidUnderOneCameraBackOnTheTable) {
  // A 6 cm block rests on the table (both cameras) at x = 0.10, is slid
  // 10 cm along +x while one camera sees it (hidden at frame 9), and rests
  // at x = 0.20 seen by both. The one camera put it 3 cm too near along
  // its line, which rises towards the camera: 2.3 cm up and 1.5 cm off the
  // path, while the line meets the table on the path. It was slid, not
  // lifted: every frame between lies on the table, on the path.
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.5, -0.76).normalized();
  auto truth = [](int i) { return Eigen::Vector3d(0.10 + 0.01 * std::clamp(i - 4, 0, 10), 0.05, 0.03); };
  std::vector<WorldState> in;
  for (int i = 0; i < 20; ++i) {
    const bool one_camera = i >= 5 && i < 15;
    WorldState w = one_camera ? Sighting(i, truth(i) - 0.03 * line, line)
                              : Sighting(i, truth(i), Eigen::Vector3d::Zero());
    if (i == 9) {  // hidden: the tracker holds frame 8's position
      w.blocks[0] = in.back().blocks[0];
      w.blocks[0].stale = true;
      w.blocks[0].seen_by = 0;
      w.blocks[0].single_camera_line.setZero();
    }
    in.push_back(w);
  }
  const auto out = RunWithLag(22, in);
  ASSERT_NO_FATAL_FAILURE(ExpectEveryFrameAt(out, 20, truth, 1e-9));
  EXPECT_TRUE(out[9].blocks[0].interpolated);
}

TEST(StaleGapBridge, LeavesABlockLiftedUnderOneCameraInTheAir) {
  // The same camera sees a block lifted 7 cm and carried 10 cm: it is over
  // the path and its line meets the table 4.6 cm across the path, beyond
  // it: a lift, left as the camera saw it.
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.5, -0.76).normalized();
  auto truth = [](int i) {
    const bool up = i >= 5 && i < 15;
    return Eigen::Vector3d(0.10 + 0.01 * std::clamp(i - 4, 0, 10), 0.05, up ? 0.10 : 0.03);
  };
  std::vector<WorldState> in;
  for (int i = 0; i < 20; ++i) {
    const bool one_camera = i >= 5 && i < 15;
    in.push_back(Sighting(i, truth(i), one_camera ? line : Eigen::Vector3d::Zero()));
  }
  const auto out = RunWithLag(22, in);
  ASSERT_NO_FATAL_FAILURE(ExpectEveryFrameAt(out, 20, truth, 1e-12));
}

TEST(StaleGapBridge, PutsASlideThatComesToRestUnderOneCameraOnTheTable) {
  // A slide as in PutsABlockSlidUnderOneCameraBackOnTheTable (the camera
  // 2.5 cm too near: 1.9 cm up, 1.3 cm off the path) ends at frame 9, and
  // the block lies there, seen by the one camera only, until both see it
  // at frame 20. The depth correction alone would bring the resting
  // frames down onto the path and leave the slide's frames part of the
  // way up; read before it, every frame between lies on the table.
  const Eigen::Vector3d line = Eigen::Vector3d(0.4, 0.5, -0.76).normalized();
  auto truth = [](int i) { return Eigen::Vector3d(0.10 + 0.02 * std::clamp(i - 4, 0, 5), 0.05, 0.03); };
  std::vector<WorldState> in;
  for (int i = 0; i < 24; ++i) {
    const bool one_camera = i >= 5 && i < 20;
    in.push_back(one_camera ? Sighting(i, truth(i) - 0.025 * line, line)
                            : Sighting(i, truth(i), Eigen::Vector3d::Zero()));
  }
  const auto out = RunWithLag(26, in);
  ASSERT_NO_FATAL_FAILURE(ExpectEveryFrameAt(out, 24, truth, 1e-9));
}

}  // namespace heed
