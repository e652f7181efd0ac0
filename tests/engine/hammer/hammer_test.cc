#include "engine/hammer/hammer.h"

#include <algorithm>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/hammer/synthetic_demo.h"

namespace heed {
namespace {

using synthetic::ScriptTask2;
using synthetic::SyntheticDemo;
using synthetic::Task2Desk;

std::vector<std::string> Recognize(const SyntheticDemo& demo, unsigned seed, double noise_m = 0.002,
                                   const HammerOptions& options = HammerOptions()) {
  Hammer hammer(options);
  for (const auto& frame : demo.Render(seed, noise_m)) hammer.Update(frame.world, frame.relevance);
  hammer.Finish();
  std::vector<std::string> names;
  for (const RecognizedAction& a : hammer.actions()) names.push_back(a.ToString());
  return names;
}

std::vector<RecognizedAction> RecognizeActions(const SyntheticDemo& demo, unsigned seed) {
  Hammer hammer;
  for (const auto& frame : demo.Render(seed)) hammer.Update(frame.world, frame.relevance);
  hammer.Finish();
  return hammer.actions();
}

std::vector<std::string> Names(const std::vector<RecognizedAction>& actions) {
  std::vector<std::string> names;
  for (const RecognizedAction& a : actions) names.push_back(a.ToString());
  return names;
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += n + " ";
  return s;
}

const std::vector<std::string> kTask1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                         "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};

// The desk of the paper's task 1 (resources/scenarios/task1-example.json).
SyntheticDemo Task1Desk() {
  return SyntheticDemo({{4, {-0.3, 0.05}}, {2, {-0.09, 0.05}}, {3, {0.08, 0.05}}, {1, {0.15, 0.05}}});
}

// Task 1's first step, plainly: block 1 lifted 10 cm, carried right of
// block 4 and set down there (no stillness after it).
void Block1RightOf4(SyntheticDemo& demo) {
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4);
  demo.Lower();
  demo.Release();
}

// Task 1's second step, plainly: block 4 set down right of block 1, then
// a second of stillness.
void Block4RightOf1(SyntheticDemo& demo) {
  demo.Grasp(4);
  demo.Lift(0.1);
  demo.CarryRightOf(1);
  demo.Lower();
  demo.Release();
  demo.Still(1.0);
}

struct Task1Style {
  double hesitate_at = 0;
  double hesitate_s = 0;
  double overshoot_m = 0;
  double linger_s = 0;
  std::vector<Eigen::Vector2d> nudges;
};

void ScriptTask1(SyntheticDemo& demo, const Task1Style& style) {
  demo.Grasp(1);
  demo.Lift(0.1, style.linger_s);
  demo.CarryRightOf(4, 0.02, style.hesitate_at, style.hesitate_s, style.overshoot_m);
  demo.Lower();
  demo.Release(style.nudges);
  demo.Grasp(4);
  demo.Lift(0.1, style.linger_s);
  demo.CarryRightOf(1, 0.02, style.hesitate_at, style.hesitate_s, style.overshoot_m);
  demo.Lower();
  demo.Release(style.nudges);
  demo.Still(1.0);
}

TEST(Hammer, Task1GivesTheEightExpectedActions) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SyntheticDemo demo = Task1Desk();
    ScriptTask1(demo, {});
    EXPECT_EQ(Recognize(demo, seed), kTask1) << "seed " << seed << ": " << Join(Recognize(demo, seed));
  }
}

// Table I, "the instructor hesitated while moving the block": a stop
// mid-carry, then on in the same direction, is one moveLeft / moveRight.
TEST(Hammer, HesitationMidCarryAddsNoAction) {
  for (double hesitate_s : {0.2, 0.5, 0.8}) {
    for (unsigned seed : {4u, 5u}) {
      SyntheticDemo demo = Task1Desk();
      Task1Style style;
      style.hesitate_at = 0.45;
      style.hesitate_s = hesitate_s;
      ScriptTask1(demo, style);
      const auto got = Recognize(demo, seed);
      EXPECT_EQ(got, kTask1) << "hesitation " << hesitate_s << " s, seed " << seed << ": " << Join(got);
    }
  }
}

// Table I, "the instructor aligned blocks after the placement": nudges of a
// few mm after the release are adjustments.
TEST(Hammer, NudgesAfterReleaseAreAdjustments) {
  for (unsigned seed : {6u, 7u}) {
    SyntheticDemo demo = Task1Desk();
    Task1Style style;
    style.nudges = {{0.006, 0.0}, {-0.004, 0.003}, {0.0, -0.008}};
    ScriptTask1(demo, style);
    const auto got = Recognize(demo, seed);
    EXPECT_EQ(got, kTask1) << "seed " << seed << ": " << Join(got);
  }
}

// Overshooting the target by a centimetre and settling back is not a move
// the other way.
TEST(Hammer, OvershootAndSettleIsNotAMoveBack) {
  for (double overshoot_m : {0.01, 0.015}) {
    SyntheticDemo demo = Task1Desk();
    Task1Style style;
    style.overshoot_m = overshoot_m;
    ScriptTask1(demo, style);
    const auto got = Recognize(demo, 8);
    EXPECT_EQ(got, kTask1) << "overshoot " << overshoot_m << " m: " << Join(got);
  }
}

