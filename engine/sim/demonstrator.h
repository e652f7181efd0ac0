#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/sim/desk_state.h"
#include "engine/sim/scenario.h"

namespace heed {

// Tunables of the simulated person that are not part of a scenario's persona
// (DemonstratorSpec): timing around the script, reach geometry and the
// ranges the persona's randomness draws from. Defaults give the unhurried,
// human-looking motion the examples in resources/scenarios expect.
struct DemonstratorOptions {
  // Still time before the first step, arm out of view (s, default 0.6).
  double lead_in_s = 0.6;
  // Still time after the arm has withdrawn at the end (s, default 1.0).
  double tail_s = 1.0;
  // Shortest duration of any minimum-jerk segment (s, default 0.25).
  double min_segment_s = 0.25;
  // Per-move speed jitter: speed is scaled by 1 +- this, uniform (default 0.15).
  double speed_jitter = 0.15;
  // Per-step pause jitter: pause is scaled by 1 +- this, uniform (default 0.3).
  double pause_jitter = 0.3;
  // An empty hand moves this many times faster than the persona speed
  // (reaching, withdrawing) (default 2.0).
  double empty_hand_speed_factor = 2.0;
  // Entering from and leaving to the out-of-view pose is this many times
  // faster than the persona speed (default 3.0).
  double entry_speed_factor = 3.0;
  // Palm centre above the top face of a grasped block (m, default 0.07):
  // the hand holds the block by its sides with the fingertips, the way a
  // person shows a marked block to a camera, so the top tag stays in view.
  double palm_above_top_m = 0.07;
  // Palm centre behind the block's centre (+y, away from the teacher and
  // the cameras), as a fraction of the block's size (default 0.3): the
  // fingers then hold the back half of the side faces, and the cameras'
  // lines of sight to the top tag pass in front of them.
  double palm_behind_fraction = 0.3;
  // The hand arrives this far above its grasp pose and descends (m, default 0.06).
  double approach_height_m = 0.06;
  // Time to close the hand on a block (s, default 0.3).
  double grip_close_s = 0.3;
  // Time to open the hand (s, default 0.2).
  double grip_open_s = 0.2;
  // Rise of the open hand after a release (m, default 0.05).
  double release_rise_m = 0.05;
  // Height of the palm when resting at the teacher's table edge (m, default 0.22).
  double rest_height_m = 0.22;
  // How far beyond the teacher's (-y) table edge the hand rests (m, default 0.02).
  double rest_beyond_edge_m = 0.02;
  // Out-of-view pose of the palm before the first and after the last step,
  // world frame (m, default (0.2, -0.75, 0.4)).
  Eigen::Vector3d out_of_view_palm_in_world{0.2, -0.75, 0.4};
  // Wrist relative to the palm centre: above it and a little towards the
  // teacher, so the hand stands over the block rather than between it and
  // the cameras (m, default (0, -0.01, 0.08)).
  Eigen::Vector3d wrist_from_palm_m{0.0, -0.01, 0.08};
  // Elbow relative to the wrist: the forearm rises steeply back towards the
  // teacher, above the cameras' lines of sight to the held block (they rise
  // about 1.4 m per metre towards the teacher) (m, default (0.06, -0.10, 0.28)).
  Eigen::Vector3d elbow_from_wrist_m{0.06, -0.10, 0.28};
  // Hesitation (a mid-way stop) lasts uniformly between these (s, default 0.2 .. 0.8).
  double hesitation_min_s = 0.2;
  double hesitation_max_s = 0.8;
  // While hesitating the hand drifts horizontally this far (m, default 0.001 .. 0.002).
  double hesitation_drift_min_m = 0.001;
  double hesitation_drift_max_m = 0.002;
  // Share of a lift's height taken slowly over the persona's linger time
  // (default 0.25; Fig. 5(c) of the paper).
  double linger_fraction = 0.25;
  // Align nudges after a release move the block by this much on the table
  // (m, default 0.002 .. 0.008; Table I, "aligned blocks after the placement").
  double align_min_m = 0.002;
  double align_max_m = 0.008;
  // Grip used to push a block while aligning it (0..1, default 0.6).
  double align_grip = 0.6;
  // Ratio of the shake's vertical to horizontal (x) amplitude (default 0.3).
  double shake_z_ratio = 0.3;
  // Smooth envelope ramp at each end of a shake (s, default 0.25, at most a
  // quarter of the shake).
  double shake_ramp_s = 0.25;
  // Bump: the block slides for bump_slide_s at the persona speed of
  // 0.25 m/s, scaled by sqrt(0.25 / speed) and by 0.8..1.2 from the seed,
  // kept within bump_slide_min_s .. bump_slide_max_s (s, defaults 0.35,
  // 0.2 and 0.5: the spec's range).
  double bump_slide_s = 0.35;
  double bump_slide_min_s = 0.2;
  double bump_slide_max_s = 0.5;
  // The hand comes down this far short of the block and sweeps into it
  // (m, default 0.03), so it is already moving when it touches.
  double bump_run_up_m = 0.03;
  // The hand's reach from the palm centre towards +y (half its thickness)
  // and towards -y (the open fingers), as the renderer draws it (m,
  // defaults 0.014 and 0.078).
  double bump_hand_half_thickness_m = 0.014;
  double bump_finger_reach_m = 0.078;
  // Palm height while brushing: this far above the block's centre, at
  // least bump_palm_min_height_m above the table so the hand's edge stays
  // off it (m, defaults 0.01 and 0.035).
  double bump_palm_above_center_m = 0.01;
  double bump_palm_min_height_m = 0.035;
  // A bystander's palm starts and ends this far beyond the far (+y) table
  // edge, this much higher than its sweep (m, defaults 0.35 and 0.15).
  double bystander_off_edge_m = 0.35;
  double bystander_off_edge_rise_m = 0.15;
  // A bystander's arm, reaching over the desk from the far side: the hand
  // almost flat, the forearm rising gently back to the shoulder (m,
  // defaults (0, 0.08, 0.015), (0.02, 0.25, 0.07), (0.04, 0.30, 0.12)).
  Eigen::Vector3d bystander_wrist_from_palm_m{0.0, 0.08, 0.015};
  Eigen::Vector3d bystander_elbow_from_wrist_m{0.02, 0.25, 0.07};
  Eigen::Vector3d bystander_shoulder_from_elbow_m{0.04, 0.30, 0.12};

