// Tracking recorded measurements again (heed eval --replay-dir --retrack):
// with the recording's tracker options the blocks come out as recorded,
// bit for bit; with other options the one-camera frames change. The first
// 240 frames of the shared task-1 example, rendered (a few seconds).
#include <gtest/gtest.h>

#include "engine/pipeline/recorded_retrack.h"
#include "engine/pipeline/review_recognition.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

std::vector<RecordedFrame> RecordedExample(const PipelineOptions& options) {
  const ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  EXPECT_TRUE(loaded.status.ok()) << loaded.status.message();
  std::vector<RecordedFrame> frames;
  RecognizeScenario(loaded.scenario, options, [&](const FrameResult& r) {
    frames.push_back(ToRecordedFrame(r));
    return frames.size() < 240;
  });
  return frames;
}

bool SameBlocks(const std::vector<TrackedBlock>& a, const std::vector<TrackedBlock>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].seen_by != b[i].seen_by || a[i].stale != b[i].stale ||
        a[i].ever_seen != b[i].ever_seen || a[i].position_in_world != b[i].position_in_world ||
        a[i].velocity_mps != b[i].velocity_mps || a[i].single_camera_line != b[i].single_camera_line)
      return false;
  }
  return true;
}

TEST(RecordedRetrack, TheRecordingsOwnTrackerGivesItsBlocksExactlyAndAnotherOneDiffers) {
  const PipelineOptions options;
  const std::vector<RecordedFrame> recorded = RecordedExample(options);
  ASSERT_EQ(recorded.size(), 240u);
  int one_camera = 0;
  for (const RecordedFrame& f : recorded) {
    for (const BlockMeasurement& m : f.measurements) one_camera += m.seen_by == 1;
  }
  ASSERT_GT(one_camera, 0) << "no one-camera estimate to track differently";

  const std::vector<RecordedFrame> same = RetrackRecorded(recorded, options.perception.tracker);
  ASSERT_EQ(same.size(), recorded.size());
  for (size_t i = 0; i < recorded.size(); ++i) {
    ASSERT_TRUE(SameBlocks(same[i].world.blocks, recorded[i].world.blocks)) << "frame " << i;
    EXPECT_EQ(same[i].world.t_s, recorded[i].world.t_s);
  }

  // Every one-camera estimate taken at its own depth: the frames where a
  // block was seen by one camera (and those after) track differently.
  BlockTrackerOptions raw_depth = options.perception.tracker;
  raw_depth.single_camera_depth_weight = 1;
  raw_depth.max_depth_jump_m = 0;
  const std::vector<RecordedFrame> other = RetrackRecorded(recorded, raw_depth);
  int differing = 0;
  for (size_t i = 0; i < recorded.size(); ++i)
    differing += !SameBlocks(other[i].world.blocks, recorded[i].world.blocks);
  EXPECT_GT(differing, 0);
}

}  // namespace
}  // namespace heed
