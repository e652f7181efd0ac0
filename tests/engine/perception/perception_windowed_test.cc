// Windowed tag detection (issue 11) against the whole-frame search on the
// same rendered frames: the development set's hardest lowering (task2-fast-r3
// lifts block 3 by 4.3 cm, carries it and lowers it fast), which the first
// windowed build lost. Both runs see only the pixels; nothing here reads
// simulator truth.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/perception/perception.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

struct Sighting {
  bool seen = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

TEST(PerceptionWindowed, FollowsAFastLiftAndLoweringAsTheWholeFrameSearchDoes) {
  const std::string path = std::string(HEED_RESOURCE_DIR) + "/devset/task2-fast-r3.json";
  ScenarioLoadResult loaded = LoadScenarioFile(path);
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  Scenario scenario = loaded.scenario;
  // Only block 3's move: grasp, lift, carry, lower, release (script[3..7]).
  ASSERT_GE(scenario.script.size(), 8u);
  ASSERT_EQ(scenario.script[3].kind, StepSpec::Kind::kGrasp);
  ASSERT_EQ(scenario.script[3].block, 3);
  ASSERT_EQ(scenario.script[7].kind, StepSpec::Kind::kRelease);
  scenario.script = std::vector<StepSpec>(scenario.script.begin() + 3, scenario.script.begin() + 8);
  constexpr int kMovedBlock = 3;

  PerceptionOptions whole_options;
  whole_options.windowed_detection = false;
  whole_options.parallel_cameras = false;
  PerceptionOptions windowed_options;
  windowed_options.windowed_detection = true;
  windowed_options.parallel_cameras = false;
  const DeskLayout layout = DeskLayoutFromScenario(scenario);
  Perception whole(layout, whole_options);
  Perception windowed(layout, windowed_options);

  SimulatorSource source(scenario);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  StereoFrame frame;
  int frames = 0, full_passes = 0, rechecks = 0;
  int whole_seen = 0, missed_by_windowed = 0;  // block-frames
  double worst_gap_m = 0;
  double whole_top_z = -1, windowed_top_z = -1;
  std::vector<std::string> misses;
  while (source.Next(&frame)) {
    const WorldState a = whole.Process(frame);
    const WorldState b = windowed.Process(frame);
    for (int c = 0; c < 2; ++c) {
      full_passes += windowed.diagnostics().full_frame[c];
      rechecks += windowed.diagnostics().lost_recheck[c];
    }
    ASSERT_EQ(a.blocks.size(), b.blocks.size());
    for (size_t i = 0; i < a.blocks.size(); ++i) {
      const TrackedBlock& x = a.blocks[i];
      const TrackedBlock& y = b.blocks[i];
      if (x.id == kMovedBlock && !x.stale) whole_top_z = std::max(whole_top_z, x.position_in_world.z());
      if (y.id == kMovedBlock && !y.stale) windowed_top_z = std::max(windowed_top_z, y.position_in_world.z());
      if (x.stale) continue;
      ++whole_seen;
      if (y.stale) {
        ++missed_by_windowed;
        misses.push_back("frame " + std::to_string(frame.index) + " block " + std::to_string(x.id));
        continue;
      }
      // Fused positions only: a one-camera depth depends on the track's
      // history (BlockTrackerOptions::max_depth_jump_m), which the two runs
      // need not share to the millimetre.
      if (x.seen_by == 2 && y.seen_by == 2) {
        worst_gap_m = std::max(worst_gap_m, (x.position_in_world - y.position_in_world).norm());
      }
    }
    ++frames;
  }
  EXPECT_TRUE(source.status().ended()) << source.status().message;
  std::printf(
      "[ windowed ] %d frames, %d whole-frame searches of %d camera-frames (%d after a loss); "
      "block-frames seen by the whole-frame search %d, missed by the windowed %d; "
      "largest fused position difference %.2f mm; block %d highest %.1f / %.1f mm\n",
      frames, full_passes, 2 * frames, rechecks, whole_seen, missed_by_windowed, worst_gap_m * 1e3,
      kMovedBlock, whole_top_z * 1e3, windowed_top_z * 1e3);
  ASSERT_GT(frames, 30);
  // It is windowed: most camera-frames search only the windows.
  EXPECT_LT(full_passes, frames);
  // And it loses (almost) nothing the whole frame finds, in the same frame:
  // the windows' own thresholding differs a little from the whole frame's,
  // so a blurred tag can be found by one and not the other. When this was
  // written: 1 block-frame of 1495 missed, block 3's highest point equal;
  // the first windowed build (windows at the last box, whole frame 3
  // frames after a loss) missed 4 and saw block 3 4.1 mm lower.
  EXPECT_LE(missed_by_windowed, whole_seen / 500) << "first: " << (misses.empty() ? "" : misses.front());
  EXPECT_LT(worst_gap_m, 0.005);
  // The lift itself is seen: block 3 (57 mm, centre at 28.5 mm at rest)
  // rises by about the 43 mm of the script in both runs.
  EXPECT_GT(whole_top_z, 0.0285 + 0.03);
  EXPECT_NEAR(windowed_top_z, whole_top_z, 0.002);
}

// A still desk: every block is found in its window, so the periodic pass
// searches only the table markers' windows, and the camera pose it
// re-estimates is the one a whole-frame periodic pass gives.
TEST(PerceptionWindowed, ThePeriodicPassOverAStillDeskSearchesOnlyTheMarkersWindows) {
  const std::string path = std::string(HEED_RESOURCE_DIR) + "/devset/task2-fast-r3.json";
  ScenarioLoadResult loaded = LoadScenarioFile(path);
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  Scenario scenario = loaded.scenario;
  StepSpec pause;
  pause.kind = StepSpec::Kind::kPause;
  pause.value = 2.0;
  scenario.script = {pause};

  PerceptionOptions marker_options;
  marker_options.parallel_cameras = false;
  PerceptionOptions whole_options = marker_options;
  whole_options.marker_windows = false;
  const DeskLayout layout = DeskLayoutFromScenario(scenario);
  Perception with_markers(layout, marker_options);
  Perception whole(layout, whole_options);

  SimulatorSource source(scenario);
  ASSERT_TRUE(source.status().streaming()) << source.status().message;
  StereoFrame frame;
  std::map<TagSearch, int> searches;
  int frames = 0, pose_updates = 0;
  double worst_translation_m = 0;
  while (source.Next(&frame)) {
    with_markers.Process(frame);
    whole.Process(frame);
    for (int c = 0; c < 2; ++c) {
      const PerceptionDiagnostics& d = with_markers.diagnostics();
      ++searches[d.tag_search[c]];
      // Both searched the markers on the same frames (the same cadence).
      EXPECT_EQ(d.markers_searched[c], whole.diagnostics().markers_searched[c]) << "frame " << frame.index;
      if (d.tag_search[c] == TagSearch::kWindowsAndMarkers && d.registration[c].ok()) ++pose_updates;
      ASSERT_TRUE(with_markers.camera_from_world(c) && whole.camera_from_world(c));
      const Eigen::Vector3d a = with_markers.camera_from_world(c)->translation();
      const Eigen::Vector3d b = whole.camera_from_world(c)->translation();
      worst_translation_m = std::max(worst_translation_m, (a - b).norm());
    }
    ++frames;
  }
  ASSERT_GT(frames, 40);
  // After the first frame (the whole frame: no pose yet) only windows.
  EXPECT_EQ(searches[TagSearch::kWholePeriodic], 0);
  EXPECT_EQ(searches[TagSearch::kWholeNoWindows], 2);
  EXPECT_GE(searches[TagSearch::kWindowsAndMarkers], 2 * (frames / 10) - 2);
  EXPECT_GE(pose_updates, searches[TagSearch::kWindowsAndMarkers] - 2);
  // The markers' windows are on the tile grid: the same corners, the same pose.
  EXPECT_LT(worst_translation_m, 1e-6);
}

}  // namespace
}  // namespace heed