// The overshoot taken back after the lowering has begun (the demonstrator
// goes 2.5 cm past the spot, starts down, then settles back while still in
// the air): the moveDown recorded in between does not make the settle a
// moveRight, and no second lowering is implied before the place.
TEST(Hammer, OvershootTakenBackAfterTheLoweringBeganIsNotAMoveBack) {
  SyntheticDemo demo = Task1Desk();
  const double target_x = demo.TruthOf(4).x() + 0.06 + 0.02;
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.Carry(target_x - 0.025, demo.TruthOf(4).y());
  demo.Lift(-0.04);
  demo.Carry(target_x, demo.TruthOf(4).y());
  demo.Lower();
  demo.Release();
  Block4RightOf1(demo);
  const auto got = Recognize(demo, 9);
  EXPECT_EQ(got, kTask1) << Join(got);
}

std::vector<std::string> RecognizeFrames(const std::vector<synthetic::DemoFrame>& frames,
                                         const HammerOptions& options = HammerOptions()) {
  Hammer hammer(options);
  for (const auto& frame : frames) hammer.Update(frame.world, frame.relevance);
  hammer.Finish();
  std::vector<std::string> names;
  for (const RecognizedAction& a : hammer.actions()) names.push_back(a.ToString());
  return names;
}

// The hand setting block 1 down beside block 4 hides block 4's tags: it is
// stale (held at its last position) from before the set-down until after
// the release. A block at rest that is only hidden is still a reference.
TEST(Hammer, PlaceBesideAReferenceTheHandHides) {
  SyntheticDemo demo = Task1Desk();
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4);
  const int lower_begin = demo.frame_count();
  demo.Lower();
  demo.Release();
  const int release_end = demo.frame_count();
  demo.Still(1.5);
  auto frames = demo.Render(21);
  for (int f = lower_begin - 10; f < release_end + 10; ++f) {
    for (TrackedBlock& b : frames[f].world.blocks) {
      if (b.id != 4) continue;
      b.stale = true;
      b.seen_by = 0;
      b.position_in_world = frames[lower_begin - 11].world.Find(4)->position_in_world;
    }
  }
  const std::vector<std::string> expected = {"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)"};
  EXPECT_EQ(RecognizeFrames(frames), expected) << Join(RecognizeFrames(frames));
}

// The relevance stage flags a carried block as shaking for a few frames (a
// jittery one-camera track wobbles) but never recognises a shake: the
// flagged frames are no evidence, and the carry is still recognised.
TEST(Hammer, ShakeFlagThatIsNeverRecognisedKeepsTheCarry) {
  SyntheticDemo demo = Task1Desk();
  ScriptTask1(demo, {});
  auto frames = demo.Render(22);
  // Mid-carry of block 1 (it is in the air, moving left).
  int flagged = 0;
  for (auto& f : frames) {
    const TrackedBlock* b = f.world.Find(1);
    if (flagged < 8 && b->position_in_world.z() > 0.1 && b->position_in_world.x() < 0.0) {
      f.relevance.shaking = {1};
      ++flagged;
    }
  }
  ASSERT_EQ(flagged, 8);
  EXPECT_EQ(RecognizeFrames(frames), kTask1) << Join(RecognizeFrames(frames));
  // Once the shake is recognised there, the whole manipulation is a
  // registration gesture and records nothing.
  for (auto& f : frames) {
    if (!f.relevance.shaking.empty()) {
      f.relevance.shakes_recognised = {1};
      break;
    }
  }
  const auto got = RecognizeFrames(frames);
  EXPECT_EQ(std::count(got.begin(), got.end(), "moveLeft(1)"), 0) << Join(got);
  EXPECT_EQ(std::count(got.begin(), got.end(), "moveUp(4)"), 1) << Join(got);
}

// Fig. 5(c): block 1 starts 1 cm from block 3 (relevant: its TRV is up from
// spill) and is lifted slowly, staying beside it for a while. A place
// action belongs to where a block comes to rest: no placeRightOf(1,3).
TEST(Hammer, SlowLiftNextToNeighbourIsNotAPlace) {
  for (double linger_s : {0.6, 1.2, 2.0}) {
    SyntheticDemo demo = Task1Desk();
    demo.SetAlwaysRelevant({3});
    Task1Style style;
    style.linger_s = linger_s;
    ScriptTask1(demo, style);
    const auto got = Recognize(demo, 9);
    EXPECT_EQ(got, kTask1) << "linger " << linger_s << " s: " << Join(got);
  }
}

const std::vector<std::string> kOneCarryRightOf4 = {"moveUp(1)", "moveLeft(1)", "moveDown(1)",
                                                    "placeRightOf(1,4)"};

enum class HiddenStep { kLift, kLowering };

// Block 1 of task 1's desk lifted by lift_m, carried beside block 4 and set
// down, with the hand hiding the block for the whole of one step.
SyntheticDemo OneCarryRightOf4(double lift_m, HiddenStep hidden) {
  SyntheticDemo demo = Task1Desk();
  demo.Grasp(1);
  if (hidden == HiddenStep::kLift) {
    demo.WhileHidden([&] { demo.Lift(lift_m); });
  } else {
    demo.Lift(lift_m);
  }
  demo.CarryRightOf(4);
  if (hidden == HiddenStep::kLowering) {
    demo.WhileHidden([&] { demo.Lower(); });
  } else {
    demo.Lower();
  }
  demo.Release();
  demo.Still(1.0);
  return demo;
}

