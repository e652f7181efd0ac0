#include "engine/sim/demonstrator.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/sim/truth_writer.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

constexpr double kSize = 0.06;
constexpr double kDt = 1.0 / 240.0;
constexpr double kPi = 3.14159265358979323846;

// A persona with no randomness in its motion but the pause and speed jitter.
DemonstratorSpec TidyPersona() {
  DemonstratorSpec p;
  p.speed_mps = 0.25;
  p.pause_s = 0.3;
  return p;
}

BlockSpec Block(int id, double x, double y) {
  BlockSpec b;
  b.id = id;
  b.size_m = kSize;
  b.position = Eigen::Vector2d(x, y);
  return b;
}

StepSpec Grasp(int id) {
  StepSpec s;
  s.kind = StepSpec::Kind::kGrasp;
  s.block = id;
  return s;
}
StepSpec Valued(StepSpec::Kind kind, double value) {
  StepSpec s;
  s.kind = kind;
  s.value = value;
  return s;
}
StepSpec Simple(StepSpec::Kind kind) { return Valued(kind, 0.0); }
StepSpec Beside(StepSpec::Kind kind, TargetSpec::Kind side, int other) {
  StepSpec s;
  s.kind = kind;
  s.target.kind = side;
  s.target.block = other;
  return s;
}
StepSpec To(StepSpec::Kind kind, double x, double y) {
  StepSpec s;
  s.kind = kind;
  s.target.kind = TargetSpec::Kind::kTo;
  s.target.to = Eigen::Vector2d(x, y);
  return s;
}
StepSpec Nudge(double dx, double dy) {
  StepSpec s;
  s.kind = StepSpec::Kind::kNudge;
  s.nudge = Eigen::Vector2d(dx, dy);
  return s;
}

// Blocks 4, 3 and 1 in a row as in the paper's first task.
Scenario MakeScenario(const std::vector<StepSpec>& script, const DemonstratorSpec& persona = TidyPersona(),
                      long long seed = 7) {
  Scenario s;
  s.name = "hand-built";
  s.seed = seed;
  s.fps = 30;
  s.blocks = {Block(4, -0.3, 0.05), Block(3, 0.05, 0.05), Block(1, 0.15, 0.05)};
  s.demonstrator = persona;
  s.script = script;
  return s;
}

std::vector<StepSpec> Task1Script() {
  using K = StepSpec::Kind;
  return {Grasp(1), Valued(K::kLift, 0.1), Beside(K::kCarry, TargetSpec::Kind::kRightOf, 4),
          Simple(K::kLower), Simple(K::kRelease)};
}

const BlockState& BlockOf(const DeskState& state, int id) {
  for (const auto& b : state.blocks) {
    if (b.id == id) return b;
  }
  throw std::runtime_error("no block " + std::to_string(id));
}

Eigen::Vector3d CenterAt(const Demonstrator& demo, int id, double t_s) {
  return BlockOf(demo.StateAt(t_s), id).center_in_world;
}

const Demonstrator::StepTiming& Timing(const Demonstrator& demo, int step) {
  return demo.step_timings().at(step);
}

std::vector<double> SampleTimes(double t0_s, double t1_s) {
  std::vector<double> times;
  for (double t = t0_s; t <= t1_s + 1e-12; t += kDt) times.push_back(t);
  return times;
}

// Checks that nothing teleports, velocities are continuous, no block goes
// into the table and blocks move only while held.
void ExpectPhysical(const Scenario& scenario) {
  SCOPED_TRACE(scenario.name);
  const Demonstrator demo(scenario);
  DeskState previous = demo.StateAt(0.0);
  Eigen::Vector3d previous_palm_step = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> previous_block_steps(previous.blocks.size(), Eigen::Vector3d::Zero());
  double max_step_m = 0.0;
  double max_step_change_m = 0.0;
  for (double t : SampleTimes(kDt, demo.duration_s())) {
    const DeskState state = demo.StateAt(t);
    const Eigen::Vector3d palm_step = state.arm.palm_in_world - previous.arm.palm_in_world;
    max_step_m = std::max(max_step_m, palm_step.norm());
    max_step_change_m = std::max(max_step_change_m, (palm_step - previous_palm_step).norm());
    previous_palm_step = palm_step;
    for (size_t i = 0; i < state.blocks.size(); ++i) {
      const BlockState& b = state.blocks[i];
      const Eigen::Vector3d step = b.center_in_world - previous.blocks[i].center_in_world;
      max_step_m = std::max(max_step_m, step.norm());
      max_step_change_m = std::max(max_step_change_m, (step - previous_block_steps[i]).norm());
      previous_block_steps[i] = step;
      ASSERT_GE(b.center_in_world.z(), scenario.blocks[i].size_m / 2.0 - 1e-9)
          << "block " << b.id << " t=" << t;
      if (!b.held && !previous.blocks[i].held) {
        ASSERT_EQ(step.norm(), 0.0) << "block " << b.id << " moved while not held, t=" << t;
      }
      ASSERT_TRUE(b.world_from_block_rotation.isApprox(Eigen::Quaterniond::Identity()));
    }
    previous = state;
  }
  // The fastest thing is the arm entering (persona speed x entry factor x
  // jitter) or a shake (2 pi f A); a quarter above that allows for the
  // wobble. A change of 1 mm between consecutive 1/240 s steps is an
  // acceleration of 58 m/s^2: anything above means a jump.
  const DemonstratorOptions options;
  const DemonstratorSpec& p = scenario.demonstrator;
  const double max_speed_mps =
      1.25 * std::max(p.speed_mps * options.entry_speed_factor * (1 + options.speed_jitter),
                      2 * kPi * p.shake_hz * p.shake_amp_m * std::hypot(1.0, options.shake_z_ratio));
  EXPECT_LT(max_step_m, max_speed_mps * kDt);
  EXPECT_GT(max_step_m, 0.2 * max_speed_mps * kDt);
  EXPECT_LT(max_step_change_m, 0.001);
}

