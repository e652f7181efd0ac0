#include "engine/hammer/forward_models.h"

#include <algorithm>
#include <cmath>

namespace heed {

bool ForwardModelOptions::Check(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(prediction_horizon_s > 0)) return fail("ForwardModelOptions.prediction_horizon_s must be > 0 s");
  if (!(dominance > 0)) return fail("ForwardModelOptions.dominance must be > 0");
  if (!(lateral_min_fraction_of_y >= 0)) {
    return fail("ForwardModelOptions.lateral_min_fraction_of_y must be >= 0");
  }
  if (!(keep_speed_fraction >= 0 && keep_speed_fraction <= 1)) {
    return fail("ForwardModelOptions.keep_speed_fraction must be in [0, 1]");
  }
  if (!(place_gap_m >= 0)) return fail("ForwardModelOptions.place_gap_m must be >= 0 m");
  if (!(proximity_band_m > 0)) return fail("ForwardModelOptions.proximity_band_m must be > 0 m");
  return true;
}

Eigen::Vector3d MoveDirection(Primitive primitive) {
  switch (primitive) {
    case Primitive::kMoveUp:
      return Eigen::Vector3d::UnitZ();
    case Primitive::kMoveDown:
      return -Eigen::Vector3d::UnitZ();
    case Primitive::kMoveLeft:
      return -Eigen::Vector3d::UnitX();
    case Primitive::kMoveRight:
      return Eigen::Vector3d::UnitX();
    default:
      return Eigen::Vector3d::Zero();
  }
}

ForwardVerdict PredictMove(Primitive primitive, const BlockMotion& before, const BlockMotion& now,
                           const ForwardModelOptions& options) {
  ForwardVerdict verdict;
  const Eigen::Vector3d u = MoveDirection(primitive);
  verdict.observed_position_m = now.position_m;
  const double recent_speed_mps = before.valid ? std::max(0.0, before.velocity_mps.dot(u)) : 0.0;
  const Eigen::Vector3d from = before.valid ? before.position_m : now.window_start_m;
  const double elapsed_s = before.valid ? now.t_s - before.t_s : 0.0;
  verdict.predicted_position_m = from + u * recent_speed_mps * elapsed_s;
  if (!now.valid || u.isZero()) return verdict;

  const Eigen::Vector3d& d = now.displacement_m;
  const double along = d.dot(u);
  const bool vertical = u.z() != 0;
  const double across = vertical ? std::hypot(d.x(), d.y()) : std::abs(d.z());
  const bool beyond_noise = along > now.margin_m;
  const bool mostly_along = along >= options.dominance * across;
  const bool lateral_enough =
      vertical || std::abs(d.x()) >= options.lateral_min_fraction_of_y * std::abs(d.y());
  const double speed_now_mps = now.velocity_mps.dot(u);
  const bool keeps_pace = speed_now_mps >= options.keep_speed_fraction * recent_speed_mps;
  verdict.correct = beyond_noise && mostly_along && lateral_enough && keeps_pace;
  return verdict;
}

Eigen::Vector3d PlaceSpot(Primitive primitive, const BlockMotion& actor, const BlockMotion& reference,
                          const ForwardModelOptions& options) {
  const double side = primitive == Primitive::kPlaceRightOf ? 1.0 : -1.0;
  const double offset_m = 0.5 * actor.size_m + 0.5 * reference.size_m + options.place_gap_m;
  Eigen::Vector3d spot = reference.position_m;
  spot.x() += side * offset_m;
  // The placed block rests on the table beside the reference: its own
  // resting height, not the reference's measured one (a one-camera
  // reference can be off by centimetres in height, and a block hovering
  // over the spot has not been placed yet).
  spot.z() = 0.5 * actor.size_m;
  return spot;
}

ForwardVerdict PredictPlace(Primitive primitive, const BlockMotion& actor_before,
                            const BlockMotion& actor_now, const BlockMotion& reference_now,
                            const ForwardModelOptions& options) {
  ForwardVerdict verdict;
  verdict.observed_position_m = actor_now.position_m;
  verdict.spot_m = PlaceSpot(primitive, actor_now, reference_now, options);
  verdict.spot_distance_m = (actor_now.position_m - verdict.spot_m).norm();

  const BlockMotion& from = actor_before.valid ? actor_before : actor_now;
  const Eigen::Vector3d to_spot = verdict.spot_m - from.position_m;
  const double distance_before_m = to_spot.norm();
  const double elapsed_s = actor_now.t_s - from.t_s;
  const double step_m = std::min(distance_before_m, from.velocity_mps.norm() * elapsed_s);
  verdict.predicted_position_m = distance_before_m > 0
                                     ? Eigen::Vector3d(from.position_m + to_spot / distance_before_m * step_m)
                                     : from.position_m;
  if (!actor_now.valid || !reference_now.valid) return verdict;

  const bool in_band = verdict.spot_distance_m <= options.proximity_band_m;
  const bool not_leaving = verdict.spot_distance_m <= distance_before_m + actor_now.margin_m;
  verdict.correct = in_band && not_leaving;
  return verdict;
}

}  // namespace heed