  bool Check(std::string* error) const;
};

// A bystander's arm at time t (absolute, s): out of view (nullopt) before
// it reaches in and after it has withdrawn; otherwise its palm reaches in
// from beyond the far (+y) edge to above `from`, sweeps to above `to` at
// b.height_m (palm centre) and withdraws the way it came. `script_begin_s`
// is when the script's first step begins (the sweep's times count from it).
// Shared by the Demonstrator and the scenario loader, which raises a sweep
// that would touch a block.
std::optional<ArmState> BystanderAt(const BystanderSpec& b, const Scenario& scenario,
                                    const DemonstratorOptions& options, double script_begin_s, double t_s);

// The simulated person: turns a scenario's script into a continuous motion of
// hand, forearm and blocks, with the persona's speed, pauses, hesitation,
// wobble, overshoot, lingering, nudges and shakes. Deterministic from the
// scenario seed. Time is continuous so the renderer can sample inside a
// frame's exposure for motion blur.
class Demonstrator {
 public:
  // The scenario is expected to have passed LoadScenarioFile's validation
  // (a block is held for every step that moves one); persona values out of
  // range are clamped to sane ones. Throws std::invalid_argument when the
  // options fail Check().
  explicit Demonstrator(const Scenario& scenario, const DemonstratorOptions& options = DemonstratorOptions());
  ~Demonstrator();
  Demonstrator(const Demonstrator&) = delete;
  Demonstrator& operator=(const Demonstrator&) = delete;

  // Whole demonstration length, including a short still lead-in and tail.
  double duration_s() const;
  int frame_count() const;  // frames at the scenario's fps covering duration
  // The desk at time t (clamped to [0, duration]).
  DeskState StateAt(double t_s) const;
  // Frame i is at t = i / fps.
  double FrameTime(int frame) const;

  // When each script step happens (truth side only, for tests and
  // evaluation): begin_s is when the step's first motion starts, end_s when
  // its last motion ends, not counting the persona pause that follows.
  struct StepTiming {
    int step = -1;  // index into Scenario::script
    double begin_s = 0.0;
    double end_s = 0.0;
  };
  const std::vector<StepTiming>& step_timings() const;

  // Each bump of the script (truth side only): the block slides from
  // `from` to `to` (centres) between begin_s (the hand touches it) and
  // end_s (it stops).
  struct BumpTiming {
    int step = -1;   // index into Scenario::script
    int block = -1;  // id
    double begin_s = 0.0;
    double end_s = 0.0;
    Eigen::Vector3d from = Eigen::Vector3d::Zero();
    Eigen::Vector3d to = Eigen::Vector3d::Zero();
  };
  const std::vector<BumpTiming>& bumps() const;

  // Each bystander (truth side only): in view from enter_s to leave_s,
  // sweeping from its `from` to its `to` between sweep_begin_s and
  // sweep_end_s.
  struct BystanderTiming {
    int index = -1;  // into Scenario::bystanders
    double enter_s = 0.0;
    double sweep_begin_s = 0.0;
    double sweep_end_s = 0.0;
    double leave_s = 0.0;
  };
  std::vector<BystanderTiming> bystander_timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