TEST(Demonstrator, LiftRaisesTheHeldBlockByTheHeight) {
  using K = StepSpec::Kind;
  const Demonstrator demo(MakeScenario({Grasp(1), Valued(K::kLift, 0.1)}));
  const auto& lift = Timing(demo, 1);
  const Eigen::Vector3d before = CenterAt(demo, 1, lift.begin_s);
  const Eigen::Vector3d after = CenterAt(demo, 1, lift.end_s);
  EXPECT_NEAR(before.z(), kSize / 2, 1e-9);
  EXPECT_NEAR(after.z() - before.z(), 0.1, 1e-9);
  EXPECT_NEAR((after - before).head<2>().norm(), 0.0, 1e-9);
  EXPECT_TRUE(BlockOf(demo.StateAt(lift.end_s), 1).held);
  EXPECT_EQ(demo.StateAt(lift.end_s).held_block, 1);
}

TEST(Demonstrator, CarryEndsBesideTheTargetAtTheGap) {
  const Demonstrator demo(MakeScenario(Task1Script()));
  const auto& carry = Timing(demo, 2);
  const Eigen::Vector3d start = CenterAt(demo, 1, carry.begin_s);
  const Eigen::Vector3d end = CenterAt(demo, 1, carry.end_s);
  EXPECT_NEAR(end.x(), -0.3 + kSize + 0.02, 1e-9);
  EXPECT_NEAR(end.y(), 0.05, 1e-9);
  EXPECT_NEAR(end.z(), start.z(), 1e-9);
  // Horizontal at its height all the way.
  for (double t : SampleTimes(carry.begin_s, carry.end_s)) {
    EXPECT_NEAR(CenterAt(demo, 1, t).z(), start.z(), 1e-9);
  }
  // Lowered onto the table and left there, the hand gone.
  const double end_s = demo.duration_s();
  EXPECT_NEAR(CenterAt(demo, 1, end_s).z(), kSize / 2, 1e-9);
  EXPECT_FALSE(BlockOf(demo.StateAt(end_s), 1).held);
  EXPECT_EQ(demo.StateAt(end_s).held_block, -1);
}

TEST(Demonstrator, CarryLeftOfUsesTheTargetsPositionAtTheTimeOfTheStep) {
  using K = StepSpec::Kind;
  const Demonstrator demo(
      MakeScenario({Grasp(4), To(K::kSlide, 0.0, -0.1), Simple(K::kRelease), Grasp(1), Valued(K::kLift, 0.08),
                    Beside(K::kCarry, TargetSpec::Kind::kLeftOf, 4)}));
  const Eigen::Vector3d end = CenterAt(demo, 1, Timing(demo, 5).end_s);
  EXPECT_NEAR(end.x(), 0.0 - kSize - 0.02, 1e-9);
  EXPECT_NEAR(end.y(), -0.1, 1e-9);
  EXPECT_NEAR(end.z(), kSize / 2 + 0.08, 1e-9);
}

TEST(Demonstrator, SlideKeepsTheBlockOnTheTable) {
  using K = StepSpec::Kind;
  DemonstratorSpec persona = TidyPersona();
  persona.path_noise_m = 0.01;
  persona.overshoot_m = 0.01;
  const Demonstrator demo(MakeScenario({Grasp(1), To(K::kSlide, 0.3, -0.1)}, persona));
  const auto& slide = Timing(demo, 1);
  for (double t : SampleTimes(slide.begin_s, slide.end_s)) {
    EXPECT_NEAR(CenterAt(demo, 1, t).z(), kSize / 2, 1e-12);
  }
  const Eigen::Vector3d end = CenterAt(demo, 1, slide.end_s);
  EXPECT_NEAR(end.x(), 0.3, 1e-9);
  EXPECT_NEAR(end.y(), -0.1, 1e-9);
}

TEST(Demonstrator, LowerEndsOnTheTable) {
  using K = StepSpec::Kind;
  const Demonstrator demo(
      MakeScenario({Grasp(3), Valued(K::kLift, 0.12), To(K::kCarry, -0.1, -0.15), Simple(K::kLower)}));
  const auto& lower = Timing(demo, 3);
  EXPECT_NEAR(CenterAt(demo, 3, lower.begin_s).z(), kSize / 2 + 0.12, 1e-9);
  const Eigen::Vector3d end = CenterAt(demo, 3, lower.end_s);
  EXPECT_NEAR(end.z(), kSize / 2, 1e-9);
  EXPECT_NEAR(end.x(), -0.1, 1e-9);
  EXPECT_NEAR(end.y(), -0.15, 1e-9);
}

TEST(Demonstrator, ShakeOscillatesAtShakeHzAndSetsTheBlockBack) {
  using K = StepSpec::Kind;
  for (double hz : {2.5, 4.0}) {
    DemonstratorSpec persona = TidyPersona();
    persona.shake_hz = hz;
    persona.shake_amp_m = 0.03;
    const Demonstrator demo(MakeScenario({Grasp(4), Valued(K::kShake, 2.0)}, persona));
    const auto& shake = Timing(demo, 1);
    const Eigen::Vector3d rest = CenterAt(demo, 4, shake.begin_s);
    double max_dx = 0.0;
    double max_rise = 0.0;
    std::vector<double> crossings;
    double previous_dx = 0.0;
    for (double t : SampleTimes(shake.begin_s, shake.end_s)) {
      const Eigen::Vector3d c = CenterAt(demo, 4, t);
      const double dx = c.x() - rest.x();
      max_dx = std::max(max_dx, std::abs(dx));
      max_rise = std::max(max_rise, c.z() - rest.z());
      if (std::abs(dx) > 1e-6) {
        if (previous_dx != 0.0 && (dx > 0) != (previous_dx > 0)) crossings.push_back(t);
        previous_dx = dx;
      }
    }
    ASSERT_GE(crossings.size(), 4u);
    const double measured_hz = (crossings.size() - 1) / 2.0 / (crossings.back() - crossings.front());
    EXPECT_NEAR(measured_hz, hz, 0.1 * hz);
    EXPECT_NEAR(max_dx, 0.03, 0.003);
    EXPECT_GT(max_rise, 0.03);
    EXPECT_LT(max_rise, 0.06);
    EXPECT_LT((CenterAt(demo, 4, shake.end_s) - rest).norm(), 1e-9);
  }
}

