// Perception against simulator truth on the two example scenarios. The code
// under test sees only the rendered pixels and the desk layout; truth (the
// demonstrator's block positions, the scenario's camera poses) is read here
// only to score it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/perception/perception.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1) + 0.5)));
  return v[i];
}

struct PoseError {
  double position_m = 0;
  double rotation_deg = 0;
};

PoseError ComparePose(const Rigid3d& estimated_camera_from_world, const Rigid3d& truth_camera_from_world) {
  PoseError e;
  e.position_m =
      (estimated_camera_from_world.inverse().translation() - truth_camera_from_world.inverse().translation())
          .norm();
  const Eigen::AngleAxisd delta(estimated_camera_from_world.linear() *
                                truth_camera_from_world.linear().transpose());
  e.rotation_deg = std::abs(delta.angle()) * 180 / kPi;
  return e;
}

// Runs the whole demonstration once and checks every property the brief
// asks of tracking against truth. One test per scenario keeps each
// demonstration to one render (each test runs in its own process).
void CheckTrackingOnExample(const std::string& name) {
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name + ".json");
  const Demonstrator truth(scenario);
  SimulatorSource source(scenario);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  Perception perception(DeskLayoutFromScenario(scenario));

  std::vector<double> fused_errors, single_errors;
  int frames = 0, held_frames = 0, held_seen = 0, held_stale = 0;
  int seen_counts[3] = {0, 0, 0};
  std::vector<std::string> id_failures;
  PoseError worst_pose;
  StereoFrame frame;
  while (source.Next(&frame)) {
    const WorldState state = perception.Process(frame);
    const DeskState desk = truth.StateAt(frame.index / scenario.fps);
    ASSERT_EQ(state.blocks.size(), scenario.blocks.size());
    for (int c = 0; c < 2; ++c) {
      ASSERT_TRUE(state.camera_pose_valid[c]) << name << " frame " << frame.index << " camera " << c;
      const PoseError e =
          ComparePose(*perception.camera_from_world(c), scenario.cameras[c].CameraFromWorld());
      worst_pose.position_m = std::max(worst_pose.position_m, e.position_m);
      worst_pose.rotation_deg = std::max(worst_pose.rotation_deg, e.rotation_deg);
    }
    for (const TrackedBlock& b : state.blocks) {
      const BlockState* own = nullptr;
      for (const auto& bs : desk.blocks) {
        if (bs.id == b.id) own = &bs;
      }
      ASSERT_NE(own, nullptr);
      ++seen_counts[b.seen_by];
      if (frame.index == 0) {
        EXPECT_EQ(b.seen_by, 2) << name << ": block " << b.id << " not seen by both cameras at the start";
      }
      if (own->held) {
        ++held_frames;
        // Never lost: a held block keeps a position, seen or stale.
        if (!b.ever_seen) id_failures.push_back("held block " + std::to_string(b.id) + " lost");
        held_seen += b.seen_by > 0;
        held_stale += b.stale;
      }
      if (!b.ever_seen || b.stale) continue;
      const double error = (b.position_in_world - own->center_in_world).norm();
      if (b.seen_by == 2) fused_errors.push_back(error);
      if (b.seen_by == 1) single_errors.push_back(error);
      // Never swapped: the tracked position is nearer its own block than
      // any other block's centre.
      for (const auto& other : desk.blocks) {
        if (other.id != b.id && (b.position_in_world - other.center_in_world).norm() < error) {
          id_failures.push_back("frame " + std::to_string(frame.index) + ": block " + std::to_string(b.id) +
                                " is nearer block " + std::to_string(other.id));
        }
      }
    }
    ++frames;
  }
  EXPECT_TRUE(source.status().ended()) << source.status().message;
  EXPECT_EQ(frames, truth.frame_count());

  const double median = Percentile(fused_errors, 0.5);
  const double p95 = Percentile(fused_errors, 0.95);
  std::printf(
      "[ %s ] %d frames; block-frames seen by 2/1/0 cameras: %d/%d/%d\n"
      "  fused error: median %.2f mm, p95 %.2f mm, max %.2f mm (n=%zu)\n"
      "  one-camera error: median %.2f mm, p95 %.2f mm (n=%zu)\n"
      "  held block-frames %d: seen %d, stale %d; outliers rejected %d\n"
      "  camera pose worst over all frames: %.2f mm, %.3f deg\n",
      name.c_str(), frames, seen_counts[2], seen_counts[1], seen_counts[0], median * 1e3, p95 * 1e3,
      Percentile(fused_errors, 1.0) * 1e3, fused_errors.size(), Percentile(single_errors, 0.5) * 1e3,
      Percentile(single_errors, 0.95) * 1e3, single_errors.size(), held_frames, held_seen, held_stale,
      perception.tracker().rejected_count(), worst_pose.position_m * 1e3, worst_pose.rotation_deg);

  ASSERT_FALSE(fused_errors.empty());
  EXPECT_LE(median, 0.003);
  EXPECT_LE(p95, 0.010);
  EXPECT_GT(held_frames, 0) << "the demonstration holds no block: nothing checked the occluded case";
  EXPECT_TRUE(id_failures.empty()) << id_failures.size() << " failures, first: " << id_failures.front();
  EXPECT_LE(worst_pose.position_m, 0.005);
  EXPECT_LE(worst_pose.rotation_deg, 0.5);
}

TEST(PerceptionOnScenario, Task1ExampleTracksEveryBlockAgainstTruth) {
  CheckTrackingOnExample("task1-example");
}

TEST(PerceptionOnScenario, Task2ExampleTracksEveryBlockAgainstTruth) {
  CheckTrackingOnExample("task2-example");
}

}  // namespace
}  // namespace heed
