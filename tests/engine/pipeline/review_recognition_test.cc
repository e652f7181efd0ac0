#include "engine/pipeline/review_recognition.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/pipeline/recorded_replay.h"
#include "engine/relevance/relevance_tracker.h"
#include "tests/engine/hammer/synthetic_demo.h"

namespace heed {
namespace {

using synthetic::SyntheticDemo;

std::vector<RecordedFrame> Recorded(const std::vector<synthetic::DemoFrame>& demo) {
  std::vector<RecordedFrame> out;
  for (const auto& f : demo) {
    RecordedFrame r;
    r.world = f.world;
    r.relevance = f.relevance;
    out.push_back(r);
  }
  return out;
}

// The hand-made frames with their TRVs computed by the real relevance
// stage (eq. 1): each block gets a square image region in two small
// "cameras" and a uniform saliency over every block's region, so the
// tracker's own attribution rule decides who gains (blocks seen standing
// still gain nothing). Registrations and shakes stay the demo's.
std::vector<RecordedFrame> WithRealTrv(const std::vector<synthetic::DemoFrame>& demo) {
  RelevanceTracker tracker;
  std::vector<RecordedFrame> out;
  for (const auto& f : demo) {
    RecordedFrame r;
    r.world = f.world;
    std::array<cv::Mat, 2> maps = {cv::Mat::zeros(240, 320, CV_32F), cv::Mat::zeros(240, 320, CV_32F)};
    for (TrackedBlock& b : r.world.blocks) {
      for (int c = 0; c < 2; ++c) {
        const float u = 160 + 200 * static_cast<float>(b.position_in_world.x()) + 10 * c;
        const float v = 120 - 200 * static_cast<float>(b.position_in_world.y()) -
                        100 * static_cast<float>(b.position_in_world.z());
        b.image_hull[c] = {{u - 6, v - 6}, {u + 6, v - 6}, {u + 6, v + 6}, {u - 6, v + 6}};
        std::vector<cv::Point> poly;
        for (const auto& p : b.image_hull[c]) poly.emplace_back(cvRound(p.x), cvRound(p.y));
        cv::fillConvexPoly(maps[c], poly, cv::Scalar(0.6));
      }
    }
    const RelevanceFrame computed = tracker.Update(r.world, maps);
    r.relevance = f.relevance;
    r.relevance.trv = computed.trv;
    r.relevance.stimulus = computed.stimulus;
    r.relevance.relevant = RelevantBlocks(r.relevance.trv, r.relevance.registered, RelevanceOptions());
    out.push_back(r);
  }
  return out;
}

// True when an action of the script moves `block` (names it first).
bool Moves(const RecognitionSummary& s, int block) {
  for (const RecognizedAction& a : s.actions) {
    if (!a.args.empty() && a.args.front() == block) return true;
  }
  return false;
}

bool Mentions(const RecognitionSummary& s, int block) {
  for (const RecognizedAction& a : s.actions) {
    if (std::find(a.args.begin(), a.args.end(), block) != a.args.end()) return true;
  }
  return false;
}

SyntheticDemo Task1() {
  SyntheticDemo demo({{4, {-0.3, 0.05}}, {2, {-0.09, 0.05}}, {3, {0.08, 0.05}}, {1, {0.15, 0.05}}});
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4);
  demo.Lower();
  demo.Release();
  demo.Grasp(4);
  demo.Lift(0.1);
  demo.CarryRightOf(1);
  demo.Lower();
  demo.Release();
  demo.Still(1.0);
  return demo;
}

TEST(RecognizeAgain, WithTheRecordingsOptionsItReproducesTheRecordedRecognitionExactly) {
  const std::vector<RecordedFrame> frames = WithRealTrv(Task1().Render(3));
  const PipelineOptions options;
  // The TRVs recomputed from the recorded stimulus are the recorded ones,
  // bit for bit.
  const std::vector<RecordedFrame> again = ApplyRelevanceChanges(frames, options.relevance, {});
  ASSERT_EQ(again.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(again[i].relevance.trv, frames[i].relevance.trv) << "frame " << i;
    ASSERT_EQ(again[i].relevance.relevant, frames[i].relevance.relevant) << "frame " << i;
  }
  const RecognitionSummary recorded = RecognizeRecorded(frames, options);
  const RecognitionSummary decided = RecognizeAgain(frames, options, {});
  ASSERT_FALSE(recorded.actions.empty());
  ASSERT_EQ(decided.actions.size(), recorded.actions.size());
  for (size_t i = 0; i < recorded.actions.size(); ++i) {
    const RecognizedAction& a = recorded.actions[i];
    const RecognizedAction& b = decided.actions[i];
    EXPECT_EQ(b.ToString(), a.ToString());
    EXPECT_EQ(b.begin_frame, a.begin_frame);
    EXPECT_EQ(b.end_frame, a.end_frame);
    EXPECT_EQ(b.lead_frame, a.lead_frame);
    EXPECT_EQ(b.peak_confidence, a.peak_confidence);
    EXPECT_EQ(b.conf_ratio, a.conf_ratio);
    EXPECT_EQ(b.runner_up, a.runner_up);
    EXPECT_EQ(b.margin, a.margin);
  }
  EXPECT_EQ(decided.registered, recorded.registered);
  EXPECT_EQ(decided.frames, recorded.frames);
}

TEST(RecognizeAgain, AThresholdOverABlocksPeakTrvDropsItsActions) {
  const std::vector<RecordedFrame> frames = WithRealTrv(Task1().Render(3));
  std::map<int, double> peak;
  for (const RecordedFrame& f : frames) {
    for (const auto& [id, trv] : f.relevance.trv) peak[id] = std::max(peak[id], trv);
  }
  // Both moved blocks rose over the default threshold; the lower of the
  // two peaks decides which one a higher threshold drops.
  ASSERT_GT(peak[1], 10);
  ASSERT_GT(peak[4], 10);
  const int low = peak[1] < peak[4] ? 1 : 4;
  const int high = low == 1 ? 4 : 1;
  ASSERT_GT(peak[high], peak[low] * 1.01) << "no threshold separates the blocks";
  PipelineOptions options;
  const RecognitionSummary before = RecognizeAgain(frames, options, {});
  ASSERT_TRUE(Moves(before, low));
  options.relevance.threshold = 0.5 * (peak[low] + peak[high]);
  const RecognitionSummary after = RecognizeAgain(frames, options, {});
  // Its own moves go; a place of the other block set down beside it may
  // stay (the set-down credits a reference that is not relevant).
  EXPECT_FALSE(Moves(after, low)) << testing::PrintToString(after.script);
  bool high_moves = false;
  for (const RecognizedAction& a : after.actions) high_moves |= a.args.size() == 1 && a.args[0] == high;
  EXPECT_TRUE(high_moves) << testing::PrintToString(after.script);
}

TEST(RecognizeAgain, AlphaZeroLeavesOnlyRegisteredBlocksRelevant) {
  SyntheticDemo demo = synthetic::Task2Desk();
  synthetic::ScriptTask2(demo);
  const std::vector<RecordedFrame> frames = WithRealTrv(demo.Render(5));
  PipelineOptions options;
  options.relevance.alpha = 0;
  const std::vector<RecordedFrame> again = ApplyRelevanceChanges(frames, options.relevance, {});
  for (const RecordedFrame& f : again) {
    for (const auto& [id, trv] : f.relevance.trv) ASSERT_EQ(trv, 0) << "block " << id;
    ASSERT_EQ(f.relevance.relevant, f.relevance.registered);
  }
  // Block 4 is registered but only shaken: nothing is left to recognise.
  EXPECT_TRUE(RecognizeAgain(frames, options, {}).actions.empty());
  EXPECT_FALSE(RecognizeAgain(frames, PipelineOptions(), {}).actions.empty());
}

// Fig. 5(d): block 1 comes to rest between block 4 (registered by its
// shake) and block 3, nearer the spot left of 3. The registration decides
// the tie; the teacher removing it decides it again, the other way, and
// adding it back restores it.
TEST(RecognizeAgain, RemovingARegistrationDecidesATiedPlaceAgain) {
  SyntheticDemo demo = synthetic::Task2Desk();
  demo.SetAlwaysRelevant({3});
  demo.SetTrv(3, 80);
  demo.SetTrv(4, 15);
  synthetic::ScriptTask2(demo, 0.012);
  const std::vector<RecordedFrame> frames = Recorded(demo.Render(16));
  const PipelineOptions options;
  const RecognitionSummary recorded = RecognizeAgain(frames, options, {});
  ASSERT_FALSE(recorded.script.empty());
  EXPECT_EQ(recorded.script.back(), "placeRightOf(1,4)");
  EXPECT_EQ(recorded.registered, std::vector<int>{4});
  ASSERT_EQ(recorded.registrations.size(), 1u);
  const RegistrationEvent shake = recorded.registrations[0];

  RegistrationOverride removed;
  removed.removed = {4};
  const RecognitionSummary without = RecognizeAgain(frames, options, removed);
  ASSERT_FALSE(without.script.empty());
  EXPECT_EQ(without.script.back(), "placeLeftOf(1,3)");
  EXPECT_TRUE(without.registered.empty());
  // Only the tie changed.
  std::vector<std::string> head(recorded.script.begin(), recorded.script.end() - 1);
  std::vector<std::string> head_without(without.script.begin(), without.script.end() - 1);
  EXPECT_EQ(head_without, head);

  RegistrationOverride moved = removed;
  moved.added = {{4, shake.frame, 0}};
  const RecognitionSummary back = RecognizeAgain(frames, options, moved);
  EXPECT_EQ(back.script, recorded.script);
  EXPECT_EQ(back.registered, std::vector<int>{4});
  ASSERT_EQ(back.registrations.size(), 1u);
  EXPECT_EQ(back.registrations[0].frame, shake.frame);
  EXPECT_GT(back.registrations[0].t_s, 0);  // taken from the frame
}

TEST(RecognizeAgain, AnAddedRegistrationMakesANeverRelevantBlockCount) {
  // Block 4 is never touched: without a registration, block 1's place
  // beside it is dropped (its reference never relevant, and block 1 came
  // to rest 2 cm off the spot, too far for the set-down to credit it).
  SyntheticDemo demo({{4, {-0.3, 0.05}}, {1, {0.15, 0.05}}});
  demo.SetSpill(0, 0);
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4, 0.04);
  demo.Lower();
  demo.Release();
  demo.Still(2.0);
  const std::vector<RecordedFrame> frames = Recorded(demo.Render(9));
  const PipelineOptions options;
  const RecognitionSummary plain = RecognizeAgain(frames, options, {});
  EXPECT_FALSE(Mentions(plain, 4)) << testing::PrintToString(plain.script);
  RegistrationOverride added;
  added.added = {{4, 5, 0}};
  const RecognitionSummary registered = RecognizeAgain(frames, options, added);
  EXPECT_TRUE(Mentions(registered, 4)) << testing::PrintToString(registered.script);
  EXPECT_EQ(registered.registered, std::vector<int>{4});
}

TEST(RecognizeAgain, BadOptionsAreRefusedNamingTheField) {
  PipelineOptions options;
  options.relevance.gamma = -1;
  try {
    RecognizeAgain({}, options, {});
    FAIL() << "accepted gamma -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heed