TEST(Demonstrator, NudgeMovesTheHeldBlockByTheOffset) {
  const Demonstrator demo(MakeScenario({Grasp(3), Nudge(0.01, -0.005)}));
  const auto& nudge = Timing(demo, 1);
  const Eigen::Vector3d moved = CenterAt(demo, 3, nudge.end_s) - CenterAt(demo, 3, nudge.begin_s);
  EXPECT_NEAR(moved.x(), 0.01, 1e-9);
  EXPECT_NEAR(moved.y(), -0.005, 1e-9);
  EXPECT_NEAR(moved.z(), 0.0, 1e-12);
}

TEST(Demonstrator, PauseHoldsStill) {
  using K = StepSpec::Kind;
  const Demonstrator demo(MakeScenario({Grasp(1), Valued(K::kLift, 0.05), Valued(K::kPause, 1.0)}));
  const auto& pause = Timing(demo, 2);
  EXPECT_NEAR(pause.end_s - pause.begin_s, 1.0, 1e-9);
  const DeskState first = demo.StateAt(pause.begin_s);
  for (double t : SampleTimes(pause.begin_s, pause.end_s)) {
    const DeskState s = demo.StateAt(t);
    EXPECT_EQ(s.arm.palm_in_world, first.arm.palm_in_world);
    EXPECT_EQ(BlockOf(s, 1).center_in_world, BlockOf(first, 1).center_in_world);
  }
}

TEST(Demonstrator, GraspHoldsTheBlockFromAboveWithTheForearmTowardsTheTeacher) {
  const Demonstrator demo(MakeScenario({Grasp(3)}));
  const auto& grasp = Timing(demo, 0);
  const DeskState s = demo.StateAt(grasp.end_s);
  EXPECT_EQ(s.held_block, 3);
  EXPECT_NEAR(s.arm.grip, 1.0, 1e-9);
  const Eigen::Vector3d block = BlockOf(s, 3).center_in_world;
  EXPECT_NEAR(s.arm.palm_in_world.x(), block.x(), 1e-9);
  // Palm high over the block and a little behind its centre, so the
  // fingertips hold the back half of the side faces.
  const DemonstratorOptions defaults;
  EXPECT_NEAR(s.arm.palm_in_world.y(), block.y() + defaults.palm_behind_fraction * kSize, 1e-9);
  EXPECT_GT(s.arm.palm_in_world.y(), block.y());
  EXPECT_NEAR(s.arm.palm_in_world.z(), block.z() + kSize / 2 + defaults.palm_above_top_m, 1e-9);
  EXPECT_LT(s.arm.wrist_in_world.y(), s.arm.palm_in_world.y());
  EXPECT_GT(s.arm.wrist_in_world.z(), s.arm.palm_in_world.z());
  EXPECT_NEAR(s.arm.elbow_in_world.y() - s.arm.wrist_in_world.y(), -0.10, 0.05);
  EXPECT_NEAR(s.arm.elbow_in_world.z() - s.arm.wrist_in_world.z(), 0.28, 0.05);
  EXPECT_TRUE(s.arm.present);
  // Out of view during the lead-in and the tail, the hand open.
  EXPECT_FALSE(demo.StateAt(0.0).arm.present);
  EXPECT_NEAR(demo.StateAt(0.0).arm.grip, 0.0, 1e-12);
  EXPECT_GE(grasp.begin_s, 0.5);
}

TEST(Demonstrator, ReleaseWithdrawsTheHandToTheTeachersEdge) {
  const Demonstrator demo(MakeScenario(Task1Script()));
  const auto& release = Timing(demo, 4);
  const DeskState s = demo.StateAt(release.end_s);
  EXPECT_NEAR(s.arm.grip, 0.0, 1e-12);
  EXPECT_LT(s.arm.palm_in_world.y(), -0.4);
  EXPECT_GT(s.arm.palm_in_world.z(), 0.15);
  EXPECT_FALSE(demo.StateAt(demo.duration_s()).arm.present);
}

TEST(Demonstrator, SameSeedGivesIdenticalMotionAndOtherSeedsDiffer) {
  const Scenario a =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  Scenario b = a;
  b.seed = a.seed + 1;
  const Demonstrator one(a), two(a), other(b);
  ASSERT_EQ(one.duration_s(), two.duration_s());
  EXPECT_NE(one.duration_s(), other.duration_s());
  double max_difference_m = 0.0;
  for (int i = 0; i < one.frame_count(); ++i) {
    const double t = one.FrameTime(i);
    const DeskState s1 = one.StateAt(t), s2 = two.StateAt(t), s3 = other.StateAt(t);
    ASSERT_EQ(s1.arm.palm_in_world, s2.arm.palm_in_world);
    ASSERT_EQ(s1.arm.grip, s2.arm.grip);
    ASSERT_EQ(s1.held_block, s2.held_block);
    for (size_t k = 0; k < s1.blocks.size(); ++k) {
      ASSERT_EQ(s1.blocks[k].center_in_world, s2.blocks[k].center_in_world);
      ASSERT_EQ(s1.blocks[k].held, s2.blocks[k].held);
    }
    max_difference_m = std::max(max_difference_m, (s1.arm.palm_in_world - s3.arm.palm_in_world).norm());
  }
  EXPECT_GT(max_difference_m, 0.01);
}

// Longest interval of [t0, t1] in which the palm moves slower than speed_mps.
double LongestStillInterval(const Demonstrator& demo, double t0_s, double t1_s, double speed_mps,
                            double* still_begin_s) {
  double longest_s = 0.0, begin_s = -1.0;
  Eigen::Vector3d previous = demo.StateAt(t0_s).arm.palm_in_world;
  for (double t : SampleTimes(t0_s + kDt, t1_s)) {
    const Eigen::Vector3d palm = demo.StateAt(t).arm.palm_in_world;
    if ((palm - previous).norm() / kDt < speed_mps) {
      if (begin_s < 0) begin_s = t;
      if (t - begin_s > longest_s) {
        longest_s = t - begin_s;
        *still_begin_s = begin_s;
      }
    } else {
      begin_s = -1.0;
    }
    previous = palm;
  }
  return longest_s;
}

