#include "engine/hammer/confidence.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

// Eq. (2) with N_r = rewards before this one: five correct predictions add
// 1, 2, 3, 4, 5, so the running value is 1, 3, 6, 10, 15; with eps = 10 it
// is reported as 0, 0, 0, 10, 15 (10 is not under eps).
TEST(Confidence, FiveCorrectPredictions) {
  Confidence c;
  const double running[] = {1, 3, 6, 10, 15};
  const double reported[] = {0, 0, 0, 10, 15};
  for (int i = 0; i < 5; ++i) {
    c.Update(true);
    EXPECT_EQ(c.running(), running[i]) << i;
    EXPECT_EQ(c.Reported(10), reported[i]) << i;
    EXPECT_EQ(c.rewards(), i + 1);
  }
}

// After 5 rewards (15, N_r = 5) a wrong prediction costs 1 + 5 = 6: 9,
// reported 0; the next costs 6 again: 3; the next would give -3, floored to
// 0, and N_r resets, so the next correct one adds 1 again.
TEST(Confidence, WrongPredictionsLoseFastAndFloorAtZero) {
  Confidence c;
  for (int i = 0; i < 5; ++i) c.Update(true);
  c.Update(false);
  EXPECT_EQ(c.running(), 9);
  EXPECT_EQ(c.Reported(10), 0);
  EXPECT_EQ(c.rewards(), 5);
  c.Update(false);
  EXPECT_EQ(c.running(), 3);
  c.Update(false);
  EXPECT_EQ(c.running(), 0);
  EXPECT_EQ(c.rewards(), 0);
  c.Update(true);
  EXPECT_EQ(c.running(), 1);
}

// Mixed: +1 (1), +2 (3), -3 (0, reset), +1 (1), +2 (3), +3 (6), +4 (10),
// -5 (5), +5 (10): N_r is not reset while the value stays above 0.
TEST(Confidence, MixedSequence) {
  Confidence c;
  const bool correct[] = {true, true, false, true, true, true, true, false, true};
  const double running[] = {1, 3, 0, 1, 3, 6, 10, 5, 10};
  for (int i = 0; i < 9; ++i) {
    c.Update(correct[i]);
    EXPECT_EQ(c.running(), running[i]) << i;
  }
}

TEST(Confidence, EpsilonZeroReportsTheRunningValue) {
  Confidence c;
  c.Update(true);
  EXPECT_EQ(c.Reported(0), 1);
}

// Eq. (3): conf_ratio = conf_max / (2 mu). Models at 60, 0, 0, 0, 0, 0:
// mu = 10, ratio 3. At 60, 30, 30, 0: mu = 30, ratio 1 (not a clear lead).
TEST(Confidence, ConfRatio) {
  EXPECT_DOUBLE_EQ(ConfRatio(60, 60.0 / 6, 2), 3.0);
  EXPECT_DOUBLE_EQ(ConfRatio(60, (60 + 30 + 30 + 0) / 4.0, 2), 1.0);
  EXPECT_DOUBLE_EQ(ConfRatio(57, 10, 2), 2.85);
  EXPECT_EQ(ConfRatio(10, 0, 2), 0.0);
}

}  // namespace
}  // namespace heed
