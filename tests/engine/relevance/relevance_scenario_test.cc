// Saliency and relevance on the two example scenarios, from rendered pixels
// through perception (the stages the pipeline will wire). The code under
// test sees only pixels and the desk layout; simulator truth (which block the
// hand holds) is read here only to score it.
//
// Measurement hook: with HEED_RELEVANCE_TRACE=<folder> set, each run writes
// <folder>/<scenario>-trv.csv (frame, block, trv, mean saliency, held,
// seen_by, stale) for choosing RelevanceOptions::threshold.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/perception/perception.h"
#include "engine/relevance/relevance_tracker.h"
#include "engine/saliency/motion_saliency.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

// A grasped block must be relevant this soon after it starts to move: 3 s
// at 30 fps. Heed's TRV form (RelevanceOptions::persist_s, 1 s) credits a
// run of motion once it has lasted that long and moved the block, so the
// TRV crosses the threshold about 2 s after the first motion (task1-example:
// 65 and 68 frames), far inside the 10 s the recogniser looks ahead; eq. (1)
// read literally crossed it within 0.5 s.
constexpr int kRelevantWithinFrames = 90;

struct RunSummary {
  std::map<int, int> first_held_frame;   // truth
  std::map<int, int> first_moved_frame;  // truth: 1 cm from where it started
  std::map<int, int> first_relevant_frame;
  std::map<int, double> peak_trv;
  std::vector<RegistrationEvent> registrations;
  std::set<int> ever_relevant;
  std::map<int, std::pair<int, int>> held_span;  // first and last held frame
  // Per block, (TRV, the frame's combined mean saliency I_m / S) of every
  // frame: the tail shows the decay after the last put-down.
  std::map<int, std::vector<std::pair<double, double>>> trv_and_saliency;
};

RunSummary RunScenario(const std::string& name) {
  RunSummary summary;
  const std::string path = std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name + ".json";
  const ScenarioLoadResult loaded = LoadScenarioFile(path);
  EXPECT_TRUE(loaded.status.ok()) << loaded.status.message();
  if (!loaded.status.ok()) return summary;
  const Scenario& scenario = loaded.scenario;
  const Demonstrator truth(scenario);
  SimulatorSource source(scenario);
  EXPECT_TRUE(source.status().streaming()) << source.status().message;
  Perception perception(DeskLayoutFromScenario(scenario));
  std::array<MotionSaliency, 2> saliency;
  RelevanceTracker relevance;

  std::ofstream trace;
  if (const char* folder = std::getenv("HEED_RELEVANCE_TRACE")) {
    trace.open(std::string(folder) + "/" + name + "-trv.csv");
    trace << "frame,block,trv,mean_saliency,held,seen_by,stale,x,y,z,shaking\n";
  }
  StereoFrame frame;
  DeskState initial;
  while (source.Next(&frame)) {
    const WorldState world = perception.Process(frame);
    std::array<cv::Mat, 2> maps, flows;
    for (int c = 0; c < 2; ++c) {
      const SaliencyResult result = saliency[c].Process(frame.image[c]);
      EXPECT_TRUE(result.status.ok()) << result.status.message();
      maps[c] = result.saliency;
      flows[c] = saliency[c].flow();
    }
    const RelevanceFrame out = relevance.Update(world, maps, flows);
    summary.registrations.insert(summary.registrations.end(), out.new_registrations.begin(),
                                 out.new_registrations.end());
    for (int id : out.relevant) {
      summary.ever_relevant.insert(id);
      summary.first_relevant_frame.emplace(id, frame.index);
    }
    for (const auto& [id, trv] : out.trv) {
      summary.trv_and_saliency[id].emplace_back(trv, relevance.last_mean_saliency().at(id));
    }
    const DeskState desk = truth.StateAt(frame.index / scenario.fps);
    if (frame.index == 0) initial = desk;
    for (size_t i = 0; i < desk.blocks.size(); ++i) {
      const BlockState& b = desk.blocks[i];
      if ((b.center_in_world - initial.blocks[i].center_in_world).norm() > 0.01) {
        summary.first_moved_frame.emplace(b.id, frame.index);
      }
    }
    for (const BlockState& b : desk.blocks) {
      if (b.held) {
        summary.first_held_frame.emplace(b.id, frame.index);
        auto span = summary.held_span.emplace(b.id, std::make_pair(frame.index, frame.index)).first;
        span->second.second = frame.index;
      }
    }
    if (trace.is_open()) {
      for (const TrackedBlock& b : world.blocks) {
        const BlockState* own = nullptr;
        for (const BlockState& s : desk.blocks) {
          if (s.id == b.id) own = &s;
        }
        trace << frame.index << ',' << b.id << ',' << out.trv.at(b.id) << ','
              << relevance.last_mean_saliency().at(b.id) << ',' << (own && own->held) << ',' << b.seen_by
              << ',' << b.stale << ',' << b.position_in_world.x() << ',' << b.position_in_world.y() << ','
              << b.position_in_world.z() << ',' << std::count(out.shaking.begin(), out.shaking.end(), b.id)
              << '\n';
      }
    }
  }
  summary.peak_trv = relevance.peak_trv();
  for (const auto& [id, peak] : summary.peak_trv) {
    const auto frame_or = [](const std::map<int, int>& m, int key) { return m.count(key) ? m.at(key) : -1; };
    std::printf("[ %s ] block %d: peak TRV %.1f, first held %d, first moved %d, first relevant %d\n",
                name.c_str(), id, peak, frame_or(summary.first_held_frame, id),
                frame_or(summary.first_moved_frame, id), frame_or(summary.first_relevant_frame, id));
  }
  for (const auto& e : summary.registrations) {
    std::printf("[ %s ] registered block %d at frame %d\n", name.c_str(), e.block, e.frame);
  }
  return summary;
}