// The part of step `step` in which block `id` is between 10% and 90% of the
// way along x: away from the still starts and ends of minimum-jerk moves.
std::pair<double, double> MiddleOfCarry(const Demonstrator& demo, int id, int step) {
  const auto& carry = Timing(demo, step);
  const double x0 = CenterAt(demo, id, carry.begin_s).x();
  const double x1 = CenterAt(demo, id, carry.end_s).x();
  double t0 = -1, t1 = -1;
  for (double t : SampleTimes(carry.begin_s, carry.end_s)) {
    const double progress = (CenterAt(demo, id, t).x() - x0) / (x1 - x0);
    if (t0 < 0 && progress > 0.1) t0 = t;
    if (progress < 0.9) t1 = t;
  }
  return {t0, t1};
}

TEST(Demonstrator, HesitationStopsMidWayThroughACarry) {
  DemonstratorSpec persona = TidyPersona();
  persona.hesitation = 1.0;
  const Demonstrator hesitant(MakeScenario(Task1Script(), persona));
  const auto middle = MiddleOfCarry(hesitant, 1, 2);
  double still_begin_s = 0.0;
  EXPECT_GE(LongestStillInterval(hesitant, middle.first, middle.second, 0.02, &still_begin_s), 0.15);
  const auto& carry = Timing(hesitant, 2);
  const double x_start = CenterAt(hesitant, 1, carry.begin_s).x();
  const double x_end = CenterAt(hesitant, 1, carry.end_s).x();
  const double x_still = CenterAt(hesitant, 1, still_begin_s).x();
  EXPECT_LT(x_still, x_start - 0.05);
  EXPECT_GT(x_still, x_end + 0.05);

  const Demonstrator steady(MakeScenario(Task1Script(), TidyPersona()));
  const auto steady_middle = MiddleOfCarry(steady, 1, 2);
  EXPECT_EQ(LongestStillInterval(steady, steady_middle.first, steady_middle.second, 0.02, &still_begin_s),
            0.0);
}

TEST(Demonstrator, OvershootPassesTheTargetAndSettlesBack) {
  DemonstratorSpec persona = TidyPersona();
  persona.overshoot_m = 0.015;
  const Demonstrator demo(MakeScenario(Task1Script(), persona));
  const auto& carry = Timing(demo, 2);
  const double target_x = -0.3 + kSize + 0.02;  // block 1 moves in -x
  double min_x = 1.0;
  for (double t : SampleTimes(carry.begin_s, carry.end_s)) min_x = std::min(min_x, CenterAt(demo, 1, t).x());
  EXPECT_NEAR(min_x, target_x - 0.015, 1e-6);
  EXPECT_NEAR(CenterAt(demo, 1, carry.end_s).x(), target_x, 1e-9);
}

TEST(Demonstrator, PathNoiseWobblesSidewaysAndEndsOnTarget) {
  DemonstratorSpec persona = TidyPersona();
  persona.path_noise_m = 0.01;
  const Demonstrator demo(MakeScenario(Task1Script(), persona));
  const auto& carry = Timing(demo, 2);
  double max_dy = 0.0;
  for (double t : SampleTimes(carry.begin_s, carry.end_s)) {
    max_dy = std::max(max_dy, std::abs(CenterAt(demo, 1, t).y() - 0.05));
  }
  EXPECT_NEAR(max_dy, 0.01, 1e-3);
  EXPECT_NEAR(CenterAt(demo, 1, carry.end_s).y(), 0.05, 1e-9);
}

// Time after the lift starts until the block has risen by `rise_m`.
double TimeToRise(const Demonstrator& demo, int id, int step, double rise_m) {
  const auto& lift = Timing(demo, step);
  const double z0 = CenterAt(demo, id, lift.begin_s).z();
  for (double t : SampleTimes(lift.begin_s, lift.end_s)) {
    if (CenterAt(demo, id, t).z() - z0 >= rise_m) return t - lift.begin_s;
  }
  return 1e9;
}

TEST(Demonstrator, LingerMakesTheStartOfALiftSlow) {
  DemonstratorSpec lingering = TidyPersona();
  lingering.linger_s = 2.0;
  const Demonstrator slow(MakeScenario(Task1Script(), lingering));
  const Demonstrator quick(MakeScenario(Task1Script(), TidyPersona()));
  const double slow_s = TimeToRise(slow, 1, 1, 0.02);
  const double quick_s = TimeToRise(quick, 1, 1, 0.02);
  EXPECT_GT(slow_s, quick_s + 1.0);
  // The lift still reaches its full height.
  const auto& lift = Timing(slow, 1);
  EXPECT_NEAR(CenterAt(slow, 1, lift.end_s).z(), kSize / 2 + 0.1, 1e-9);
  // Block 1 stays beside block 3 (within a block height of the table) for
  // most of the linger time.
  double near_s = 0.0;
  for (double t : SampleTimes(lift.begin_s, lift.end_s)) {
    if (CenterAt(slow, 1, t).z() < kSize / 2 + 0.025) near_s += kDt;
  }
  EXPECT_GT(near_s, 1.5);
}

TEST(Demonstrator, AlignNudgesTheBlockAfterTheRelease) {
  DemonstratorSpec aligning = TidyPersona();
  aligning.align = 1.0;
  const Demonstrator demo(MakeScenario(Task1Script(), aligning));
  const auto& release = Timing(demo, 4);
  const Eigen::Vector3d placed = CenterAt(demo, 1, release.begin_s);
  const Eigen::Vector3d aligned = CenterAt(demo, 1, release.end_s);
  const double moved_m = (aligned - placed).norm();
  EXPECT_GE(moved_m, 0.0005);
  EXPECT_LE(moved_m, 0.016);
  EXPECT_NEAR(aligned.z(), kSize / 2, 1e-12);
  // While the block moves the hand is on it.
  bool hand_on_block = false;
  Eigen::Vector3d previous = placed;
  for (double t : SampleTimes(release.begin_s, release.end_s)) {
    const DeskState s = demo.StateAt(t);
    const Eigen::Vector3d c = BlockOf(s, 1).center_in_world;
    if ((c - previous).norm() > 0) {
      EXPECT_TRUE(BlockOf(s, 1).held);
      // The hand holds it: the palm is where the grasp puts it over the block.
      const DemonstratorOptions defaults;
      EXPECT_LT((s.arm.palm_in_world - c).norm(), kSize / 2 + defaults.palm_above_top_m + kSize / 2);
      hand_on_block = true;
    }
    previous = c;
  }
  EXPECT_TRUE(hand_on_block);

  const Demonstrator tidy(MakeScenario(Task1Script(), TidyPersona()));
  const auto& tidy_release = Timing(tidy, 4);
  EXPECT_EQ(CenterAt(tidy, 1, tidy_release.begin_s), CenterAt(tidy, 1, tidy_release.end_s));
}

