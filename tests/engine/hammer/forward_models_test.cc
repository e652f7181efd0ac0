#include "engine/hammer/forward_models.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/hammer/block_motion.h"

namespace heed {
namespace {

constexpr double kFps = 30;

// Feeds a tracker the positions p(t) for frames 0..n-1 with Gaussian noise
// and returns the estimates of the last two horizons.
struct Track {
  BlockMotionTracker tracker;
  std::mt19937 rng{7};
  void Feed(const std::vector<Eigen::Vector3d>& positions, double noise_m = 0.002) {
    std::normal_distribution<double> g(0, noise_m);
    for (size_t i = 0; i < positions.size(); ++i) {
      TrackedBlock b;
      b.id = 1;
      b.size_m = 0.06;
      b.ever_seen = true;
      b.seen_by = 2;
      b.position_in_world = positions[i] + Eigen::Vector3d(g(rng), g(rng), g(rng));
      tracker.Update(b, frame, frame / kFps);
      ++frame;
    }
  }
  int frame = 0;
};

std::vector<Eigen::Vector3d> Line(const Eigen::Vector3d& from, const Eigen::Vector3d& velocity_mps,
                                  int frames) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < frames; ++i) out.push_back(from + velocity_mps * (i / kFps));
  return out;
}

const Eigen::Vector3d kOnTable(0.1, 0.05, 0.03);

ForwardVerdict Move(Primitive p, const Track& t, const ForwardModelOptions& o = {}) {
  const BlockMotion& now = t.tracker.current();
  return PredictMove(p, t.tracker.AtOrBefore(now.t_s - o.prediction_horizon_s), now, o);
}

// A block rising at 0.2 m/s: moveUp predicts it; moveDown and moveLeft do
// not. The prediction is the position one horizon ago plus 0.2 m/s along +z.
TEST(ForwardModels, RisingBlockIsAMoveUp) {
  Track t;
  t.Feed(Line(kOnTable, {0, 0, 0.2}, 20));
  EXPECT_TRUE(Move(Primitive::kMoveUp, t).correct);
  EXPECT_FALSE(Move(Primitive::kMoveDown, t).correct);
  EXPECT_FALSE(Move(Primitive::kMoveLeft, t).correct);
  EXPECT_FALSE(Move(Primitive::kMoveRight, t).correct);
  const ForwardVerdict v = Move(Primitive::kMoveUp, t);
  EXPECT_NEAR(v.predicted_position_m.z(), v.observed_position_m.z(), 0.005);
}

// A diagonal carry (left and away from the teacher at 45 degrees, a little
// wobble in z) is a moveLeft, not a moveUp or moveRight.
TEST(ForwardModels, DiagonalCarryIsOneLateralMove) {
  Track t;
  t.Feed(Line(kOnTable + Eigen::Vector3d(0, 0, 0.1), {-0.2, 0.2, 0.01}, 20));
  EXPECT_TRUE(Move(Primitive::kMoveLeft, t).correct);
  EXPECT_FALSE(Move(Primitive::kMoveRight, t).correct);
  EXPECT_FALSE(Move(Primitive::kMoveUp, t).correct);
}

// A carry straight away from the teacher is no lateral move.
TEST(ForwardModels, CarryAlongYIsNotLateral) {
  Track t;
  t.Feed(Line(kOnTable + Eigen::Vector3d(0, 0, 0.1), {-0.03, 0.25, 0}, 20));
  EXPECT_FALSE(Move(Primitive::kMoveLeft, t).correct);
}

// A still block (noise only) is predicted by no move model.
TEST(ForwardModels, StillBlockIsNoMove) {
  Track t;
  t.Feed(Line(kOnTable, {0, 0, 0}, 20));
  for (Primitive p :
       {Primitive::kMoveUp, Primitive::kMoveDown, Primitive::kMoveLeft, Primitive::kMoveRight}) {
    EXPECT_FALSE(Move(p, t).correct) << PrimitiveName(p);
  }
}

// A slow drift below the noise margin (a few mm over the window) is no move.
TEST(ForwardModels, DriftBelowNoiseIsNoMove) {
  Track t;
  t.Feed(Line(kOnTable, {0.01, 0, 0}, 20));
  EXPECT_FALSE(Move(Primitive::kMoveRight, t).correct);
}

