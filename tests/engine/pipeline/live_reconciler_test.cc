#include "engine/pipeline/live_reconciler.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/pipeline/lagged_recognizer.h"
#include "tests/engine/hammer/synthetic_demo.h"

namespace heed {
namespace {

RecognizedAction Action(const std::string& name, std::vector<int> args, int begin, int lead, int end) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.begin_frame = begin;
  a.lead_frame = lead;
  a.end_frame = end;
  a.peak_confidence = 50;
  return a;
}

HammerFrame LiveFrame(int frame, std::vector<RecognizedAction> pending = {}) {
  HammerFrame h;
  h.frame = frame;
  h.confidence = {{"moveUp(1)", 45.0}, {"moveDown(1)", 0.0}};
  h.pending = std::move(pending);
  return h;
}

std::vector<std::string> Shown(const LiveRecognitionFrame& f) {
  std::vector<std::string> out;
  for (const LiveAction& a : f.actions) {
    out.push_back(a.action.ToString() +
                  (a.status == LiveActionStatus::kConfirmed ? " confirmed" : " provisional") +
                  (a.pending ? " pending" : ""));
  }
  return out;
}

TEST(LiveReconciler, ProvisionalUntilTheLaggedRecogniserConfirmsIt) {
  LiveReconciler reconciler;
  const RecognizedAction live_lift = Action("moveUp", {1}, 10, 20, 40);
  LiveRecognitionFrame f = reconciler.Update(LiveFrame(60), {live_lift}, -1, {});
  EXPECT_EQ(f.frame, 60);
  EXPECT_EQ(f.confidence.at("moveUp(1)"), 45.0);  // the zero-lag series, no lag
  EXPECT_EQ(Shown(f), std::vector<std::string>{"moveUp(1) provisional"});

  // The lagged recogniser records the same lift over slightly other frames
  // (the bridge filled a gap): the confirmed one replaces it, once.
  const RecognizedAction confirmed_lift = Action("moveUp", {1}, 8, 22, 44);
  f = reconciler.Update(LiveFrame(361), {live_lift}, 61, {confirmed_lift});
  ASSERT_EQ(f.actions.size(), 1u);
  EXPECT_EQ(f.actions[0].status, LiveActionStatus::kConfirmed);
  EXPECT_EQ(f.actions[0].action.begin_frame, 8);  // the lagged recogniser's reading stands
  EXPECT_TRUE(reconciler.revised().empty());
}

TEST(LiveReconciler, DroppedWhenTheLaggedRecogniserPassesItWithoutConfirming) {
  LiveReconcilerOptions options;
  options.confirm_window_frames = 90;
  LiveReconciler reconciler(options);
  const RecognizedAction wrong = Action("moveLeft", {2}, 30, 40, 50);
  // First seen recorded at perception frame 55.
  reconciler.Update(LiveFrame(55), {wrong}, -1, {});
  LiveRecognitionFrame f = reconciler.Update(LiveFrame(444), {wrong}, 55 + 89, {});
  EXPECT_EQ(Shown(f), std::vector<std::string>{"moveLeft(2) provisional"});
  f = reconciler.Update(LiveFrame(445), {wrong}, 55 + 90, {});
  EXPECT_TRUE(f.actions.empty());
  ASSERT_EQ(reconciler.revised().size(), 1u);
  EXPECT_EQ(reconciler.revised()[0].ToString(), "moveLeft(2)");
  f = reconciler.Update(LiveFrame(446), {wrong}, 55 + 91, {});
  EXPECT_TRUE(f.actions.empty());
  EXPECT_EQ(reconciler.revised().size(), 1u);  // counted once
}

TEST(LiveReconciler, PendingActionsAreShownPendingAndProvisional) {
  LiveReconciler reconciler;
  const LiveRecognitionFrame f =
      reconciler.Update(LiveFrame(100, {Action("placeRightOf", {1, 4}, 80, 90, 99)}), {}, -1, {});
  ASSERT_EQ(f.actions.size(), 1u);
  EXPECT_EQ(f.actions[0].status, LiveActionStatus::kProvisional);
  EXPECT_TRUE(f.actions[0].pending);
}

TEST(LiveReconciler, LeadingCandidatesAreShownPendingInTaskOrder) {
  LiveReconciler reconciler;
  HammerFrame h = LiveFrame(300, {Action("placeRightOf", {1, 4}, 280, 290, 299)});
  h.leading = {Action("moveUp", {2}, 260, 270, 299)};
  const LiveRecognitionFrame f = reconciler.Update(h, {}, -1, {});
  EXPECT_EQ(Shown(f), (std::vector<std::string>{"moveUp(2) provisional pending",
                                                "placeRightOf(1,4) provisional pending"}));
}

TEST(LiveReconciler, OnlyTheSameActionOverTheSameFramesMatches) {
  LiveReconciler reconciler;
  const std::vector<RecognizedAction> live = {Action("moveUp", {1}, 10, 20, 40),
                                              Action("moveUp", {1}, 400, 410, 430)};
  // Another block's lift, and block 1's first lift only: the second
  // provisional lift of block 1 stays.
  const std::vector<RecognizedAction> confirmed = {Action("moveUp", {1}, 12, 20, 41),
                                                   Action("moveUp", {2}, 405, 415, 430)};
  const LiveRecognitionFrame f = reconciler.Update(LiveFrame(440), live, 140, confirmed);
  EXPECT_EQ(Shown(f), (std::vector<std::string>{"moveUp(1) confirmed", "moveUp(1) provisional",
                                                "moveUp(2) confirmed"}));
  EXPECT_FALSE(SameLiveAction(live[1], confirmed[0], 15));
  EXPECT_TRUE(SameLiveAction(live[0], Action("moveUp", {1}, 50, 52, 60), 15));   // 10 frames apart
  EXPECT_FALSE(SameLiveAction(live[0], Action("moveUp", {1}, 80, 82, 90), 15));  // 40 apart
}

TEST(LiveReconciler, ListIsInTaskOrder) {
  LiveReconciler reconciler;
  const std::vector<RecognizedAction> confirmed = {Action("moveUp", {1}, 10, 20, 40)};
  const std::vector<RecognizedAction> live = {Action("moveUp", {1}, 10, 20, 40),
                                              Action("moveLeft", {1}, 45, 60, 90),
                                              Action("moveDown", {1}, 90, 100, 120)};
  const LiveRecognitionFrame f =
      reconciler.Update(LiveFrame(130, {Action("placeRightOf", {1, 4}, 115, 125, 129)}), live, 50, confirmed);
  EXPECT_EQ(Shown(f),
            (std::vector<std::string>{"moveUp(1) confirmed", "moveLeft(1) provisional",
                                      "moveDown(1) provisional", "placeRightOf(1,4) provisional pending"}));
}

TEST(LiveReconciler, OptionsCheckNamesTheField) {
  LiveReconcilerOptions options;
  options.confirm_window_frames = -1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("confirm_window_frames"), std::string::npos);
  EXPECT_THROW(LiveReconciler{options}, std::invalid_argument);
}