void CheckGraspedRelevantUntouchedNot(const RunSummary& run, const std::set<int>& shaken_only) {
  for (const auto& [id, peak] : run.peak_trv) {
    const bool held = run.first_held_frame.count(id) > 0;
    if (held && shaken_only.count(id) == 0) {
      ASSERT_TRUE(run.first_relevant_frame.count(id)) << "grasped block " << id << " never relevant";
      ASSERT_TRUE(run.first_moved_frame.count(id)) << "grasped block " << id << " never moved";
      EXPECT_LE(run.first_relevant_frame.at(id), run.first_moved_frame.at(id) + kRelevantWithinFrames)
          << "block " << id;
    }
    if (!held) {
      EXPECT_EQ(run.ever_relevant.count(id), 0u)
          << "untouched block " << id << " became relevant (peak TRV " << peak << ")";
    }
  }
}

// After its last put-down a block's TRV falls by gamma a frame (eq. 1): in
// the demonstration's still tail (the hand gone), every frame whose region
// got no saliency lowers the TRV of each grasped block by exactly gamma.
void ExpectTrvDecaysAtGammaInTheTail(const RunSummary& run, const std::vector<int>& grasped) {
  const double gamma = RelevanceOptions().gamma;
  constexpr size_t kTailFrames = 20;
  for (int id : grasped) {
    ASSERT_TRUE(run.trv_and_saliency.count(id));
    const auto& series = run.trv_and_saliency.at(id);
    ASSERT_GT(series.size(), kTailFrames);
    int decaying_steps = 0;
    for (size_t k = series.size() - kTailFrames; k < series.size(); ++k) {
      const double drop = series[k - 1].first - series[k].first;
      if (series[k].second == 0.0 && series[k - 1].first > gamma) {
        EXPECT_NEAR(drop, gamma, 1e-9) << "block " << id << ", frame " << k;
        ++decaying_steps;
      }
    }
    EXPECT_GE(decaying_steps, 15) << "block " << id << ": the tail is not still";
  }
}

TEST(RelevanceOnScenario, Task1GraspedBlocksRelevantUntouchedNotNothingRegistered) {
  const RunSummary run = RunScenario("task1-example");
  CheckGraspedRelevantUntouchedNot(run, {});
  EXPECT_TRUE(run.registrations.empty());
  ExpectTrvDecaysAtGammaInTheTail(run, {1, 4});
}

TEST(RelevanceOnScenario, Task2RegistersBlock4Only) {
  const RunSummary run = RunScenario("task2-example");
  CheckGraspedRelevantUntouchedNot(run, {4});
  ASSERT_EQ(run.registrations.size(), 1u);
  EXPECT_EQ(run.registrations[0].block, 4);
  // Recognised while the hand holds block 4 (the shake).
  ASSERT_TRUE(run.held_span.count(4));
  EXPECT_GE(run.registrations[0].frame, run.held_span.at(4).first);
  EXPECT_LE(run.registrations[0].frame, run.held_span.at(4).second);
  ExpectTrvDecaysAtGammaInTheTail(run, {1, 3, 4});
}

}  // namespace
}  // namespace heed