// A lift the forward models never see (the hand hides the block until it is
// up) is implied by the carry in the air that follows it, and marked so.
TEST(Hammer, ACarryInTheAirImpliesTheLiftBeforeIt) {
  for (unsigned seed : {10u, 11u}) {
    const std::vector<RecognizedAction> actions =
        RecognizeActions(OneCarryRightOf4(0.06, HiddenStep::kLift), seed);
    const std::vector<std::string> got = Names(actions);
    ASSERT_EQ(got, kOneCarryRightOf4) << "seed " << seed << ": " << Join(got);
    EXPECT_TRUE(actions[0].implied);
    EXPECT_EQ(actions[0].peak_confidence, 0.0);
    EXPECT_LE(actions[0].end_frame, actions[1].begin_frame);
    for (size_t i = 1; i < got.size(); ++i) EXPECT_FALSE(actions[i].implied) << got[i];
  }
  // A carry on the table (pushed, never lifted) implies nothing.
  SyntheticDemo pushed = Task1Desk();
  pushed.Grasp(1);
  pushed.CarryRightOf(4);
  pushed.Release();
  pushed.Still(1.0);
  const auto got = Recognize(pushed, 12);
  EXPECT_TRUE(std::find(got.begin(), got.end(), "moveUp(1)") == got.end()) << Join(got);
}

// And the other way: a set-down the hand hides until the block rests on the
// table is implied by the place that follows the carry in the air.
TEST(Hammer, APlaceAfterACarryInTheAirImpliesTheLoweringBeforeIt) {
  for (unsigned seed : {15u, 16u}) {
    const std::vector<RecognizedAction> actions =
        RecognizeActions(OneCarryRightOf4(0.1, HiddenStep::kLowering), seed);
    const std::vector<std::string> got = Names(actions);
    ASSERT_EQ(got, kOneCarryRightOf4) << "seed " << seed << ": " << Join(got);
    EXPECT_FALSE(actions[1].implied);
    EXPECT_TRUE(actions[2].implied);
    EXPECT_FALSE(actions[3].implied);
  }
}

// A carry that ends with no place (task 2's block 3 set down at a spot of
// its own) and whose lowering the hand hides: the block at rest on the
// table was lowered, so the moveDown is implied at the manipulation's end.
// A carry along the table (never lifted) implies none.
TEST(Hammer, ACarryInTheAirEndingOnTheTableImpliesTheLowering) {
  for (unsigned seed : {17u, 18u}) {
    SyntheticDemo demo = Task2Desk();
    demo.SetAlwaysRelevant({3});
    demo.Grasp(3);
    demo.Lift(0.08);
    demo.Carry(0.1, 0.05);
    demo.WhileHidden([&] { demo.Lower(); });
    demo.Release();
    demo.Still(1.0);
    const std::vector<RecognizedAction> actions = RecognizeActions(demo, seed);
    const std::vector<std::string> got = Names(actions);
    ASSERT_EQ(got, (std::vector<std::string>{"moveUp(3)", "moveLeft(3)", "moveDown(3)"}))
        << "seed " << seed << ": " << Join(got);
    EXPECT_TRUE(actions[2].implied);
    EXPECT_GE(actions[2].begin_frame, actions[1].end_frame);
  }
  SyntheticDemo pushed = Task2Desk();
  pushed.SetAlwaysRelevant({3});
  pushed.Grasp(3);
  pushed.Carry(0.1, 0.05);
  pushed.Release();
  pushed.Still(1.0);
  const auto got = Recognize(pushed, 19);
  EXPECT_TRUE(std::find(got.begin(), got.end(), "moveDown(3)") == got.end()) << Join(got);
}

// A hesitant demonstrator goes on lifting once the carry has begun: up,
// across, up again, across again, down. The lift resumed is the same lift
// and the carry resumed the same carry.
TEST(Hammer, ALiftResumedAfterTheCarryBeganIsOneLift) {
  for (unsigned seed : {13u, 14u}) {
    SyntheticDemo demo = Task1Desk();
    demo.Grasp(1);
    demo.Lift(0.05);
    demo.Carry(0.0, 0.05);
    demo.Lift(0.05);
    demo.CarryRightOf(4);
    demo.Lower();
    demo.Release();
    demo.Still(1.0);
    const auto got = Recognize(demo, seed);
    EXPECT_EQ(got, kOneCarryRightOf4) << "seed " << seed << ": " << Join(got);
  }
}

// With no pause between steps the next move must still take the lead from
// the previous one before it ends.
TEST(Hammer, Task1WithoutPausesBetweenSteps) {
  for (double pause_s : {0.0, 0.15}) {
    SyntheticDemo demo = Task1Desk();
    demo.persona().pause_s = pause_s;
    ScriptTask1(demo, {});
    const auto got = Recognize(demo, 10);
    EXPECT_EQ(got, kTask1) << "pause " << pause_s << " s: " << Join(got);
  }
}

