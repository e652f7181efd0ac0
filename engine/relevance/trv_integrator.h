#pragma once

#include <map>

#include <Eigen/Core>

#include "engine/perception/world_state.h"

namespace heed {

struct RelevanceOptions;

// Eq. (1), TRV_t = TRV_{t-1} + alpha * I_m / S - gamma (floored at 0), with
// Heed's form of when the I_m / S term is credited (docs/recognition.md,
// "TRV form"). The paper leaves the increase rate open; read literally, a
// bump's brief slide or an arm passing over a block raises the TRV as much
// as the start of a grasp. Here the term of a *run* of attributable motion
// (consecutive frames with a stimulus, gaps under run_gap_s bridged) is
// held back, and credited at once when
//   - the run has lasted persist_s (motion that persists: a manipulation,
//     not an impulse), and
//   - with confirm_by_displacement, the block has been seen displaced from
//     where it last stood still (the motion moved it: an arm that merely
//     hides a block as it passes over leaves it where it was), and with
//     confirm_deliberate displaced as a knock cannot do it: lifted, or
//     moved farther along the table than a knock sends a block;
// from then on the run is credited frame by frame. A run that ends first
// adds nothing. A block slid along the table farther than a knock sends
// it (knock_reach_m) is credited at once, without waiting for persist_s:
// a grasped block slid 10-13 cm moves for about half a second, as long as
// a knock, and the distance alone tells them apart. Where the block last
// stood still (the anchor) moves only once it has stood still for
// anchor_settle_s: a hesitant slide stops mid-way for up to 0.8 s, and
// each half of it is shorter than a knock's reach. With confirm_deliberate a run does not end while the block
// is held up in the air (lifted as above, a stale block where it was last
// seen): a hesitant teacher lifts, stops, carries, stops and lowers in
// bursts shorter than persist_s with pauses longer than run_gap_s between
// them (measured on a hesitant teacher's stop-and-go carry: no burst
// reached 1 s). With persist_s 0 and confirmation off this is eq. (1) bit
// for bit. Shared by RelevanceTracker and the re-decision of a recorded
// demonstration (ApplyRelevanceChanges), which feed it the same inputs.
class TrvIntegrator {
 public:
  explicit TrvIntegrator(const RelevanceOptions& options);

  // One frame of a block perception lists: its I_m / S after attribution
  // (`stimulus`, RelevanceFrame::stimulus) and how perception sees it.
  // Returns its TRV.
  double Update(const TrackedBlock& block, double stimulus, double t_s);
  // A block perception no longer lists decays (I_m = 0); no effect on a
  // block never seen.
  void Decay(int id);

  const std::map<int, double>& trv() const { return trv_; }

 private:
  struct Run {
    bool active = false;
    double start_t_s = 0;
    double last_stimulus_t_s = 0;
    double held = 0;         // alpha * stimulus not yet credited
    bool confirmed = false;  // seen displaced in this run
    bool released = false;   // credited frame by frame from now on
    // Where the block last stood still (seen, no stimulus), and by how
    // many cameras.
    bool has_anchor = false;
    Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();
    int anchor_seen_by = 0;
    // Since when the block has stood still (seen, no stimulus, no run), or
    // a negative time while it has not.
    double still_since_t_s = -1;
  };
  // Whether a seen block is displaced from the run's anchor as only a
  // manipulation displaces it (confirm_by_displacement, confirm_deliberate).
  bool Displaced(const Run& run, const TrackedBlock& block) const;
  // Whether it is displaced along the table farther than a knock sends a
  // block (confirm_deliberate).
  bool SlidBeyondAKnock(const Run& run, const TrackedBlock& block) const;
  // Whether the block is lifted above the run's anchor (confirm_deliberate).
  bool HeldUp(const Run& run, const TrackedBlock& block) const;

  // The fields of RelevanceOptions it reads (copied: the integrator may
  // outlive or be copied apart from the options it was made with).
  double alpha_, gamma_, persist_s_, run_gap_s_, still_m_, still_one_camera_m_;
  bool confirm_by_displacement_, confirm_deliberate_;
  double lift_m_, lift_one_camera_m_, reach_m_, reach_one_camera_m_, anchor_settle_s_;
  std::map<int, double> trv_;
  std::map<int, Run> runs_;
};

}  // namespace heed
