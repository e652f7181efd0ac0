#include "engine/relevance/relevance_tracker.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/engine/relevance/relevance_test_util.h"

namespace heed {
namespace {

using testing::BlockAt;
using testing::Map;
using testing::Maps;
using testing::World;

bool Contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

// Eq. (1) read literally (every frame's I_m / S credited: no persistence
// or displacement rule, TrvIntegrator), with the attribution rule.
RelevanceOptions LiteralForm() {
  RelevanceOptions options;
  options.persist_s = 0;
  options.confirm_by_displacement = false;
  return options;
}

// Eq. (1) alone: the attribution rule (a block seen standing still gains
// nothing) is off too, so still test blocks see the full saliency.
RelevanceOptions Eq1Options() {
  RelevanceOptions options = LiteralForm();
  options.attribute_to_moving_blocks = false;
  return options;
}

TEST(RelevanceTracker, FullSaliencyRaisesTrvByAlphaPerFrame) {
  RelevanceTracker tracker(Eq1Options());
  RelevanceFrame out;
  for (int frame = 0; frame < 20; ++frame) {
    out = tracker.Update(World(frame, {BlockAt(1, 100, 100)}), Maps(1.0f));
    // Eq. (1) with I_m / S = 1: alpha - gamma per frame.
    EXPECT_NEAR(out.trv.at(1), (frame + 1) * (10.0 - 0.02), 1e-6);
  }
  EXPECT_TRUE(Contains(out.relevant, 1));
}

TEST(RelevanceTracker, DecaysByGammaExactlyAndNeverBelowZero) {
  RelevanceTracker tracker(Eq1Options());
  tracker.Update(World(0, {BlockAt(1, 100, 100)}), Maps(0.01f));  // +0.1 - 0.02
  double previous = tracker.Update(World(1, {BlockAt(1, 100, 100)}), Maps(0.01f)).trv.at(1);
  EXPECT_NEAR(previous, 2 * 0.08, 1e-6);
  for (int frame = 2; frame < 20; ++frame) {
    const double trv = tracker.Update(World(frame, {BlockAt(1, 100, 100)}), Maps(0.0f)).trv.at(1);
    EXPECT_NEAR(trv, std::max(0.0, previous - 0.02), 1e-12) << "frame " << frame;
    EXPECT_GE(trv, 0.0);
    previous = trv;
  }
  EXPECT_EQ(previous, 0.0);
}

TEST(RelevanceTracker, UsesTheMeanSaliencyOverTheHull) {
  // Uniform saliency 0.5 around the block: I_m / S = 0.5 exactly.
  RelevanceTracker tracker(Eq1Options());
  RelevanceFrame out = tracker.Update(World(0, {BlockAt(1, 100, 100)}), Maps(0.5f));
  EXPECT_NEAR(out.trv.at(1), 10.0 * 0.5 - 0.02, 1e-6);
  EXPECT_NEAR(tracker.last_mean_saliency().at(1), 0.5, 1e-6);
  // Saliency 1 over the left half of the square only: about half.
  cv::Mat map = Map(0.0f);
  map(cv::Rect(90, 90, 20, 40)).setTo(1.0f);
  RelevanceTracker half;
  half.Update(World(0, {BlockAt(1, 100, 100)}), {map, map});
  EXPECT_NEAR(half.last_mean_saliency().at(1), 0.5, 0.05);
  // Saliency next to the block does not count.
  cv::Mat beside = Map(0.0f);
  beside(cv::Rect(130, 100, 40, 40)).setTo(1.0f);
  RelevanceTracker other;
  EXPECT_EQ(other.Update(World(0, {BlockAt(1, 100, 100)}), {beside, beside}).trv.at(1), 0.0);
}

TEST(RelevanceTracker, CombinesCamerasByMeanOrMax) {
  const std::array<cv::Mat, 2> one_camera{Map(1.0f), Map(0.0f)};
  RelevanceTracker mean_tracker(Eq1Options());
  EXPECT_NEAR(mean_tracker.Update(World(0, {BlockAt(1, 100, 100)}), one_camera).trv.at(1), 5.0 - 0.02, 1e-6);
  RelevanceOptions options = Eq1Options();
  options.camera_combination = CameraCombination::kMax;
  RelevanceTracker max_tracker(options);
  EXPECT_NEAR(max_tracker.Update(World(0, {BlockAt(1, 100, 100)}), one_camera).trv.at(1), 10.0 - 0.02, 1e-6);
  // A camera whose hull is empty (pose unknown) or whose map is missing is
  // left out of the mean, not counted as zero.
  TrackedBlock block = BlockAt(1, 100, 100);
  block.image_hull[1].clear();
  RelevanceTracker tracker(Eq1Options());
  EXPECT_NEAR(tracker.Update(World(0, {block}), Maps(1.0f)).trv.at(1), 10.0 - 0.02, 1e-6);
  RelevanceTracker no_map(Eq1Options());
  EXPECT_NEAR(no_map.Update(World(0, {BlockAt(1, 100, 100)}), {Map(1.0f), cv::Mat()}).trv.at(1), 10.0 - 0.02,
              1e-6);
}

TEST(RelevanceTracker, RegionMostlyOutsideTheImageIsIgnored) {
  // 20x20 block with only 5x20 inside camera 0's image: camera 0 is left out.
  TrackedBlock block = BlockAt(1, 100, 100);
  block.image_hull[0] = testing::SquareHull(testing::kWidth - 5, 100, 20);
  const std::array<cv::Mat, 2> maps{Map(1.0f), Map(0.0f)};
  RelevanceTracker tracker;
  EXPECT_EQ(tracker.Update(World(0, {block}), maps).trv.at(1), 0.0);
  // Entirely outside both: no contribution, no crash.
  block.image_hull[1] = testing::SquareHull(-100, -100, 20);
  EXPECT_EQ(tracker.Update(World(1, {block}), Maps(1.0f)).trv.at(1), 0.0);
}

TEST(RelevanceTracker, SaliencyOverABlockSeenStandingStillIsNotItsOwn) {
  // Three blocks under full saliency for a second: 1 is seen and still (the
  // arm passes over it), 2 is hidden (held in the hand), 3 is seen moving
  // 1 cm per frame.
  RelevanceTracker tracker(LiteralForm());
  RelevanceFrame out;
  for (int frame = 0; frame < 30; ++frame) {
    TrackedBlock still = BlockAt(1, 10, 10);
    TrackedBlock hidden = BlockAt(2, 100, 100);
    hidden.stale = true;
    hidden.seen_by = 0;
    TrackedBlock moving = BlockAt(3, 200, 100);
    moving.position_in_world.x() = 0.01 * frame;
    out = tracker.Update(World(frame, {still, hidden, moving}), Maps(1.0f));
  }
  // Block 1 gains only until it has been seen still for still_window_s
  // (0.3 s: the first 9 frames, before there is a history to judge by).
  EXPECT_LT(out.trv.at(1), 10 * 10.0);
  EXPECT_NEAR(tracker.last_mean_saliency().at(1), 0.0, 1e-12);
  EXPECT_NEAR(out.trv.at(2), 30 * 9.98, 1e-6);
  EXPECT_NEAR(out.trv.at(3), 30 * 9.98, 1e-6);
  RelevanceOptions off = LiteralForm();
  off.attribute_to_moving_blocks = false;
  RelevanceTracker plain(off);
  for (int frame = 0; frame < 30; ++frame) {
    out = plain.Update(World(frame, {BlockAt(1, 10, 10)}), Maps(1.0f));
  }
  EXPECT_NEAR(out.trv.at(1), 30 * 9.98, 1e-6);
}

TEST(RelevanceTracker, RelevantWhileAboveThreshold) {
  RelevanceOptions options = Eq1Options();
  options.threshold = 15.0;
  RelevanceTracker tracker(options);
  const auto world = [](int frame) { return World(frame, {BlockAt(1, 100, 100), BlockAt(2, 200, 100)}); };
  cv::Mat map = Map(0.0f);
  map(cv::Rect(95, 95, 30, 30)).setTo(1.0f);  // block 1 only
  RelevanceFrame out = tracker.Update(world(0), {map, map});
  EXPECT_TRUE(out.relevant.empty());  // 9.98 < 15
  out = tracker.Update(world(1), {map, map});
  EXPECT_EQ(out.relevant, std::vector<int>({1}));  // 19.96
  // It stays relevant until the decay brings it back under the threshold.
  int frame = 2;
  while (out.trv.at(1) > 15.0) out = tracker.Update(world(frame++), Maps(0.0f));
  EXPECT_TRUE(out.relevant.empty());
  // (19.96 - 15) / 0.02 = 248 frames of decay, give or take rounding.
  EXPECT_NEAR(frame - 2, 248, 1);
  EXPECT_NEAR(tracker.peak_trv().at(1), 19.96, 1e-6);
  EXPECT_EQ(tracker.peak_trv().at(2), 0.0);
}

// Tracked positions of a block that the hand shakes along z at `hz` with
// amplitude `amplitude_m` for `duration_s` after `start_s`, with tracker noise
// and every fourth frame stale (the hand hides it), every third seen by one
// camera only.
WorldState ShakeFrame(int frame, double start_s, double duration_s, double hz, double amplitude_m,
                      std::mt19937* rng) {
  constexpr double kPi = 3.14159265358979323846;
  const double t_s = frame / 30.0;
  std::normal_distribution<double> noise(0.0, 0.002);
  TrackedBlock block = BlockAt(4, 100, 100);
  block.position_in_world = Eigen::Vector3d(-0.1, 0.05, 0.03);
  if (t_s >= start_s && t_s <= start_s + duration_s) {
    block.position_in_world.z() += 0.02 + amplitude_m * std::sin(2 * kPi * hz * (t_s - start_s));
  }
  block.position_in_world += Eigen::Vector3d(noise(*rng), noise(*rng), noise(*rng));
  block.stale = frame % 4 == 3;
  block.seen_by = block.stale ? 0 : (frame % 3 == 0 ? 1 : 2);
  return World(frame, {block});
}

TEST(RelevanceTracker, ShakeRegistersTheBlockInsideTheShake) {
  std::mt19937 rng(42);
  RelevanceTracker tracker;
  const double start_s = 1.0, duration_s = 1.5;
  std::vector<RegistrationEvent> events;
  int shaking_frames = 0;
  int start_frame_seen = -1;
  RelevanceFrame out;
  for (int frame = 0; frame < 150; ++frame) {
    out = tracker.Update(ShakeFrame(frame, start_s, duration_s, 4.0, 0.03, &rng), Maps(0.0f));
    events.insert(events.end(), out.new_registrations.begin(), out.new_registrations.end());
    if (!out.shaking.empty()) {
      ++shaking_frames;
      start_frame_seen = out.shake_start_frame.at(4);
    }
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].block, 4);
  EXPECT_GE(events[0].frame, 30);  // the shake runs from frame 30 to 75
  EXPECT_LE(events[0].frame, 75);
  EXPECT_EQ(tracker.registrations().size(), 1u);
  // Registered: relevant with no saliency at all, for ever.
  EXPECT_EQ(out.registered, std::vector<int>({4}));
  EXPECT_EQ(out.relevant, std::vector<int>({4}));
  // The episode covers most of the shake and ends once the block is still.
  EXPECT_GT(shaking_frames, 30);
  EXPECT_LT(shaking_frames, 75);
  EXPECT_TRUE(out.shaking.empty());
  EXPECT_GE(start_frame_seen, 26);
  EXPECT_LE(start_frame_seen, 40);
}

// A plain carry: lift 6 cm in 0.4 s, pause, carry 25 cm to the left at
// 0.25 m/s with a 1 cm overshoot settled back, pause, lower; tracker noise and
// stale frames as in a shake.
WorldState CarryFrame(int frame, std::mt19937* rng) {
  const double t_s = frame / 30.0;
  std::normal_distribution<double> noise(0.0, 0.002);
  auto ramp = [](double t, double t0, double t1) {
    if (t <= t0) return 0.0;
    if (t >= t1) return 1.0;
    const double u = (t - t0) / (t1 - t0);
    return u * u * (3 - 2 * u);  // smooth start and stop
  };
  Eigen::Vector3d p(0.3, 0.05, 0.03);
  p.z() += 0.06 * ramp(t_s, 0.5, 0.9) - 0.06 * ramp(t_s, 2.6, 3.0);
  p.x() -= 0.26 * ramp(t_s, 1.1, 2.1) - 0.01 * ramp(t_s, 2.1, 2.4);
  TrackedBlock block = BlockAt(3, 100, 100);
  block.position_in_world = p + Eigen::Vector3d(noise(*rng), noise(*rng), noise(*rng));
  block.stale = frame % 4 == 3;
  block.seen_by = block.stale ? 0 : (frame % 3 == 0 ? 1 : 2);
  return World(frame, {block});
}

TEST(RelevanceTracker, PlainCarryNeverRegisters) {
  std::mt19937 rng(7);
  RelevanceTracker tracker;
  for (int frame = 0; frame < 120; ++frame) {
    const RelevanceFrame out = tracker.Update(CarryFrame(frame, &rng), Maps(0.0f));
    EXPECT_TRUE(out.new_registrations.empty()) << "frame " << frame;
    EXPECT_TRUE(out.shaking.empty()) << "frame " << frame;
  }
  EXPECT_TRUE(tracker.registrations().empty());
}

// A block seen by one camera only, whose line of sight runs along `line`:
// at rest, its depth flipping by 3 cm along the line every 3 frames (two tag
// pose solutions), plus a shake of `shake_m` along `shake_direction` from
// frame 30 to 75 at 4 Hz.
WorldState OneCameraFrame(int frame, const Eigen::Vector3d& line, const Eigen::Vector3d& shake_direction,
                          double shake_m) {
  constexpr double kPi = 3.14159265358979323846;
  const double t_s = frame / 30.0;
  TrackedBlock block = BlockAt(6, 100, 100);
  block.seen_by = 1;
  block.single_camera_line = line;
  block.position_in_world =
      Eigen::Vector3d(-0.4, 0.17, 0.03) + ((frame / 3) % 2 == 0 ? 0.015 : -0.015) * line;
  if (frame >= 30 && frame <= 75)
    block.position_in_world += shake_m * std::sin(2 * kPi * 4.0 * t_s) * shake_direction;
  return World(frame, {block});
}

TEST(RelevanceTracker, OneCameraDepthFlipsAreNotAShakeButMotionAcrossTheLineIs) {
  const Eigen::Vector3d line = Eigen::Vector3d(0.0, -0.6, -0.8);
  RelevanceTracker still;
  for (int frame = 0; frame < 120; ++frame) {
    const RelevanceFrame out =
        still.Update(OneCameraFrame(frame, line, Eigen::Vector3d::UnitX(), 0.0), Maps(0.0f));
    EXPECT_TRUE(out.shaking.empty()) << "frame " << frame;
  }
  EXPECT_TRUE(still.registrations().empty());
  // The same depth flips under a real shake across the line of sight.
  RelevanceTracker shaken;
  for (int frame = 0; frame < 120; ++frame) {
    shaken.Update(OneCameraFrame(frame, line, Eigen::Vector3d::UnitX(), 0.03), Maps(0.0f));
  }
  ASSERT_EQ(shaken.registrations().size(), 1u);
  EXPECT_EQ(shaken.registrations()[0].block, 6);
}

TEST(RelevanceTracker, TrvAblationMakesEveryBlockRelevant) {
  RelevanceOptions options;
  options.use_trv = false;
  RelevanceTracker tracker(options);
  const RelevanceFrame out = tracker.Update(World(0, {BlockAt(1, 10, 10), BlockAt(2, 100, 100)}), Maps(0.0f));
  EXPECT_EQ(out.relevant, std::vector<int>({1, 2}));
  EXPECT_EQ(out.trv.at(1), 0.0);  // TRVs are still computed
}

TEST(RelevanceTracker, RegistrationAblationNeverRegisters) {
  RelevanceOptions options;
  options.use_registration = false;
  RelevanceTracker tracker(options);
  std::mt19937 rng(42);
  bool shaking_seen = false;
  for (int frame = 0; frame < 150; ++frame) {
    const RelevanceFrame out = tracker.Update(ShakeFrame(frame, 1.0, 1.5, 4.0, 0.03, &rng), Maps(0.0f));
    EXPECT_TRUE(out.new_registrations.empty());
    EXPECT_TRUE(out.registered.empty());
    EXPECT_TRUE(out.relevant.empty());
    shaking_seen = shaking_seen || !out.shaking.empty();
  }
  EXPECT_TRUE(tracker.registrations().empty());
  EXPECT_TRUE(shaking_seen);  // the gesture is still not an action
}

TEST(RelevanceTracker, UnregisterUndoesARegistration) {
  RelevanceTracker tracker;
  std::mt19937 rng(42);
  for (int frame = 0; frame < 150; ++frame) {
    tracker.Update(ShakeFrame(frame, 1.0, 1.5, 4.0, 0.03, &rng), Maps(0.0f));
  }
  ASSERT_EQ(tracker.registrations().size(), 1u);
  EXPECT_FALSE(tracker.Unregister(7).ok());
  EXPECT_TRUE(tracker.Unregister(4).ok());
  EXPECT_TRUE(tracker.registrations().empty());
  const RelevanceFrame out = tracker.Update(ShakeFrame(150, 1.0, 1.5, 4.0, 0.03, &rng), Maps(0.0f));
  EXPECT_TRUE(out.registered.empty());
  EXPECT_TRUE(out.relevant.empty());
  EXPECT_FALSE(tracker.Unregister(4).ok());
  // A new shake registers it again.
  std::vector<RegistrationEvent> events;
  for (int frame = 151; frame < 300; ++frame) {
    const RelevanceFrame f = tracker.Update(ShakeFrame(frame, 6.0, 1.5, 4.0, 0.03, &rng), Maps(0.0f));
    events.insert(events.end(), f.new_registrations.begin(), f.new_registrations.end());
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_GE(events[0].frame, 180);
}

// A flow field that is `velocity_px` inside the square (x, y, side) and zero
// elsewhere.
cv::Mat FlowWith(cv::Point2f velocity_px, cv::Rect square) {
  cv::Mat flow(testing::kHeight, testing::kWidth, CV_32FC2, cv::Scalar(0, 0));
  flow(square).setTo(cv::Scalar(velocity_px.x, velocity_px.y));
  return flow;
}

TEST(RelevanceTracker, ShakeHiddenByTheHandRegistersFromTheFlow) {
  // The hand covers block 4 for the whole shake: no 3-D sample at all, but
  // the flow over its hull swings +-12 px at 4 Hz in camera 0.
  constexpr double kPi = 3.14159265358979323846;
  RelevanceTracker tracker;
  std::vector<RegistrationEvent> events;
  bool shaking_seen = false;
  for (int frame = 0; frame < 150; ++frame) {
    const double t_s = frame / 30.0;
    TrackedBlock block = BlockAt(4, 100, 100);
    block.stale = frame >= 20;
    block.seen_by = block.stale ? 0 : 2;
    const bool on = t_s >= 1.0 && t_s <= 2.5;
    // Velocity of x = 12 sin(2 pi 4 t): 12 * 2 pi 4 cos(...) px/s.
    const float vx =
        on ? static_cast<float>(12 * 2 * kPi * 4 * std::cos(2 * kPi * 4 * (t_s - 1.0)) / 30.0) : 0.0f;
    const std::array<cv::Mat, 2> flow{FlowWith({vx, 0}, cv::Rect(90, 90, 40, 40)), cv::Mat()};
    const RelevanceFrame out = tracker.Update(World(frame, {block}), Maps(0.0f), flow);
    events.insert(events.end(), out.new_registrations.begin(), out.new_registrations.end());
    shaking_seen = shaking_seen || !out.shaking.empty();
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_GE(events[0].frame, 30);
  EXPECT_LE(events[0].frame, 75);
  EXPECT_TRUE(shaking_seen);
}

TEST(RelevanceTracker, ArmPassingOverABlockInTheFlowDoesNotRegister) {
  // The arm sweeps over block 2 one way, stops, and comes back a second
  // later: two reversals far apart, not a shake.
  RelevanceTracker tracker;
  for (int frame = 0; frame < 150; ++frame) {
    const double t_s = frame / 30.0;
    float vx = 0;
    if (t_s > 1.0 && t_s < 2.0) vx = 6;
    if (t_s > 3.0 && t_s < 4.0) vx = -6;
    const std::array<cv::Mat, 2> flow{FlowWith({vx, 0}, cv::Rect(80, 80, 60, 60)),
                                      FlowWith({vx, 0}, cv::Rect(80, 80, 60, 60))};
    const RelevanceFrame out = tracker.Update(World(frame, {BlockAt(2, 100, 100)}), Maps(0.0f), flow);
    EXPECT_TRUE(out.new_registrations.empty());
    EXPECT_TRUE(out.shaking.empty());
  }
}

TEST(RelevanceOptions, CheckNamesTheField) {
  RelevanceOptions options;
  options.gamma = -1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("gamma"), std::string::npos);
  EXPECT_THROW(RelevanceTracker{options}, std::invalid_argument);
  options = RelevanceOptions();
  options.shake.candidate_reversals = 5;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("candidate_reversals"), std::string::npos);
}

}  // namespace
}  // namespace heed