TEST(Demonstrator, MotionIsContinuousOnHandBuiltScenarios) {
  using K = StepSpec::Kind;
  DemonstratorSpec busy;
  busy.speed_mps = 0.4;
  busy.pause_s = 0.2;
  busy.hesitation = 1.0;
  busy.path_noise_m = 0.01;
  busy.overshoot_m = 0.02;
  busy.linger_s = 1.0;
  busy.align = 1.0;
  busy.shake_hz = 5.0;
  busy.shake_amp_m = 0.03;
  std::vector<StepSpec> script = Task1Script();
  script.insert(script.begin() + 1, Valued(K::kShake, 1.0));
  script.push_back(Grasp(3));
  script.push_back(To(K::kSlide, 0.2, -0.2));
  script.push_back(Nudge(0.005, 0.0));
  script.push_back(Valued(K::kPause, 0.5));
  script.push_back(Simple(K::kRelease));
  ExpectPhysical(MakeScenario(script, busy));
  ExpectPhysical(MakeScenario(Task1Script()));
}

TEST(Demonstrator, ExampleScenariosRunPhysicallyAndEndWhereTheScriptSays) {
  const Scenario task1 =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  const Scenario task2 =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task2-example.json");
  ExpectPhysical(task1);
  ExpectPhysical(task2);

  const Demonstrator one(task1);
  EXPECT_EQ(one.step_timings().size(), task1.script.size());
  EXPECT_EQ(one.frame_count(), static_cast<int>(std::floor(one.duration_s() * task1.fps + 1e-9)) + 1);
  EXPECT_NEAR(one.FrameTime(30), 1.0, 1e-12);
  for (size_t i = 1; i < one.step_timings().size(); ++i) {
    EXPECT_GE(one.step_timings()[i].begin_s, one.step_timings()[i - 1].end_s);
  }
  // Block 1 right of block 4 at -0.3, then block 4 right of block 1 (align
  // nudges may add up to 16 mm).
  const DeskState end1 = one.StateAt(one.duration_s());
  const Eigen::Vector3d block1 = BlockOf(end1, 1).center_in_world;
  const Eigen::Vector3d block4 = BlockOf(end1, 4).center_in_world;
  EXPECT_NEAR(block1.x(), -0.22, 0.017);
  EXPECT_NEAR(block4.x(), block1.x() + 0.08, 0.017);
  EXPECT_NEAR(block1.z(), 0.03, 1e-9);
  EXPECT_NEAR(block4.z(), 0.03, 1e-9);

  const Demonstrator two(task2);
  const DeskState end2 = two.StateAt(two.duration_s());
  EXPECT_NEAR(BlockOf(end2, 3).center_in_world.x(), 0.05, 0.017);
  EXPECT_NEAR(BlockOf(end2, 1).center_in_world.x(), BlockOf(end2, 4).center_in_world.x() + 0.08, 0.017);
  // Block 4 was shaken and set back where it was.
  EXPECT_NEAR((BlockOf(end2, 4).center_in_world - Eigen::Vector3d(-0.1, 0.05, 0.03)).norm(), 0.0, 0.017);
  // Blocks not in the script never move.
  EXPECT_EQ(BlockOf(end2, 2).center_in_world, Eigen::Vector3d(-0.3, -0.12, 0.03));
  EXPECT_EQ(BlockOf(end1, 3).center_in_world, Eigen::Vector3d(0.08, 0.05, 0.03));
}

TEST(Demonstrator, StateIsClampedOutsideTheDemonstration) {
  const Demonstrator demo(MakeScenario(Task1Script()));
  EXPECT_EQ(demo.StateAt(-1.0).arm.palm_in_world, demo.StateAt(0.0).arm.palm_in_world);
  EXPECT_EQ(demo.StateAt(demo.duration_s() + 5).arm.palm_in_world,
            demo.StateAt(demo.duration_s()).arm.palm_in_world);
  EXPECT_EQ(demo.StateAt(-1.0).t_s, 0.0);
}

TEST(DemonstratorOptions, CheckNamesTheOffendingField) {
  DemonstratorOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.min_segment_s = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("min_segment_s"), std::string::npos);
  try {
    const Demonstrator demo(MakeScenario(Task1Script()), options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_segment_s"), std::string::npos);
  }
}

TEST(TruthJson, RoundTripsEveryFrame) {
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_RESOURCE_DIR) + "/scenarios/task2-example.json");
  const Demonstrator demo(scenario);
  const std::string path = ::testing::TempDir() + "/heed_truth_roundtrip.json";
  const Status written = WriteTruthJson(scenario, demo, path);
  ASSERT_TRUE(written.ok()) << written.message();
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());

  Truth truth;
  const Status read = ReadTruthJson(path, &truth);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(truth.fps, 30.0);
  ASSERT_EQ(static_cast<int>(truth.frames.size()), demo.frame_count());
  bool some_held = false;
  for (int i = 0; i < demo.frame_count(); i += 7) {
    const TruthFrame& frame = truth.frames[i];
    const DeskState state = demo.StateAt(demo.FrameTime(i));
    EXPECT_EQ(frame.frame, i);
    EXPECT_DOUBLE_EQ(frame.t_s, i / 30.0);
    EXPECT_LT((frame.hand_in_world - state.arm.palm_in_world).norm(), 1e-6);
    ASSERT_EQ(frame.blocks.size(), state.blocks.size());
    for (size_t k = 0; k < frame.blocks.size(); ++k) {
      EXPECT_EQ(frame.blocks[k].id, state.blocks[k].id);
      EXPECT_EQ(frame.blocks[k].held, state.blocks[k].held);
      EXPECT_LT((frame.blocks[k].position_in_world - state.blocks[k].center_in_world).norm(), 1e-6);
      some_held = some_held || frame.blocks[k].held;
    }
  }
  EXPECT_TRUE(some_held);
  std::remove(path.c_str());
}