TEST(Hammer, Task1AtDifferentSpeeds) {
  for (double speed : {0.12, 0.4, 0.6}) {
    SyntheticDemo demo = Task1Desk();
    demo.persona().speed_mps = speed;
    ScriptTask1(demo, {});
    const auto got = Recognize(demo, 11);
    EXPECT_EQ(got, kTask1) << "speed " << speed << " m/s: " << Join(got);
  }
}

// The ablation of the relevance filter: every block relevant. Blocks 2 and
// 3 must still not appear (they are never placed beside).
TEST(Hammer, Task1WithoutRelevanceFilter) {
  SyntheticDemo demo = Task1Desk();
  ScriptTask1(demo, {});
  HammerOptions options;
  options.ignore_relevance = true;
  const auto got = Recognize(demo, 12, 0.002, options);
  EXPECT_EQ(got, kTask1) << Join(got);
}

const std::vector<std::string> kTask2 = {"moveUp(3)",    "moveLeft(3)", "moveDown(3)",      "moveUp(1)",
                                         "moveLeft(1)",  "moveDown(1)", "placeLeftOf(1,4)", "moveUp(1)",
                                         "moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"};

TEST(Hammer, Task2RegisteredBlockWinsTheTieBetweenTwoNeighbours) {
  for (unsigned seed : {13u, 14u, 15u}) {
    SyntheticDemo demo = Task2Desk();
    // Block 3's TRV, from its own move, stays higher than block 4's.
    demo.SetAlwaysRelevant({3});
    demo.SetTrv(3, 80);
    demo.SetTrv(4, 15);
    ScriptTask2(demo);
    const auto got = Recognize(demo, seed);
    EXPECT_EQ(got, kTask2) << "seed " << seed << ": " << Join(got);
  }
}

// Fig. 5(d) made harder: block 1 comes to rest 1.2 cm from block 4, i.e.
// nearer the spot left of block 3 than the spot right of block 4. Both
// place models are correct; the registered block still wins, and there is
// exactly one place action.
TEST(Hammer, Task2RegisteredBlockWinsEvenWhenTheOtherSpotIsCloser) {
  SyntheticDemo demo = Task2Desk();
  demo.SetAlwaysRelevant({3});
  demo.SetTrv(3, 80);
  demo.SetTrv(4, 15);
  ScriptTask2(demo, 0.012);
  const auto actions = RecognizeActions(demo, 16);
  EXPECT_EQ(Names(actions), kTask2) << Join(Names(actions));
  // The place says what settled the tie, for the question rule: the
  // registration, though block 3's spot was the nearer one.
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(actions.back().place_choice, PlaceRule::kRegistered);
  EXPECT_LT(actions.back().place_gap_m, 0) << "block 3's spot is nearer";
}

// What a frame reports: every model's confidence, the updated ones, and
// the recorded actions with their provenance.
TEST(Hammer, FramesReportConfidencesAndProvenance) {
  SyntheticDemo demo = Task1Desk();
  ScriptTask1(demo, {});
  Hammer hammer;
  double best_move_up = 0;
  int recorded = 0;
  for (const auto& frame : demo.Render(17)) {
    const HammerFrame h = hammer.Update(frame.world, frame.relevance);
    for (const auto& [name, value] : h.confidence) {
      EXPECT_TRUE(value == 0 || value >= 10) << name << " reported under epsilon";
    }
    if (h.confidence.count("moveUp(1)")) best_move_up = std::max(best_move_up, h.confidence.at("moveUp(1)"));
    if (!h.leader.empty()) {
      EXPECT_GT(h.leader_confidence, 0);
    }
    recorded += static_cast<int>(h.recorded.size());
    for (const auto& a : h.recorded) {
      EXPECT_LE(a.begin_frame, a.lead_frame) << a.ToString();
      EXPECT_LE(a.lead_frame, a.end_frame) << a.ToString();
      EXPECT_GE(a.peak_confidence, 10) << a.ToString();
      EXPECT_GT(a.conf_ratio, 1.0) << a.ToString();
    }
  }
  recorded += static_cast<int>(hammer.Finish().size());
  EXPECT_EQ(recorded, 8);
  EXPECT_GT(best_move_up, 100);
  EXPECT_EQ(hammer.actions().size(), 8u);
}

TEST(Hammer, OptionsCheckNamesTheField) {
  HammerOptions options;
  options.lead_factor = 0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("lead_factor"), std::string::npos);
  EXPECT_THROW(Hammer{options}, std::invalid_argument);
}

// Randomised personas (fixed seeds): speed, pauses, hesitation, overshoot,
// lingering lifts, nudges, spill relevance of blocks 2 and 3, and noise
// three times the two-camera figure.
TEST(Hammer, Task1UnderRandomPersonas) {
  int fails = 0, total = 0;
  for (unsigned seed = 100; seed < 200; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    SyntheticDemo demo = Task1Desk();
    demo.persona().speed_mps = 0.15 + 0.35 * u(rng);
    demo.persona().pause_s = 0.4 * u(rng);
    Task1Style style;
    if (u(rng) < 0.5) {
      style.hesitate_at = 0.2 + 0.6 * u(rng);
      style.hesitate_s = 0.2 + 0.6 * u(rng);
    }
    if (u(rng) < 0.5) style.overshoot_m = 0.015 * u(rng);
    if (u(rng) < 0.5) style.linger_s = 1.5 * u(rng);
    if (u(rng) < 0.5) style.nudges = {{0.008 * (u(rng) - 0.5), 0.008 * (u(rng) - 0.5)}};
    if (u(rng) < 0.3) demo.SetAlwaysRelevant({2, 3});
    ScriptTask1(demo, style);
    const double noise = u(rng) < 0.3 ? 0.006 : 0.002;
    HammerOptions options;
    options.motion.noise_two_cameras_m = noise;
    const auto got = Recognize(demo, seed, noise, options);
    ++total;
    if (got != kTask1) {
      ++fails;
      std::printf("seed %u speed %.2f pause %.2f hes %.2f/%.2f over %.3f linger %.2f noise %.3f: %s\n", seed,
                  demo.persona().speed_mps, demo.persona().pause_s, style.hesitate_at, style.hesitate_s,
                  style.overshoot_m, style.linger_s, noise, Join(got).c_str());
    }
  }
  EXPECT_EQ(fails, 0) << "of " << total;
}

