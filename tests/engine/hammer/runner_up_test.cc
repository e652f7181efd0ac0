// RecognizedAction::runner_up and margin: what a teacher judges a reading
// by (issue 10), instead of eq. (3)'s conf_ratio, which is 5 for every
// action when one of ten models has a reading.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/hammer/hammer.h"
#include "tests/engine/hammer/synthetic_demo.h"

namespace heed {
namespace {

using synthetic::SyntheticDemo;

std::vector<RecognizedAction> RecognizeDemo(const SyntheticDemo& demo, unsigned seed) {
  Hammer hammer;
  for (const auto& frame : demo.Render(seed)) hammer.Update(frame.world, frame.relevance);
  hammer.Finish();
  return hammer.actions();
}

// Fig. 5(d): block 1 set down between block 4 (registered) and block 3,
// both place models correct. The registered reference wins the tie; the
// other reading is its runner-up, close behind or even ahead.
TEST(HammerRunnerUp, ATiedPlaceNamesTheOtherReferenceAsRunnerUp) {
  SyntheticDemo demo = synthetic::Task2Desk();
  demo.SetAlwaysRelevant({3});
  demo.SetTrv(3, 80);
  demo.SetTrv(4, 15);
  synthetic::ScriptTask2(demo);
  const std::vector<RecognizedAction> actions = RecognizeDemo(demo, 13);
  ASSERT_FALSE(actions.empty());
  const RecognizedAction& last = actions.back();
  ASSERT_EQ(last.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(last.runner_up, "placeLeftOf(1,3)");
  // A tie: the runner-up read at least place_tie_fraction of the leader.
  EXPECT_LT(last.margin, 0.5 * last.peak_confidence + 1e-9);
}

TEST(HammerRunnerUp, EveryActionCarriesAnHonestMargin) {
  SyntheticDemo demo = synthetic::Task2Desk();
  synthetic::ScriptTask2(demo);
  const std::vector<RecognizedAction> actions = RecognizeDemo(demo, 7);
  ASSERT_FALSE(actions.empty());
  bool some_runner_up = false;
  for (const RecognizedAction& a : actions) {
    SCOPED_TRACE(a.ToString() + " runner-up '" + a.runner_up + "' margin " + std::to_string(a.margin));
    if (a.implied) {
      EXPECT_TRUE(a.runner_up.empty());
      EXPECT_EQ(a.margin, 0);
      continue;
    }
    EXPECT_NE(a.runner_up, a.ToString());
    // The margin is a difference of reported confidences: never more than
    // the model's own running peak.
    EXPECT_LE(a.margin, a.peak_confidence + 1e-9);
    if (a.runner_up.empty()) {
      EXPECT_GT(a.margin, 0);  // no other reading: the whole confidence
    } else {
      some_runner_up = true;
      // Same actor: a move or place of the same block.
      EXPECT_NE(a.runner_up.find("(" + std::to_string(a.args[0])), std::string::npos);
    }
  }
  EXPECT_TRUE(some_runner_up);
}

// HammerFrame::leading: a candidate is shown while its model leads, before
// its episode ends and it is accepted, and never changes what is recorded.
TEST(HammerLeading, EveryRecordedActionWasShownLeadingFirst) {
  SyntheticDemo demo({{4, {-0.3, 0.05}}, {2, {-0.09, 0.05}}, {3, {0.08, 0.05}}, {1, {0.15, 0.05}}});
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4);
  demo.Lower();
  demo.Release();
  demo.Still(1.0);
  Hammer hammer;
  std::map<std::pair<std::string, int>, int> first_leading, first_known;
  for (const auto& frame : demo.Render(21)) {
    const HammerFrame h = hammer.Update(frame.world, frame.relevance);
    for (const RecognizedAction& a : h.leading) {
      EXPECT_FALSE(a.implied);
      EXPECT_LE(a.begin_frame, a.lead_frame);
      first_leading.emplace(std::make_pair(a.ToString(), a.lead_frame), h.frame);
    }
    for (const auto* list : {&h.pending, &h.recorded}) {
      for (const RecognizedAction& a : *list)
        first_known.emplace(std::make_pair(a.ToString(), a.lead_frame), h.frame);
    }
  }
  hammer.Finish();
  ASSERT_EQ(hammer.actions().size(), 4u);  // moveUp moveLeft moveDown placeRightOf
  for (const RecognizedAction& a : hammer.actions()) {
    if (a.implied) continue;
    const auto key = std::make_pair(a.ToString(), a.lead_frame);
    ASSERT_TRUE(first_leading.count(key)) << a.ToString() << " was never shown leading";
    ASSERT_TRUE(first_known.count(key)) << a.ToString();
    EXPECT_LT(first_leading.at(key), first_known.at(key)) << a.ToString();
  }
}

}  // namespace
}  // namespace heed
