#include "engine/hammer/hammer_options.h"

namespace heed {

bool HammerOptions::Check(std::string* error) const {
  if (!motion.Check(error)) return false;
  if (!forward.Check(error)) return false;
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(epsilon >= 0)) return fail("HammerOptions.epsilon must be >= 0");
  if (!(lead_factor > 0)) return fail("HammerOptions.lead_factor must be > 0");
  if (!(rest_s > 0)) return fail("HammerOptions.rest_s must be > 0 s");
  if (!(rest_radius_m > 0)) return fail("HammerOptions.rest_radius_m must be > 0 m");
  if (!(elevated_margin_m >= 0)) return fail("HammerOptions.elevated_margin_m must be >= 0 m");
  if (!(place_min_travel_m >= 0)) return fail("HammerOptions.place_min_travel_m must be >= 0 m");
  if (!(min_move_m >= 0)) return fail("HammerOptions.min_move_m must be >= 0 m");
  if (!(settle_fraction >= 0 && settle_fraction <= 1)) {
    return fail("HammerOptions.settle_fraction must be in [0, 1]");
  }
  if (place_min_rest_frames < 0) return fail("HammerOptions.place_min_rest_frames must be >= 0");
  if (!(place_tie_fraction > 0 && place_tie_fraction <= 1)) {
    return fail("HammerOptions.place_tie_fraction must be in (0, 1]");
  }
  if (!(place_distance_tie_m >= 0)) return fail("HammerOptions.place_distance_tie_m must be >= 0 m");
  if (!(place_set_down_credit_m >= 0)) return fail("HammerOptions.place_set_down_credit_m must be >= 0 m");
  if (!(shake_grace_s >= 0)) return fail("HammerOptions.shake_grace_s must be >= 0 s");
  if (!(relevance_grace_s >= 0)) return fail("HammerOptions.relevance_grace_s must be >= 0 s");
  if (!(slide_resume_gap_s >= 0)) return fail("HammerOptions.slide_resume_gap_s must be >= 0 s");
  if (!(impulse_max_s >= 0)) return fail("HammerOptions.impulse_max_s must be >= 0 s");
  if (!(impulse_max_travel_m > 0)) return fail("HammerOptions.impulse_max_travel_m must be > 0 m");
  return true;
}

}  // namespace heed