TEST(Hammer, Task2UnderRandomPersonas) {
  int fails = 0, total = 0;
  for (unsigned seed = 300; seed < 360; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    SyntheticDemo demo = Task2Desk();
    demo.persona().speed_mps = 0.15 + 0.35 * u(rng);
    demo.persona().pause_s = 0.4 * u(rng);
    demo.SetAlwaysRelevant({3});
    demo.SetTrv(3, 80);
    demo.SetTrv(4, 15);
    ScriptTask2(demo);
    const double noise = u(rng) < 0.3 ? 0.006 : 0.002;
    HammerOptions options;
    options.motion.noise_two_cameras_m = noise;
    const auto got = Recognize(demo, seed, noise, options);
    ++total;
    if (got != kTask2) {
      ++fails;
      std::printf("seed %u speed %.2f pause %.2f noise %.3f: %s\n", seed, demo.persona().speed_mps,
                  demo.persona().pause_s, noise, Join(got).c_str());
    }
  }
  EXPECT_EQ(fails, 0) << "of " << total;
}

// Relevance over an episode (docs/recognition.md). With no saliency spill,
// block 4 becomes relevant only when the teacher grasps it, some seconds
// after block 1 was set down beside it: placeRightOf(1,4) waits for it and
// is still recorded, before moveUp(4).
TEST(Hammer, PlaceWaitsForItsReferenceToBecomeRelevant) {
  for (unsigned seed : {40u, 41u}) {
    SyntheticDemo demo = Task1Desk();
    demo.SetSpill(0, 0);
    ScriptTask1(demo, {});
    Hammer hammer;
    bool place_was_pending = false;
    for (const auto& frame : demo.Render(seed)) {
      const HammerFrame h = hammer.Update(frame.world, frame.relevance);
      for (const auto& a : h.pending) place_was_pending |= a.ToString() == "placeRightOf(1,4)";
    }
    hammer.Finish();
    std::vector<std::string> got;
    for (const auto& a : hammer.actions()) got.push_back(a.ToString());
    EXPECT_EQ(got, kTask1) << "seed " << seed << ": " << Join(got);
    EXPECT_TRUE(place_was_pending) << "seed " << seed;
  }
}

// The TRV of a grasped block rises slowly: block 1 (and later block 4)
// becomes relevant only mid-carry, after its lift is over. HAMMER decides
// a frame when the lagged recogniser has seen the frames after it, so the
// block's models are made from the start of the manipulation and its
// moveUp is still recorded.
TEST(Hammer, ActorRelevantOnlyMidCarryKeepsItsMoveUp) {
  for (double delay_s : {1.0, 2.0}) {
    SyntheticDemo demo = Task1Desk();
    demo.SetRelevanceDelay(1, delay_s);
    demo.SetRelevanceDelay(4, delay_s);
    ScriptTask1(demo, {});
    Hammer hammer;
    synthetic::RunWithLookahead(hammer, demo.Render(42));
    hammer.Finish();
    const auto got = Names(hammer.actions());
    EXPECT_EQ(got, kTask1) << "delay " << delay_s << " s: " << Join(got);
  }
}

// The paper's gate read frame by frame, with no look-ahead: the models of
// block 1 start only once it is relevant, mid-carry, and its lift is lost.
// With the gate off they are made from the start of the manipulation.
TEST(Hammer, ModelsStartWhenTheBlockBecomesRelevant) {
  SyntheticDemo demo = Task1Desk();
  demo.SetRelevanceDelay(1, 1.5);
  demo.SetRelevanceDelay(4, 1.5);
  ScriptTask1(demo, {});
  const auto frames = demo.Render(42);
  Hammer gated;
  bool was_gated = false;
  for (const auto& frame : frames) {
    const HammerFrame h = gated.Update(frame.world, frame.relevance);
    was_gated |= std::count(h.gated.begin(), h.gated.end(), 1) > 0;
  }
  gated.Finish();
  EXPECT_TRUE(was_gated);
  // No model led the lift: at most the carry in the air implies it.
  auto lift_led = [](const std::vector<RecognizedAction>& actions) {
    return std::any_of(actions.begin(), actions.end(),
                       [](const RecognizedAction& a) { return a.ToString() == "moveUp(1)" && !a.implied; });
  };
  EXPECT_FALSE(lift_led(gated.actions())) << Join(Names(gated.actions()));
  HammerOptions ungated_options;
  ungated_options.gate_models = false;
  Hammer ungated(ungated_options);
  for (const auto& frame : frames) ungated.Update(frame.world, frame.relevance);
  ungated.Finish();
  EXPECT_EQ(Names(ungated.actions()), kTask1);
  EXPECT_TRUE(lift_led(ungated.actions()));
}