TEST(TruthJson, WritesTheDocumentedLayout) {
  const Scenario scenario = MakeScenario({Grasp(1)});
  const Demonstrator demo(scenario);
  const std::string path = ::testing::TempDir() + "/heed_truth_layout.json";
  ASSERT_TRUE(WriteTruthJson(scenario, demo, path).ok());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("{\"fps\":30,\"frames\":[{\"frame\":0,\"t\":0.0,\"blocks\":[{\"id\":4,"
                       "\"position\":[-0.3,0.05,0.03],\"held\":false},",
                       0),
            0u)
      << text.substr(0, 200);
  EXPECT_NE(text.find("\"hand\":[0.2,-0.75,0.4]}"), std::string::npos);
  std::remove(path.c_str());
}

TEST(TruthJson, UnwritablePathFailsWithAMessageAndLeavesNoFile) {
  const Scenario scenario = MakeScenario({Grasp(1)});
  const Demonstrator demo(scenario);
  const std::string path = ::testing::TempDir() + "/no-such-dir-heed/truth.json";
  const Status status = WriteTruthJson(scenario, demo, path);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("no-such-dir-heed/truth.json"), std::string::npos) << status.message();
  EXPECT_FALSE(std::ifstream(path).good());
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
}

TEST(TruthJson, RenameOntoADirectoryFailsAndKeepsNoTemporary) {
  const Scenario scenario = MakeScenario({Grasp(1)});
  const Demonstrator demo(scenario);
  // The target is an existing non-empty directory: the temporary file is
  // written, the rename fails, and the temporary must be cleaned up.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "heed_truth_target_dir";
  std::filesystem::create_directories(dir / "inside");
  const Status status = WriteTruthJson(scenario, demo, dir.string());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("heed_truth_target_dir"), std::string::npos) << status.message();
  EXPECT_FALSE(std::filesystem::exists(dir.string() + ".tmp"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "inside"));
  std::filesystem::remove_all(dir);
}

TEST(TruthJson, ReadNamesWhatIsWrong) {
  const std::string path = ::testing::TempDir() + "/heed_truth_bad.json";
  {
    std::ofstream out(path);
    out << R"({"fps": 30, "frames": [{"frame": 0, "t": 0.0, "blocks": [{"id": 1, "position": [1, 2], "held": false}],
              "hand": [0, 0, 0]}]})";
  }
  Truth truth;
  Status status = ReadTruthJson(path, &truth);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("frames[0].blocks[0].position"), std::string::npos) << status.message();
  {
    std::ofstream out(path);
    out << "{\"fps\": 30, \"frames\": [";
  }
  status = ReadTruthJson(path, &truth);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not valid JSON"), std::string::npos) << status.message();
  status = ReadTruthJson(path + ".missing", &truth);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find(".missing"), std::string::npos);
  std::remove(path.c_str());
}

StepSpec Bump(int id, double dx, double dy) {
  StepSpec s;
  s.kind = StepSpec::Kind::kBump;
  s.block = id;
  s.bump_by = Eigen::Vector2d(dx, dy);
  return s;
}

// When block `id` moves, sampled at kDt: the first and the last sample
// at which it is somewhere else than at the previous one.
std::pair<double, double> MovingSpan(const Demonstrator& demo, int id) {
  double first = -1, last = -1;
  Eigen::Vector3d previous = CenterAt(demo, id, 0.0);
  for (double t : SampleTimes(kDt, demo.duration_s())) {
    const Eigen::Vector3d now = CenterAt(demo, id, t);
    if ((now - previous).norm() > 0) {
      if (first < 0) first = t - kDt;
      last = t;
    }
    previous = now;
  }
  return {first, last};
}

TEST(Demonstrator, BumpSlidesTheBlockByTheOffsetWithoutTurningOrBeingHeld) {
  for (const Eigen::Vector2d& by : {Eigen::Vector2d(0.03, 0.02), Eigen::Vector2d(-0.04, 0.0),
                                    Eigen::Vector2d(0.0, -0.05), Eigen::Vector2d(0.0, 0.06)}) {
    SCOPED_TRACE(by.transpose());
    const Demonstrator demo(MakeScenario({Bump(3, by.x(), by.y())}));
    const Eigen::Vector3d start(0.05, 0.05, kSize / 2);
    EXPECT_EQ(CenterAt(demo, 3, 0.0), start);
    const Eigen::Vector3d end = CenterAt(demo, 3, demo.duration_s());
    EXPECT_NEAR((end - start - Eigen::Vector3d(by.x(), by.y(), 0)).norm(), 0.0, 1e-9);
    ASSERT_EQ(demo.bumps().size(), 1u);
    const Demonstrator::BumpTiming& bump = demo.bumps()[0];
    EXPECT_EQ(bump.step, 0);
    EXPECT_EQ(bump.block, 3);
    EXPECT_NEAR((bump.from - start).norm(), 0.0, 1e-12);
    EXPECT_NEAR((bump.to - end).norm(), 0.0, 1e-12);
    // The block moves only between the touch and the stop, 0.2 to 0.5 s,
    // along a straight line on the table, never held, never turned.
    const auto [first, last] = MovingSpan(demo, 3);
    EXPECT_NEAR(first, bump.begin_s, 2 * kDt);
    EXPECT_NEAR(last, bump.end_s, 2 * kDt);
    EXPECT_GE(bump.end_s - bump.begin_s, 0.2);
    EXPECT_LE(bump.end_s - bump.begin_s, 0.5);
    bool flagged = false;
    for (double t : SampleTimes(0.0, demo.duration_s())) {
      const DeskState state = demo.StateAt(t);
      const BlockState& b = BlockOf(state, 3);
      ASSERT_FALSE(b.held);
      ASSERT_EQ(state.held_block, -1);
      ASSERT_TRUE(b.world_from_block_rotation.isApprox(Eigen::Quaterniond::Identity()));
      ASSERT_NEAR(b.center_in_world.z(), kSize / 2, 1e-12);
      const Eigen::Vector3d moved = b.center_in_world - start;
      ASSERT_NEAR(moved.head<2>().norm() * by.norm(), moved.head<2>().dot(by), 1e-9)
          << "off the line, t=" << t;
      flagged = flagged || state.bumped_block == 3;
      // The other blocks stay put.
      ASSERT_EQ(BlockOf(state, 4).center_in_world, Eigen::Vector3d(-0.3, 0.05, kSize / 2));
    }
    EXPECT_TRUE(flagged);
    // The hand is at the block when it starts to slide: low, on the side
    // the push comes from, and then leaves for the teacher's edge.
    const DeskState touch = demo.StateAt(bump.begin_s);
    const Eigen::Vector3d palm_from_block = touch.arm.palm_in_world - start;
    EXPECT_LT(palm_from_block.head<2>().dot(by), 0.0);
    EXPECT_LT(palm_from_block.head<2>().norm(), kSize / 2 + 0.08 + 1e-9);
    EXPECT_LT(touch.arm.palm_in_world.z(), kSize);
    EXPECT_TRUE(touch.arm.present);
    EXPECT_DOUBLE_EQ(touch.arm.grip, 0.0);
  }
}

