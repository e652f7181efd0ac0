#include "engine/relevance/trv_integrator.h"

#include <algorithm>

#include "engine/relevance/relevance_tracker.h"

namespace heed {

TrvIntegrator::TrvIntegrator(const RelevanceOptions& options)
    : alpha_(options.alpha),
      gamma_(options.gamma),
      persist_s_(options.persist_s),
      run_gap_s_(options.run_gap_s),
      still_m_(options.still_displacement_m),
      still_one_camera_m_(options.still_displacement_one_camera_m),
      confirm_by_displacement_(options.confirm_by_displacement),
      confirm_deliberate_(options.confirm_deliberate),
      lift_m_(options.deliberate_lift_m),
      lift_one_camera_m_(options.deliberate_lift_one_camera_m),
      reach_m_(options.knock_reach_m),
      reach_one_camera_m_(options.knock_reach_one_camera_m),
      anchor_settle_s_(options.anchor_settle_s) {}

namespace {

// Either the sighting or the anchor it is compared with is one camera's (a
// stale block counts as unseen): its depth is unsure by a few centimetres.
bool OneCamera(int anchor_seen_by, const TrackedBlock& block) {
  return block.seen_by < 2 || anchor_seen_by < 2;
}

}  // namespace

bool TrvIntegrator::HeldUp(const Run& run, const TrackedBlock& block) const {
  if (!confirm_deliberate_ || !run.has_anchor) return false;
  const bool one_camera = OneCamera(run.anchor_seen_by, block);
  return block.position_in_world.z() - run.anchor_m.z() > (one_camera ? lift_one_camera_m_ : lift_m_);
}

bool TrvIntegrator::Displaced(const Run& run, const TrackedBlock& block) const {
  const bool one_camera = OneCamera(run.anchor_seen_by, block);
  const Eigen::Vector3d d = block.position_in_world - run.anchor_m;
  if (d.norm() <= (one_camera ? still_one_camera_m_ : still_m_)) return false;
  if (!confirm_deliberate_) return true;
  const bool lifted = d.z() > (one_camera ? lift_one_camera_m_ : lift_m_);
  const bool beyond_a_knock = d.head<2>().norm() > (one_camera ? reach_one_camera_m_ : reach_m_);
  return lifted || beyond_a_knock;
}

bool TrvIntegrator::SlidBeyondAKnock(const Run& run, const TrackedBlock& block) const {
  if (!confirm_deliberate_ || !run.has_anchor) return false;
  const bool one_camera = OneCamera(run.anchor_seen_by, block);
  return (block.position_in_world - run.anchor_m).head<2>().norm() >
         (one_camera ? reach_one_camera_m_ : reach_m_);
}

double TrvIntegrator::Update(const TrackedBlock& block, double stimulus, double t_s) {
  Run& run = runs_[block.id];
  const bool seen = !block.stale && block.seen_by > 0;
  if (stimulus > 0) {
    if (!run.active) {
      run = Run{true, t_s, t_s, 0.0, false, false, run.has_anchor, run.anchor_m, run.anchor_seen_by, -1.0};
    }
    run.last_stimulus_t_s = t_s;
    run.held += alpha_ * stimulus;
  } else if (run.active && t_s - run.last_stimulus_t_s > run_gap_s_ && !HeldUp(run, block)) {
    run.active = false;  // ended: what was held back is not credited
    run.held = 0;
  }
  if (stimulus <= 0 && seen && !run.active) {
    if (run.still_since_t_s < 0) run.still_since_t_s = t_s;
    if (!run.has_anchor || t_s - run.still_since_t_s >= anchor_settle_s_ - 1e-9) {
      run.has_anchor = true;
      run.anchor_m = block.position_in_world;
      run.anchor_seen_by = block.seen_by;
    }
  } else {
    run.still_since_t_s = -1;
  }
  if (run.active && !run.confirmed) {
    if (!confirm_by_displacement_ || !run.has_anchor) {
      run.confirmed = true;  // nothing to compare with: a block first seen moving
    } else if (seen) {
      run.confirmed = Displaced(run, block);
    }
  }
  if (run.active && run.confirmed && t_s - run.start_t_s >= persist_s_ - 1e-9) run.released = true;
  if (run.active && seen && SlidBeyondAKnock(run, block)) run.confirmed = run.released = true;
  double credit = 0;
  if (run.active && run.released) {
    credit = run.held;
    run.held = 0;
  }
  double& trv = trv_[block.id];
  trv = std::max(0.0, trv + credit - gamma_);
  return trv;
}

void TrvIntegrator::Decay(int id) {
  auto it = trv_.find(id);
  if (it != trv_.end()) it->second = std::max(0.0, it->second - gamma_);
}

}  // namespace heed
