#include "engine/eval/perception_error.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/sim/demonstrator.h"
#include "engine/sim/scene_events.h"
#include "engine/sim/truth_writer.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

// Perception built from the truth with known offsets: each group's figures
// are those offsets, and what is not a current estimate does not count.
TEST(PerceptionError, MeasuresEachGroupAgainstTheDemonstratorsTruth) {
  // Task 1 moves blocks 1 and 4; blocks 2 and 3 are never touched.
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  const Truth truth = MakeTruth(scenario, Demonstrator(scenario));
  PerceptionErrorMeter meter(scenario);
  int held = 0;
  for (const TruthFrame& f : truth.frames) {
    WorldState w;
    w.frame = f.frame;
    w.t_s = f.t_s;
    for (const TruthBlock& b : f.blocks) {
      TrackedBlock t;
      t.id = b.id;
      t.ever_seen = true;
      // 10 mm off in the hand, 2 mm off otherwise.
      t.position_in_world =
          b.position_in_world + Eigen::Vector3d(b.held ? 0.010 : 0.0, 0.0, b.held ? 0.0 : 0.002);
      // Block 3's last position kept on odd frames: not an estimate.
      t.stale = b.id == 3 && f.frame % 2 == 1;
      held += b.held ? 1 : 0;
      w.blocks.push_back(t);
    }
    meter.Add(w);
  }
  // A frame past the end and a block the desk does not have are left out.
  WorldState past;
  past.frame = static_cast<int>(truth.frames.size());
  TrackedBlock far;
  far.id = 1;
  far.ever_seen = true;
  far.position_in_world = Eigen::Vector3d(5, 5, 5);
  past.blocks.push_back(far);
  meter.Add(past);
  WorldState unknown;
  unknown.frame = 0;
  far.id = 99;
  unknown.blocks.push_back(far);
  meter.Add(unknown);

  const PerceptionError e = meter.Result();
  const int n = static_cast<int>(truth.frames.size());
  ASSERT_GT(n, 100);
  ASSERT_GT(held, 0);
  EXPECT_EQ(e.untouched.samples, n + (n + 1) / 2);  // block 2 always, block 3 on even frames
  EXPECT_NEAR(e.untouched.median_mm, 2.0, 1e-6);
  EXPECT_NEAR(e.untouched.max_mm, 2.0, 1e-6);
  EXPECT_EQ(e.moving.samples, held);
  EXPECT_NEAR(e.moving.median_mm, 10.0, 1e-6);
  EXPECT_EQ(e.all.samples, 4 * n - n / 2);
  EXPECT_NEAR(e.all.max_mm, 10.0, 1e-6);
  EXPECT_NEAR(e.current_fraction, (4.0 * n - n / 2) / (4.0 * n), 1e-9);
  const nlohmann::json j = PerceptionErrorToJson(e);
  EXPECT_NEAR(j["untouched"]["median_mm"].get<double>(), 2.0, 1e-6);
  EXPECT_EQ(j["moving"]["samples"].get<int>(), held);
}

// A block never seen yet has no estimate to score; one seen and then lost
// counts against the current fraction.
TEST(PerceptionError, ABlockNotYetSeenIsNotScoredAndALostOneLowersTheCurrentFraction) {
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  PerceptionErrorMeter meter(scenario);
  for (int frame = 0; frame < 4; ++frame) {
    WorldState w;
    w.frame = frame;
    TrackedBlock b;
    b.id = 2;
    b.ever_seen = frame >= 1;  // first seen in frame 1
    b.stale = frame == 3;      // lost in frame 3
    w.blocks.push_back(b);
    meter.Add(w);
  }
  const PerceptionError e = meter.Result();
  EXPECT_EQ(e.all.samples, 2);
  EXPECT_NEAR(e.current_fraction, 2.0 / 3.0, 1e-9);
  EXPECT_EQ(PerceptionErrorMeter(scenario).Result().all.samples, 0);
}

// A knocked camera: when perception saw it move and re-registered it, and
// the untouched blocks outside the knock and the second after it.
TEST(PerceptionError, AKnockIsTimedAndTheSecondAfterItLeftOutOfTheSettledFigure) {
  const Scenario scenario = testing::LoadScenarioOrThrow(
      std::string(HEED_RESOURCE_DIR) + "/devset-webcam/task1-careful-r1-webcam-all-bump-left.json");
  const Demonstrator demonstrator(scenario);
  const Truth truth = MakeTruth(scenario, demonstrator);
  const SceneEvents events(scenario, demonstrator.step_timings().front().begin_s);
  ASSERT_EQ(events.windows().size(), 1u);
  const SceneEvents::Window knock = events.windows()[0];
  ASSERT_EQ(knock.camera, 0);
  PerceptionErrorMeter meter(scenario);
  bool reregistered = false;
  for (const TruthFrame& f : truth.frames) {
    WorldState w;
    w.frame = f.frame;
    w.t_s = f.t_s;
    // Seen moving 0.2 s into the knock, re-registered 0.3 s after it; the
    // blocks 30 mm off meanwhile, 2 mm otherwise.
    const bool moving = f.t_s >= knock.begin_s + 0.2 && f.t_s < knock.end_s + 0.3;
    w.camera_moving[0] = moving;
    if (!moving && !reregistered && f.t_s >= knock.end_s + 0.3) {
      w.camera_reregistered[0] = true;
      reregistered = true;
    }
    for (const TruthBlock& b : f.blocks) {
      TrackedBlock t;
      t.id = b.id;
      t.ever_seen = true;
      t.position_in_world = b.position_in_world + Eigen::Vector3d(0, moving ? 0.030 : 0.002, 0);
      w.blocks.push_back(t);
    }
    meter.Add(w);
  }
  const PerceptionError e = meter.Result();
  ASSERT_EQ(e.knocks.size(), 1u);
  const double frame_s = 1.0 / scenario.fps;
  EXPECT_NEAR(e.knocks[0].seen_moving_s, knock.begin_s + 0.2, frame_s);
  EXPECT_NEAR(e.knocks[0].reregistered_s, knock.end_s + 0.3, frame_s);
  EXPECT_NEAR(e.untouched.max_mm, 30.0, 1e-6);
  EXPECT_NEAR(e.untouched_outside_knocks.max_mm, 2.0, 1e-6);
  EXPECT_LT(e.untouched_outside_knocks.samples, e.untouched.samples);
  const nlohmann::json j = PerceptionErrorToJson(e);
  EXPECT_NEAR(j["knocks"][0]["reregistered_s"].get<double>(), knock.end_s + 0.3, frame_s);
  // Without a knock the JSON has neither.
  EXPECT_FALSE(PerceptionErrorToJson(PerceptionError{}).contains("knocks"));
}

}  // namespace
}  // namespace heed