// A block never relevant in its manipulation gets no models at all (gate
// on), so it never even leads; with the gate off its models lead, its moves
// wait as pending, and they are dropped since it never was relevant.
TEST(Hammer, MovesOfABlockNeverRelevantAreDropped) {
  SyntheticDemo demo = Task1Desk();
  demo.SetRelevanceDelay(1, 1000);
  demo.SetSpill(0, 0);
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.Carry(0.3, 0.05);
  demo.Lower();
  demo.Release();
  demo.Still(2.0);
  {
    Hammer hammer;
    bool any_model = false;
    for (const HammerFrame& h : synthetic::RunWithLookahead(hammer, demo.Render(43))) {
      any_model |= h.confidence.count("moveUp(1)") > 0 || !h.pending.empty();
    }
    EXPECT_FALSE(any_model);
    EXPECT_TRUE(hammer.Finish().empty());
    EXPECT_TRUE(hammer.actions().empty());
  }
  HammerOptions options;
  options.gate_models = false;
  Hammer hammer(options);
  bool was_pending = false;
  for (const auto& frame : demo.Render(43)) {
    was_pending |= !hammer.Update(frame.world, frame.relevance).pending.empty();
  }
  EXPECT_TRUE(was_pending);
  EXPECT_TRUE(hammer.Finish().empty());
  EXPECT_TRUE(hammer.actions().empty()) << hammer.actions().front().ToString();
}

// Task 1 with an untouched block 3 bumped between the steps: the empty
// hand brushes it and it slides 4 cm along the table in 0.3 s; with
// `raises_trv` the relevance stage counts block 3 relevant from then on;
// without, nothing makes it relevant (no saliency spill either).
SyntheticDemo Task1WithBumpOf3(bool raises_trv = true) {
  SyntheticDemo demo = Task1Desk();
  if (!raises_trv) demo.SetSpill(0, 0);
  Block1RightOf4(demo);
  demo.Bump(3, 0.04, 0.0, 0.3, raises_trv);
  Block4RightOf1(demo);
  return demo;
}

// With the impulse rule over every block (impulse_handled_only false), the
// bump is an impulse, not a manipulation, even when it pushes the block's
// TRV over the threshold: task 1 only; with the rule off the slide becomes
// a move.
TEST(Hammer, BumpOfAnUntouchedBlockIsAnImpulseForTheRuleOverEveryBlock) {
  const SyntheticDemo demo = Task1WithBumpOf3();
  HammerOptions every_block;
  every_block.impulse_handled_only = false;
  Hammer hammer(every_block);
  std::vector<ImpulseEvent> impulses;
  for (const HammerFrame& h : synthetic::RunWithLookahead(hammer, demo.Render(44))) {
    impulses.insert(impulses.end(), h.impulses.begin(), h.impulses.end());
  }
  hammer.Finish();
  EXPECT_EQ(Names(hammer.actions()), kTask1) << Join(Names(hammer.actions()));
  ASSERT_EQ(impulses.size(), 1u);
  EXPECT_EQ(impulses[0].block, 3);
  EXPECT_TRUE(impulses[0].had_actions);
  EXPECT_NEAR(impulses[0].displacement_m, 0.04, 0.01) << impulses[0].duration_s << " s";
  EXPECT_EQ(hammer.impulses().size(), 1u);

  HammerOptions options = every_block;
  options.impulse_max_s = 0;
  const auto got = Recognize(demo, 44, 0.002, options);
  EXPECT_EQ(std::count(got.begin(), got.end(), "moveRight(3)"), 1) << Join(got);
}

// By default the impulse rule covers only blocks handled before, so a
// block never handled is left to relevance: when the bump leaves its TRV
// under the threshold (Heed's TRV form), it gets no models and records
// nothing; when the TRV says relevant anyway (as with `--ablate trv`), its
// slide is a move. That is what makes the TRV ablation show the mechanism.
TEST(Hammer, BumpOfANeverHandledBlockIsLeftToRelevance) {
  {
    const auto got = Recognize(Task1WithBumpOf3(true), 44, 0.002, HammerOptions{});
    EXPECT_EQ(std::count(got.begin(), got.end(), "moveRight(3)"), 1) << Join(got);
  }
  Hammer hammer;
  synthetic::RunWithLookahead(hammer, Task1WithBumpOf3(false).Render(44));
  hammer.Finish();
  EXPECT_EQ(Names(hammer.actions()), kTask1) << Join(Names(hammer.actions()));
  EXPECT_TRUE(hammer.impulses().empty()) << "the impulse rule reached block " << hammer.impulses()[0].block;
}