// The whole paper task 2 from the recogniser tests' hand-made frames: a
// zero-lag HAMMER and the lagged recogniser side by side, as Pipeline runs
// them. Every action is known provisionally long before the lagged
// recogniser confirms it, and nothing is listed twice.
TEST(LiveReconciler, Task2IsKnownLiveAndConfirmedLater) {
  synthetic::SyntheticDemo demo = synthetic::Task2Desk();
  synthetic::ScriptTask2(demo);
  const std::vector<synthetic::DemoFrame> frames = demo.Render(7);
  const StaleGapBridgeOptions bridge;
  ASSERT_GT(static_cast<int>(frames.size()), bridge.lag_frames + 100);
  LaggedRecognizer lagged(bridge, HammerOptions());
  Hammer live{HammerOptions()};
  LiveReconciler reconciler;
  std::map<std::string, int> first_provisional, first_confirmed;
  for (const auto& f : frames) {
    const HammerFrame lagged_frame = lagged.Push(f.world, f.relevance);
    const HammerFrame now = live.Update(f.world, f.relevance);
    const LiveRecognitionFrame shown =
        reconciler.Update(now, live.actions(), lagged_frame.frame, lagged.actions());
    EXPECT_EQ(shown.frame, f.world.frame);
    EXPECT_EQ(shown.confidence, now.confidence);
    for (size_t i = 0; i < shown.actions.size(); ++i) {
      const LiveAction& a = shown.actions[i];
      auto& first = a.status == LiveActionStatus::kConfirmed ? first_confirmed : first_provisional;
      first.emplace(a.action.ToString(), f.world.frame);
      for (size_t j = i + 1; j < shown.actions.size(); ++j) {
        EXPECT_FALSE(SameLiveAction(a.action, shown.actions[j].action, 15))
            << "frame " << f.world.frame << ": " << a.action.ToString() << " listed twice";
        EXPECT_LE(a.action.lead_frame, shown.actions[j].action.lead_frame) << "not in task order";
      }
    }
  }
  lagged.Finish();
  ASSERT_FALSE(lagged.actions().empty());
  // The tail the stream's end flushed keeps its HAMMER frames (the last
  // lag_frames frames of the confidence series, Pipeline::final_frames).
  const std::vector<HammerFrame>& tail = lagged.flushed_frames();
  ASSERT_EQ(static_cast<int>(tail.size()), bridge.lag_frames);
  for (size_t i = 0; i < tail.size(); ++i) {
    EXPECT_EQ(tail[i].frame, static_cast<int>(frames.size() - tail.size() + i));
    EXPECT_FALSE(tail[i].confidence.empty());
  }
  // Every action recorded before the stream ended was shown provisionally
  // first, about the lag earlier.
  for (const auto& [name, confirmed_at] : first_confirmed) {
    ASSERT_TRUE(first_provisional.count(name)) << name << " was never provisional";
    EXPECT_GT(confirmed_at - first_provisional.at(name), bridge.lag_frames / 2) << name;
  }
  ASSERT_TRUE(first_provisional.count("placeLeftOf(1,4)"));
  EXPECT_TRUE(reconciler.revised().empty());
}

}  // namespace
}  // namespace heed