// A block that stops abruptly no longer keeps the predicted pace.
TEST(ForwardModels, StoppingBlockFailsThePacePrediction) {
  Track t;
  std::vector<Eigen::Vector3d> p = Line(kOnTable, {0.3, 0, 0}, 15);
  for (int i = 0; i < 4; ++i) p.push_back(p.back());
  t.Feed(p, 0.0005);
  EXPECT_FALSE(Move(Primitive::kMoveRight, t).correct);
}

// The spot beside b is one block width plus the gap along x, at b's y, z.
TEST(ForwardModels, PlaceSpot) {
  BlockMotion a, b;
  a.size_m = 0.06;
  b.size_m = 0.06;
  b.position_m = Eigen::Vector3d(-0.3, 0.05, 0.03);
  ForwardModelOptions o;
  EXPECT_TRUE(PlaceSpot(Primitive::kPlaceRightOf, a, b, o).isApprox(Eigen::Vector3d(-0.22, 0.05, 0.03)));
  EXPECT_TRUE(PlaceSpot(Primitive::kPlaceLeftOf, a, b, o).isApprox(Eigen::Vector3d(-0.38, 0.05, 0.03)));
}

BlockMotion Reference(const Eigen::Vector3d& at) {
  Track t;
  t.Feed(Line(at, {0, 0, 0}, 10));
  return t.tracker.current();
}

ForwardVerdict Place(Primitive p, const Track& t, const BlockMotion& ref) {
  ForwardModelOptions o;
  const BlockMotion& now = t.tracker.current();
  return PredictPlace(p, t.tracker.AtOrBefore(now.t_s - o.prediction_horizon_s), now, ref, o);
}

// Block a lowered onto the spot right of b: correct during the last
// centimetres of the approach and while it rests there; placeLeftOf(a, b)
// is wrong throughout.
TEST(ForwardModels, PlaceCorrectWhileApproachingAndResting) {
  const BlockMotion ref = Reference({-0.3, 0.05, 0.03});
  const Eigen::Vector3d spot(-0.22, 0.05, 0.03);
  Track t;
  t.Feed(Line(spot + Eigen::Vector3d(0, 0, 0.15), {0, 0, -0.2}, 12));  // 7.7 cm above
  EXPECT_FALSE(Place(Primitive::kPlaceRightOf, t, ref).correct);       // far: outside the band
  t.Feed(Line(spot + Eigen::Vector3d(0, 0, 0.02), {0, 0, -0.2}, 3));   // 1 cm above, coming down
  EXPECT_TRUE(Place(Primitive::kPlaceRightOf, t, ref).correct);
  t.Feed(Line(spot, {0, 0, 0}, 15));  // resting at the spot
  EXPECT_TRUE(Place(Primitive::kPlaceRightOf, t, ref).correct);
  EXPECT_FALSE(Place(Primitive::kPlaceLeftOf, t, ref).correct);
  EXPECT_LT(Place(Primitive::kPlaceRightOf, t, ref).spot_distance_m, 0.01);
}

// Block a carried over b at height is not being placed beside it, although
// its distance to the spot shrinks.
TEST(ForwardModels, PassingOverAtHeightIsNoPlace) {
  const BlockMotion ref = Reference({-0.09, 0.05, 0.03});
  Track t;
  t.Feed(Line({0.1, 0.05, 0.13}, {-0.25, 0, 0}, 20));
  EXPECT_FALSE(Place(Primitive::kPlaceLeftOf, t, ref).correct);
  EXPECT_FALSE(Place(Primitive::kPlaceRightOf, t, ref).correct);
}

// Lifting away from the spot: the distance grows, the prediction is wrong
// once a has left the band.
TEST(ForwardModels, LeavingTheSpotIsNoPlace) {
  const BlockMotion ref = Reference({0.08, 0.05, 0.03});
  Track t;
  t.Feed(Line({0.16, 0.05, 0.03}, {0, 0, 0.2}, 12));
  EXPECT_FALSE(Place(Primitive::kPlaceRightOf, t, ref).correct);
}

TEST(ForwardModels, OptionsCheckNamesTheField) {
  ForwardModelOptions o;
  o.proximity_band_m = 0;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("proximity_band_m"), std::string::npos);
}

}  // namespace
}  // namespace heed