// The knock of a block nobody handled does not settle a place: block 1 is
// set down right of block 4, then the empty hand knocks block 3 5.5 cm
// along the table (far enough to count as travel) while block 4 is not yet
// relevant (no spill; it becomes relevant when grasped). Block 3 is not
// relevant in its slide, so the place waits for block 4's manipulation
// (devset task1-fast-r1-distract lost placeRightOf(1,4) this way).
TEST(Hammer, AKnockOfAnIrrelevantBlockDoesNotSettleAPlace) {
  SyntheticDemo demo = Task1Desk();
  demo.SetSpill(0, 0);
  Block1RightOf4(demo);
  demo.Still(1.5);
  demo.Bump(3, 0.0, 0.055, 0.3, false);
  demo.Still(1.5);
  Block4RightOf1(demo);
  Hammer hammer;
  synthetic::RunWithLookahead(hammer, demo.Render(47));
  hammer.Finish();
  EXPECT_EQ(Names(hammer.actions()), kTask1) << Join(Names(hammer.actions()));
}

// A bump of a task block after its place (its TRV is high from its carry):
// no action, and the block is afterwards where the bump left it, so the
// next set-down beside it refers to its new spot.
TEST(Hammer, BumpedTaskBlockIsAReferenceWhereItNowIs) {
  SyntheticDemo demo = Task1Desk();
  Block1RightOf4(demo);
  demo.Bump(1, 0.0, 0.07, 0.4);  // towards the back of the desk
  demo.Grasp(4);
  demo.Lift(0.1);
  demo.CarryRightOf(1);  // right of 1's new spot, 7 cm from the old one
  demo.Lower();
  demo.Release();
  demo.Still(1.0);
  Hammer hammer;
  synthetic::RunWithLookahead(hammer, demo.Render(45));
  hammer.Finish();
  EXPECT_EQ(Names(hammer.actions()), kTask1) << Join(Names(hammer.actions()));
}

// A slide along the table that lasts (a deliberate push, > impulse_max_s)
// is a manipulation: its move stands.
TEST(Hammer, LongSlideAlongTheTableIsAMove) {
  SyntheticDemo demo = Task1Desk();
  demo.Bump(3, -0.06, 0.0, 2.5);
  demo.Still(1.0);
  Hammer hammer;
  synthetic::RunWithLookahead(hammer, demo.Render(46));
  hammer.Finish();
  const auto got = Names(hammer.actions());
  EXPECT_EQ(got, std::vector<std::string>{"moveLeft(3)"}) << Join(got);
  for (const ImpulseEvent& e : hammer.impulses()) {
    // (A jitter of a resting block may count as a tiny impulse; the slide must not.)
    EXPECT_NE(e.block, 3) << "impulse of block 3: " << e.duration_s << " s, " << e.displacement_m << " m";
  }
}

// A block the demonstrator has handled (lifted, carried, set down) is
// later slid 12 cm along the table in 0.35 s (the format's `slide`, as
// quick as a knock): farther than a knock sends a block, so a move, not an
// impulse. A 5 cm knock of it in the same time stays an impulse. Before,
// both were impulses and the slide's moveRight was lost.
TEST(Hammer, QuickSlideOfAHandledBlockFartherThanAKnockIsAMove) {
  auto run = [](double dx) {
    SyntheticDemo demo({{4, {-0.3, 0.05}}, {2, {0.3, 0.05}}, {1, {0.05, 0.05}}});
    demo.Grasp(1);
    demo.Lift(0.08);
    demo.Carry(-0.1, 0.05);
    demo.Lower();
    demo.Release();
    demo.Still(1.0);
    demo.Bump(1, dx, 0.0, 0.35);
    demo.Still(1.0);
    Hammer hammer;
    synthetic::RunWithLookahead(hammer, demo.Render(47));
    hammer.Finish();
    return Names(hammer.actions());
  };
  const std::vector<std::string> slid = run(0.12);
  EXPECT_EQ(slid, (std::vector<std::string>{"moveUp(1)", "moveLeft(1)", "moveDown(1)", "moveRight(1)"}))
      << Join(slid);
  const std::vector<std::string> knocked = run(0.05);
  EXPECT_EQ(knocked, (std::vector<std::string>{"moveUp(1)", "moveLeft(1)", "moveDown(1)"})) << Join(knocked);
}

// Block 1 is set down right of block 4, which nobody touches (no spill,
// so block 4 is never relevant); then block 3 is moved. Block 1 came to
// rest on the table at the spot beside block 4: the set-down credits block
// 4 as the place's reference (HammerOptions::place_set_down_credit_m), and
// the place is settled at its deadline, the end of block 3's move, before
// the end of the stream. Set down 2 cm beside the spot (the place model's
// band is 2.5 cm), it is not aligned with block 4 and is dropped; with the
// credit off, so is the aligned one.
std::vector<std::string> SetDownBesideAnUntouchedBlock(double gap_m, const HammerOptions& options,
                                                       std::vector<std::string>* last_pending,
                                                       bool* place_was_pending) {
  SyntheticDemo demo = Task1Desk();
  demo.SetSpill(0, 0);
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4, gap_m);
  demo.Lower();
  demo.Release();
  demo.Grasp(3);
  demo.Lift(0.08);
  demo.Carry(0.3, 0.05);
  demo.Lower();
  demo.Release();
  demo.Still(2.0);
  Hammer hammer(options);
  for (const auto& frame : demo.Render(44)) {
    const HammerFrame h = hammer.Update(frame.world, frame.relevance);
    last_pending->clear();
    for (const auto& a : h.pending) {
      *place_was_pending |= a.ToString() == "placeRightOf(1,4)";
      last_pending->push_back(a.ToString());
    }
  }
  hammer.Finish();
  return Names(hammer.actions());
}

