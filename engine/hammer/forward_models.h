#pragma once

#include <string>

#include <Eigen/Core>

#include "engine/hammer/block_motion.h"
#include "engine/hammer/primitive.h"

namespace heed {

// Tunables of the hand-coded forward models (paper, section III-B.2: "a set
// of inverse-forward models were hand-coded as done in [4]").
struct ForwardModelOptions {
  // How far ahead a forward model predicts: the prediction made from the
  // estimate this long ago is verified against the current one
  // (s, default 0.1 = 3 frames at 30 fps).
  double prediction_horizon_s = 0.1;
  // "Mostly along that direction": the displacement along a move's axis
  // must be at least this many times the displacement across it, in the
  // x-z plane (default 1.0, i.e. within 45 degrees).
  double dominance = 1.0;
  // A lateral move also needs |dx| >= this * |dy|, so a carry straight away
  // from the teacher is not a moveLeft/Right; a diagonal carry is
  // (default 0.3).
  double lateral_min_fraction_of_y = 0.3;
  // "At its recent speed": the speed along the axis now must be at least
  // this fraction of the speed predicted from the estimate one horizon ago;
  // a block that is stopping is not continuing the move (default 0.5).
  double keep_speed_fraction = 0.5;
  // Gap between the faces of a placed block and its reference at the spot
  // beside it (m, default 0.02, the scenario spec's default "gap").
  double place_gap_m = 0.02;
  // A placed block is at the spot beside its reference when its centre is
  // within this distance of it, in 3-D (m, default 0.025).
  double proximity_band_m = 0.025;

  bool Check(std::string* error) const;
};

// What a forward model predicted for the actor and how it compares with
// what was observed.
struct ForwardVerdict {
  bool correct = false;
  // The actor's position the forward model predicted for now, from the
  // estimate one horizon ago.
  Eigen::Vector3d predicted_position_m = Eigen::Vector3d::Zero();
  // The actor's fitted position now.
  Eigen::Vector3d observed_position_m = Eigen::Vector3d::Zero();
  // Place models: the spot beside the reference, and the actor's distance
  // to it now (m); 0 for moves.
  Eigen::Vector3d spot_m = Eigen::Vector3d::Zero();
  double spot_distance_m = 0;
};

// The unit direction of a move primitive in the world frame (+-z, +-x);
// zero for places.
Eigen::Vector3d MoveDirection(Primitive primitive);

// Forward model of moveUp/Down/Left/Right(b).
// Predicts: b's position now = its position one horizon ago plus the move's
// direction times b's recent speed along it (never negative) times the
// elapsed time.
// Correct when the observed displacement over the motion window
// (now.displacement_m) is (1) along the direction by more than the noise
// margin, (2) mostly along it: at least `dominance` times the displacement
// across it in the x-z plane (for lateral moves the y component is not
// counted, so a diagonal carry is one lateral move; for vertical moves the
// whole horizontal displacement is), and (3) keeps at least
// keep_speed_fraction of the predicted speed. Speed is otherwise not
// tested: hand motion speeds up and slows down along every move.
ForwardVerdict PredictMove(Primitive primitive, const BlockMotion& before, const BlockMotion& now,
                           const ForwardModelOptions& options);

// The spot beside `reference` where placeLeftOf/RightOf(actor, reference)
// puts the actor: one half-width of each block plus the gap on that side
// along x, at the reference's y, at the actor's resting height on the table
// (half its size).
Eigen::Vector3d PlaceSpot(Primitive primitive, const BlockMotion& actor, const BlockMotion& reference,
                          const ForwardModelOptions& options);

// Forward model of placeLeftOf/RightOf(a, b).
// Predicts: a moves from where it was one horizon ago towards the spot
// beside b at its recent speed, and stays there once it has arrived.
// Correct when a is within proximity_band_m of the spot now and its
// distance to the spot has not grown by more than the noise margin over the
// horizon ("shrinks or stays within a proximity band"). Outside the band
// the prediction is wrong, however the distance changes: a block carried
// past or over its reference is not being placed beside it.
ForwardVerdict PredictPlace(Primitive primitive, const BlockMotion& actor_before,
                            const BlockMotion& actor_now, const BlockMotion& reference_now,
                            const ForwardModelOptions& options);

}  // namespace heed