TEST(Demonstrator, BumpSlideTimeDependsOnThePersonaAndTheSeed) {
  DemonstratorSpec fast = TidyPersona(), slow = TidyPersona();
  fast.speed_mps = 0.45;
  slow.speed_mps = 0.12;
  auto slide_s = [](const DemonstratorSpec& p, long long seed) {
    const Demonstrator demo(MakeScenario({Bump(1, 0.02, 0.0)}, p, seed));
    return demo.bumps().at(0).end_s - demo.bumps().at(0).begin_s;
  };
  EXPECT_LT(slide_s(fast, 7), slide_s(slow, 7));
  EXPECT_NE(slide_s(fast, 7), slide_s(fast, 8));
  for (long long seed = 1; seed < 8; ++seed) {
    for (const auto& p : {fast, slow}) {
      EXPECT_GE(slide_s(p, seed), 0.2);
      EXPECT_LE(slide_s(p, seed), 0.5);
    }
  }
}

TEST(Demonstrator, LaterStepsFindABumpedBlockWhereTheBumpLeftIt) {
  using K = StepSpec::Kind;
  const Demonstrator demo(MakeScenario({Bump(4, 0.0, 0.03), Grasp(1), Valued(K::kLift, 0.1),
                                        Beside(K::kCarry, TargetSpec::Kind::kRightOf, 4), Simple(K::kLower),
                                        Simple(K::kRelease)}));
  const Eigen::Vector3d four = CenterAt(demo, 4, demo.duration_s());
  EXPECT_NEAR((four - Eigen::Vector3d(-0.3, 0.08, kSize / 2)).norm(), 0.0, 1e-9);
  const Eigen::Vector3d one = CenterAt(demo, 1, Timing(demo, 4).end_s);
  EXPECT_NEAR(one.x(), -0.3 + kSize + 0.02, 1e-9);
  EXPECT_NEAR(one.y(), 0.08, 1e-9);
  // The bump comes and goes before the grasp begins.
  EXPECT_LE(demo.bumps().at(0).end_s, Timing(demo, 1).begin_s);
}

TEST(Demonstrator, BumpLeavesTheRandomnessOfOtherStepsAlone) {
  // A scenario without bumps moves exactly as before bumps existed: the
  // first steps of a script with a bump at its end are identical to the
  // same script without it.
  const Demonstrator plain(MakeScenario(Task1Script()));
  std::vector<StepSpec> script = Task1Script();
  script.push_back(Bump(3, 0.02, 0.0));
  const Demonstrator bumped(MakeScenario(script));
  const double until_s = Timing(plain, 4).end_s;
  for (double t : SampleTimes(0.0, until_s)) {
    ASSERT_EQ(plain.StateAt(t).arm.palm_in_world, bumped.StateAt(t).arm.palm_in_world) << t;
  }
}

TEST(Demonstrator, AZeroBumpBrushesTheBlockWithoutMovingIt) {
  const Demonstrator demo(MakeScenario({Bump(3, 0.0, 0.0)}));
  EXPECT_EQ(CenterAt(demo, 3, demo.duration_s()), Eigen::Vector3d(0.05, 0.05, kSize / 2));
  EXPECT_LT(demo.duration_s(), 10.0);
  ASSERT_EQ(demo.bumps().size(), 1u);
  EXPECT_LE(demo.bumps()[0].end_s - demo.bumps()[0].begin_s, 0.5);
}

Scenario WithBystander(double start_s, double duration_s, Eigen::Vector2d from, Eigen::Vector2d to,
                       double height_m) {
  Scenario s = MakeScenario(Task1Script());
  BystanderSpec b;
  b.start_s = start_s;
  b.duration_s = duration_s;
  b.from = from;
  b.to = to;
  b.height_m = height_m;
  s.bystanders.push_back(b);
  return s;
}