TEST(Hammer, PlaceBesideABlockNobodyTouchesIsCreditedByTheSetDown) {
  std::vector<std::string> last_pending;
  bool place_was_pending = false;
  const std::vector<std::string> got =
      SetDownBesideAnUntouchedBlock(0.02, HammerOptions(), &last_pending, &place_was_pending);
  EXPECT_TRUE(place_was_pending);
  EXPECT_TRUE(last_pending.empty()) << Join(last_pending);
  const std::vector<std::string> placed = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                           "moveUp(3)", "moveRight(3)", "moveDown(3)"};
  EXPECT_EQ(got, placed) << Join(got);

  const std::vector<std::string> not_placed = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)",
                                               "moveUp(3)", "moveRight(3)", "moveDown(3)"};
  place_was_pending = false;
  const std::vector<std::string> off_spot =
      SetDownBesideAnUntouchedBlock(0.04, HammerOptions(), &last_pending, &place_was_pending);
  EXPECT_TRUE(place_was_pending);  // its model was right: within the band
  EXPECT_TRUE(last_pending.empty()) << Join(last_pending);
  EXPECT_EQ(off_spot, not_placed) << Join(off_spot);

  HammerOptions no_credit;
  no_credit.place_set_down_credit_m = 0;
  const std::vector<std::string> uncredited =
      SetDownBesideAnUntouchedBlock(0.02, no_credit, &last_pending, &place_was_pending);
  EXPECT_EQ(uncredited, not_placed) << Join(uncredited);
}

// Task 1's last set-down, made ambiguous: block 2 stands so that block 4
// comes to rest nearer the spot left of block 2 than the spot right of
// block 1. Block 1 was moved (relevant); block 2 never is: the tie goes to
// placeRightOf(4,1). With block 2 relevant too, the closer spot wins.
SyntheticDemo AmbiguousTask1(bool block2_relevant) {
  SyntheticDemo demo({{4, {-0.3, 0.05}}, {2, {-0.052, 0.05}}, {3, {0.08, 0.05}}, {1, {0.15, 0.05}}});
  demo.SetSpill(0, 0);
  if (block2_relevant) demo.SetAlwaysRelevant({2});
  Block1RightOf4(demo);
  demo.Grasp(4);
  demo.Lift(0.1);
  demo.CarryRightOf(1, 0.028);
  demo.Lower();
  demo.Release();
  return demo;
}

TEST(Hammer, FinalSetDownBetweenRelevantAndNeverRelevantBlock) {
  for (unsigned seed : {45u, 46u}) {
    SyntheticDemo demo = AmbiguousTask1(false);
    demo.Still(1.0);
    const auto got = Recognize(demo, seed);
    EXPECT_EQ(got, kTask1) << "seed " << seed << ": " << Join(got);
    SyntheticDemo control = AmbiguousTask1(true);
    control.Still(1.0);
    const auto with_2 = Recognize(control, seed);
    ASSERT_FALSE(with_2.empty());
    EXPECT_EQ(with_2.back(), "placeLeftOf(4,2)") << "seed " << seed << ": " << Join(with_2);
  }
}

// A pending action resolved late is inserted where it took the lead: the
// ambiguous last place of task 1 waits for the next move (block 3's); the
// actions of that move are recorded first, yet actions() keeps lead order.
TEST(Hammer, ResolvedPendingActionKeepsLeadOrder) {
  SyntheticDemo demo = AmbiguousTask1(false);
  demo.SetAlwaysRelevant({3});
  demo.Grasp(3);
  demo.Lift(0.08);
  demo.Carry(0.3, 0.05);
  demo.Lower();
  demo.Release();
  demo.Still(2.0);
  Hammer hammer;
  std::vector<std::string> recorded_order;
  for (const auto& frame : demo.Render(47)) {
    for (const auto& a : hammer.Update(frame.world, frame.relevance).recorded) {
      recorded_order.push_back(a.ToString());
    }
  }
  for (const auto& a : hammer.Finish()) recorded_order.push_back(a.ToString());
  std::vector<std::string> got;
  for (const auto& a : hammer.actions()) got.push_back(a.ToString());
  std::vector<std::string> expected = kTask1;
  expected.insert(expected.end(), {"moveUp(3)", "moveRight(3)", "moveDown(3)"});
  EXPECT_EQ(got, expected) << Join(got);
  // The place was settled by block 3's move, after moveUp(3) was recorded.
  const auto place = std::find(recorded_order.begin(), recorded_order.end(), "placeRightOf(4,1)");
  const auto up3 = std::find(recorded_order.begin(), recorded_order.end(), "moveUp(3)");
  ASSERT_NE(place, recorded_order.end()) << Join(recorded_order);
  ASSERT_NE(up3, recorded_order.end()) << Join(recorded_order);
  EXPECT_LT(up3 - recorded_order.begin(), place - recorded_order.begin()) << Join(recorded_order);
  for (size_t i = 1; i < hammer.actions().size(); ++i) {
    EXPECT_LE(hammer.actions()[i - 1].lead_frame, hammer.actions()[i].lead_frame) << i;
  }
}
}  // namespace
}  // namespace heed