TEST(Demonstrator, BystanderSweepsFromToAtTheHeightAndTouchesNothing) {
  const Scenario scenario = WithBystander(0.5, 2.0, {-0.35, -0.05}, {0.2, 0.0}, 0.18);
  const Demonstrator demo(scenario);
  const Demonstrator alone(MakeScenario(Task1Script()));
  ASSERT_EQ(demo.bystander_timings().size(), 1u);
  const Demonstrator::BystanderTiming w = demo.bystander_timings()[0];
  const double begin_s = Timing(demo, 0).begin_s + 0.5;
  EXPECT_NEAR(w.sweep_begin_s, begin_s, 1e-12);
  EXPECT_NEAR(w.sweep_end_s, begin_s + 2.0, 1e-12);
  EXPECT_NEAR(w.enter_s, begin_s - kBystanderReachS, 1e-12);
  EXPECT_NEAR(w.leave_s, begin_s + 2.0 + kBystanderReachS, 1e-12);
  EXPECT_GE(demo.duration_s(), w.leave_s);

  auto bystander = [&](double t) { return demo.StateAt(t).bystander; };
  EXPECT_FALSE(bystander(w.enter_s - 0.01).present);
  EXPECT_FALSE(bystander(w.leave_s + 0.01).present);
  EXPECT_EQ(demo.StateAt(w.leave_s + 0.01).bystander_index, -1);
  EXPECT_NEAR((bystander(w.sweep_begin_s).palm_in_world - Eigen::Vector3d(-0.35, -0.05, 0.18)).norm(), 0,
              1e-9);
  EXPECT_NEAR((bystander(w.sweep_end_s).palm_in_world - Eigen::Vector3d(0.2, 0.0, 0.18)).norm(), 0, 1e-9);
  double previous_progress = -1;
  for (double t : SampleTimes(w.sweep_begin_s, w.sweep_end_s)) {
    const DeskState state = demo.StateAt(t);
    const ArmState& arm = state.bystander;
    ASSERT_TRUE(arm.present);
    EXPECT_EQ(state.bystander_index, 0);
    // On the line from -> to, at the height, always onwards.
    const Eigen::Vector2d along = Eigen::Vector2d(0.55, 0.05).normalized();
    const Eigen::Vector2d rel = arm.palm_in_world.head<2>() - Eigen::Vector2d(-0.35, -0.05);
    ASSERT_NEAR(arm.palm_in_world.z(), 0.18, 1e-12);
    ASSERT_NEAR(rel.x() * along.y() - rel.y() * along.x(), 0.0, 1e-9);
    ASSERT_GE(rel.dot(along), previous_progress - 1e-12);
    previous_progress = rel.dot(along);
    // The arm comes from the far (+y) side, and holds nothing.
    EXPECT_GT(arm.elbow_in_world.y(), arm.wrist_in_world.y());
    EXPECT_GT(arm.wrist_in_world.y(), arm.palm_in_world.y());
    EXPECT_GT(arm.shoulder_from_elbow_m.y(), 0.0);
    EXPECT_DOUBLE_EQ(arm.grip, 0.0);
  }
  // Entering and leaving: from beyond the far edge, above the sweep height.
  for (double t : SampleTimes(w.enter_s + 1e-6, w.leave_s - 1e-6)) {
    const ArmState arm = bystander(t);
    ASSERT_TRUE(arm.present);
    ASSERT_GE(arm.palm_in_world.z(), 0.18 - 1e-12);
    ASSERT_LE(arm.palm_in_world.y(), 0.4 + DemonstratorOptions().bystander_off_edge_m + 1e-9);
  }
  EXPECT_GT(bystander(w.enter_s + 1e-6).palm_in_world.y(), 0.4);
  // The demonstrator and the blocks move exactly as without the bystander.
  for (double t : SampleTimes(0.0, alone.duration_s())) {
    const DeskState a = alone.StateAt(t), b = demo.StateAt(t);
    ASSERT_EQ(a.arm.palm_in_world, b.arm.palm_in_world) << t;
    for (size_t i = 0; i < a.blocks.size(); ++i)
      ASSERT_EQ(a.blocks[i].center_in_world, b.blocks[i].center_in_world);
  }
}

TEST(Demonstrator, ABystanderStillWithdrawingLengthensTheDemonstration) {
  const Demonstrator alone(MakeScenario(Task1Script()));
  const double script_s = Timing(alone, 4).end_s - Timing(alone, 0).begin_s;
  const Demonstrator demo(WithBystander(script_s - 1.0, 1.0, {0.0, 0.0}, {0.1, 0.0}, 0.2));
  EXPECT_GE(demo.duration_s(), demo.bystander_timings()[0].leave_s);
  EXPECT_TRUE(demo.StateAt(demo.bystander_timings()[0].sweep_end_s).bystander.present);
}

TEST(TruthJson, RecordsBumpsAndBystanders) {
  Scenario scenario = WithBystander(0.5, 1.5, {-0.3, -0.05}, {0.2, -0.05}, 0.2);
  scenario.script.push_back(Bump(3, 0.0, 0.04));
  const Demonstrator demo(scenario);
  const std::string path = ::testing::TempDir() + "/heed_truth_distractions.json";
  ASSERT_TRUE(WriteTruthJson(scenario, demo, path).ok());
  Truth truth;
  const Status read = ReadTruthJson(path, &truth);
  std::remove(path.c_str());
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(truth.bumps.size(), 1u);
  EXPECT_EQ(truth.bumps[0].step, 5);
  EXPECT_EQ(truth.bumps[0].block, 3);
  EXPECT_NEAR(truth.bumps[0].begin_s, demo.bumps()[0].begin_s, 1e-12);
  EXPECT_NEAR((truth.bumps[0].to - truth.bumps[0].from - Eigen::Vector3d(0, 0.04, 0)).norm(), 0.0, 2e-6);
  ASSERT_EQ(truth.bystanders.size(), 1u);
  EXPECT_NEAR((truth.bystanders[0].from - Eigen::Vector3d(-0.3, -0.05, 0.2)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(truth.bystanders[0].leave_s, demo.bystander_timings()[0].leave_s, 1e-12);
  int bumped_frames = 0, bystander_frames = 0;
  for (const TruthFrame& frame : truth.frames) {
    const DeskState state = demo.StateAt(frame.t_s);
    for (const TruthBlock& b : frame.blocks) bumped_frames += b.bumped ? 1 : 0;
    EXPECT_EQ(frame.bystander, state.bystander_index);
    if (frame.bystander >= 0) {
      ++bystander_frames;
      EXPECT_LT((frame.bystander_arm.palm_in_world - state.bystander.palm_in_world).norm(), 1e-6);
      EXPECT_LT((frame.bystander_arm.elbow_in_world - state.bystander.elbow_in_world).norm(), 1e-6);
    }
  }
  // 0.2-0.5 s of sliding at 30 fps; 1.5 s of sweep plus the reach in and out.
  EXPECT_GE(bumped_frames, 5);
  EXPECT_LE(bumped_frames, 16);
  EXPECT_GE(bystander_frames, static_cast<int>((1.5 + 2 * kBystanderReachS) * 30) - 1);
}

}  // namespace
}  // namespace heed
