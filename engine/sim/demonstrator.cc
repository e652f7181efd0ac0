#include "engine/sim/demonstrator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>

#include "engine/core/options_check.h"

namespace heed {

bool DemonstratorOptions::Check(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(lead_in_s >= 0)) return fail("lead_in_s must be >= 0 s");
  if (!(tail_s >= 0)) return fail("tail_s must be >= 0 s");
  if (!(min_segment_s > 0)) return fail("min_segment_s must be > 0 s");
  if (!(speed_jitter >= 0 && speed_jitter < 1)) return fail("speed_jitter must be in [0, 1)");
  if (!(pause_jitter >= 0 && pause_jitter <= 1)) return fail("pause_jitter must be in [0, 1]");
  if (!(empty_hand_speed_factor > 0)) return fail("empty_hand_speed_factor must be > 0");
  if (!(entry_speed_factor > 0)) return fail("entry_speed_factor must be > 0");
  if (!(palm_above_top_m >= 0)) return fail("palm_above_top_m must be >= 0 m");
  if (!(palm_behind_fraction >= 0 && palm_behind_fraction <= 0.5))
    return fail("palm_behind_fraction must be in [0, 0.5]");
  if (!(approach_height_m >= 0)) return fail("approach_height_m must be >= 0 m");
  if (!(grip_close_s > 0)) return fail("grip_close_s must be > 0 s");
  if (!(grip_open_s > 0)) return fail("grip_open_s must be > 0 s");
  if (!(release_rise_m >= 0)) return fail("release_rise_m must be >= 0 m");
  if (!(rest_height_m > 0)) return fail("rest_height_m must be > 0 m");
  if (!(rest_beyond_edge_m >= 0)) return fail("rest_beyond_edge_m must be >= 0 m");
  if (!out_of_view_palm_in_world.allFinite()) return fail("out_of_view_palm_in_world must be finite");
  if (!wrist_from_palm_m.allFinite()) return fail("wrist_from_palm_m must be finite");
  if (!elbow_from_wrist_m.allFinite()) return fail("elbow_from_wrist_m must be finite");
  if (!(hesitation_min_s > 0 && hesitation_max_s >= hesitation_min_s)) {
    return fail("hesitation_min_s must be > 0 s and <= hesitation_max_s");
  }
  if (!(hesitation_drift_min_m >= 0 && hesitation_drift_max_m >= hesitation_drift_min_m)) {
    return fail("hesitation_drift_min_m must be >= 0 m and <= hesitation_drift_max_m");
  }
  if (!(linger_fraction > 0 && linger_fraction < 1)) return fail("linger_fraction must be in (0, 1)");
  if (!(align_min_m >= 0 && align_max_m >= align_min_m)) {
    return fail("align_min_m must be >= 0 m and <= align_max_m");
  }
  if (!(align_grip > 0 && align_grip <= 1)) return fail("align_grip must be in (0, 1]");
  if (!(shake_z_ratio >= 0 && shake_z_ratio <= 1)) return fail("shake_z_ratio must be in [0, 1]");
  if (!(shake_ramp_s > 0)) return fail("shake_ramp_s must be > 0 s");
  if (!(bump_slide_min_s > 0 && bump_slide_max_s >= bump_slide_min_s)) {
    return fail("bump_slide_min_s must be > 0 s and <= bump_slide_max_s");
  }
  if (!(bump_slide_s > 0)) return fail("bump_slide_s must be > 0 s");
  if (!(bump_run_up_m > 0)) return fail("bump_run_up_m must be > 0 m");
  if (!(bump_hand_half_thickness_m >= 0 && bump_finger_reach_m >= 0)) {
    return fail("bump_hand_half_thickness_m and bump_finger_reach_m must be >= 0 m");
  }
  if (!(bump_palm_min_height_m > 0 && bump_palm_above_center_m >= 0)) {
    return fail("bump_palm_min_height_m must be > 0 m and bump_palm_above_center_m >= 0 m");
  }
  if (!(bystander_off_edge_m >= 0 && bystander_off_edge_rise_m >= 0)) {
    return fail("bystander_off_edge_m and bystander_off_edge_rise_m must be >= 0 m");
  }
  if (!bystander_wrist_from_palm_m.allFinite() || !bystander_elbow_from_wrist_m.allFinite() ||
      !bystander_shoulder_from_elbow_m.allFinite()) {
    return fail("the bystander's arm offsets must be finite");
  }
  return true;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Minimum-jerk position profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: zero
// velocity and acceleration at both ends, peak velocity 1.875 D / T.
double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

// Uniform draws from a 64-bit Mersenne Twister, taken from the raw output
// (not std::uniform_real_distribution) so the motion is the same with every
// standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  std::mt19937_64 engine_;
};

// One piece of the timeline: the palm moves along a straight base line with
// a minimum-jerk profile, plus an optional lateral wobble (a function of the
// progress u along the whole path the piece belongs to, so it stays
// continuous across a hesitation) and an optional shake oscillation.
struct Segment {
  double t0_s = 0.0;
  double t1_s = 0.0;
  Eigen::Vector3d palm_from = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_to = Eigen::Vector3d::Zero();
  Eigen::Vector3d wobble_m = Eigen::Vector3d::Zero();  // direction x amplitude
  double wobble_half_waves = 1.0;
  double u0 = 0.0;
  double u1 = 0.0;
  double grip_from = 0.0;
  double grip_to = 0.0;
  Eigen::Vector3d shake_m = Eigen::Vector3d::Zero();  // direction x amplitude
  double shake_hz = 0.0;
  double shake_ramp_s = 0.0;
  int held_index = -1;  // index into the scenario's blocks, -1 = none
  Eigen::Vector3d block_from_palm = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> block_centers;  // all blocks at the segment's start
  bool present = false;
  // A bump: block pushed_index is pushed along push_dir by the back of the
  // hand, which starts push_gap_m short of it at push_palm_start; the block
  // moves as far as the palm has gone past the gap, up to push_length_m.
  int pushed_index = -1;
  Eigen::Vector3d push_palm_start = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_dir = Eigen::Vector3d::UnitX();
  double push_gap_m = 0.0;
  double push_length_m = 0.0;
};

Eigen::Vector3d PalmAt(const Segment& seg, double t_s) {
  const double length_s = seg.t1_s - seg.t0_s;
  const double tau = length_s > 0 ? (t_s - seg.t0_s) / length_s : 1.0;
  const double s = MinJerk(tau);
  Eigen::Vector3d palm = seg.palm_from + s * (seg.palm_to - seg.palm_from);
  const double u = seg.u0 + s * (seg.u1 - seg.u0);
  palm += seg.wobble_m * std::sin(seg.wobble_half_waves * kPi * u);
  if (seg.shake_hz > 0) {
    const double dt = std::clamp(t_s - seg.t0_s, 0.0, length_s);
    const double envelope = MinJerk(dt / seg.shake_ramp_s) * MinJerk((length_s - dt) / seg.shake_ramp_s);
    palm += envelope * std::sin(2.0 * kPi * seg.shake_hz * dt) * seg.shake_m;
  }
  return palm;
}

// How far a bump has pushed the block at palm position `palm` (m along push_dir).
double PushedBy(const Segment& seg, const Eigen::Vector3d& palm) {
  return std::clamp((palm - seg.push_palm_start).dot(seg.push_dir) - seg.push_gap_m, 0.0, seg.push_length_m);
}

double GripAt(const Segment& seg, double t_s) {
  const double length_s = seg.t1_s - seg.t0_s;
  const double tau = length_s > 0 ? (t_s - seg.t0_s) / length_s : 1.0;
  return seg.grip_from + MinJerk(tau) * (seg.grip_to - seg.grip_from);
}

// Persona values clamped into ranges the motion can carry out; a validated
// scenario is already inside them.
DemonstratorSpec SanePersona(DemonstratorSpec p) {
  p.speed_mps = std::isfinite(p.speed_mps) ? std::clamp(p.speed_mps, 0.01, 5.0) : 0.25;
  p.pause_s = std::isfinite(p.pause_s) ? std::clamp(p.pause_s, 0.0, 60.0) : 0.3;
  p.hesitation = std::isfinite(p.hesitation) ? std::clamp(p.hesitation, 0.0, 1.0) : 0.0;
  p.path_noise_m = std::isfinite(p.path_noise_m) ? std::clamp(p.path_noise_m, 0.0, 0.05) : 0.0;
  p.overshoot_m = std::isfinite(p.overshoot_m) ? std::clamp(p.overshoot_m, 0.0, 0.1) : 0.0;
  p.linger_s = std::isfinite(p.linger_s) ? std::clamp(p.linger_s, 0.0, 60.0) : 0.0;
  p.align = std::isfinite(p.align) ? std::clamp(p.align, 0.0, 1.0) : 0.0;
  p.shake_hz = std::isfinite(p.shake_hz) ? std::clamp(p.shake_hz, 0.1, 20.0) : 3.0;
  p.shake_amp_m = std::isfinite(p.shake_amp_m) ? std::clamp(p.shake_amp_m, 0.001, 0.1) : 0.03;
  return p;
}

// How one palm move looks.
struct MoveStyle {
  double speed_mps = 0.25;    // peak speed before jitter
  double wobble_m = 0.0;      // lateral wobble amplitude (horizontal moves only)
  bool may_hesitate = false;  // a motion step of the script (lift, carry, slide, lower)
  double overshoot_m = 0.0;   // horizontal overshoot past the target
};

// Turns the script into segments. Random numbers are drawn in script order,
// a fixed count per primitive whatever the persona says, so a persona
// change does not reshuffle the randomness of later steps: each palm move
// draws 8 (speed jitter, hesitation coin, hesitation place, hesitation
// time, drift angle, drift length, wobble half-waves, wobble side), each
// release 6 (align coin, nudge count, 2 x nudge angle and length), each
// step's pause 1.
class Builder {
 public:
  Builder(const Scenario& scenario, const DemonstratorOptions& options)
      : scenario_(scenario),
        options_(options),
        persona_(SanePersona(scenario.demonstrator)),
        random_(static_cast<std::uint64_t>(scenario.seed)) {
    for (const auto& block : scenario.blocks) {
      blocks_.emplace_back(block.position.x(), block.position.y(), block.size_m / 2.0);
    }
    palm_ = options.out_of_view_palm_in_world;
  }

  void Build() {
    Hold(options_.lead_in_s);
    for (size_t i = 0; i < scenario_.script.size(); ++i) {
      const double begin_s = t_s_;
      RunStep(scenario_.script[i]);
      timings_.push_back({static_cast<int>(i), begin_s, t_s_});
      const double jitter = random_.Uniform(1.0 - options_.pause_jitter, 1.0 + options_.pause_jitter);
      Hold(persona_.pause_s * jitter);
    }
    if (held_ < 0 && present_) {
      Move(options_.out_of_view_palm_in_world, EmptyHandStyle(options_.entry_speed_factor));
      present_ = false;
    }
    Hold(options_.tail_s);
    if (segments_.empty()) Hold(options_.min_segment_s);
    // A bystander still withdrawing keeps the demonstration going until
    // it has left, and a little longer.
    const double script_begin_s = timings_.empty() ? options_.lead_in_s : timings_.front().begin_s;
    for (const auto& b : scenario_.bystanders) {
      const double leave_s = script_begin_s + b.start_s + b.duration_s + kBystanderReachS;
      if (t_s_ < leave_s + options_.tail_s / 2) Hold(leave_s + options_.tail_s / 2 - t_s_);
    }
  }

  std::vector<Segment> TakeSegments() { return std::move(segments_); }
  std::vector<Demonstrator::StepTiming> TakeTimings() { return std::move(timings_); }
  std::vector<Demonstrator::BumpTiming> TakeBumps() { return std::move(bumps_); }
  double duration_s() const { return t_s_; }

 private:
  void RunStep(const StepSpec& step) {
    switch (step.kind) {
      case StepSpec::Kind::kGrasp:
        Grasp(step.block);
        break;
      case StepSpec::Kind::kLift:
        Lift(step.value);
        break;
      case StepSpec::Kind::kCarry:
        Carry(step.target, /*on_table=*/false);
        break;
      case StepSpec::Kind::kSlide:
        Carry(step.target, /*on_table=*/true);
        break;
      case StepSpec::Kind::kLower:
        Lower();
        break;
      case StepSpec::Kind::kRelease:
        Release();
        break;
      case StepSpec::Kind::kShake:
        Shake(step.value);
        break;
      case StepSpec::Kind::kPause:
        Hold(step.value);
        break;
      case StepSpec::Kind::kNudge:
        Nudge(step.nudge);
        break;
      case StepSpec::Kind::kBump:
        Bump(step.block, step.bump_by);
        break;
    }
  }

  int IndexOf(int block_id) const {
    for (size_t i = 0; i < scenario_.blocks.size(); ++i) {
      if (scenario_.blocks[i].id == block_id) return static_cast<int>(i);
    }
    return -1;
  }
  double HeldSize() const { return held_ >= 0 ? scenario_.blocks[held_].size_m : 0.0; }
  Eigen::Vector3d HeldCenter() const { return palm_ + block_from_palm_; }

  MoveStyle EmptyHandStyle(double factor) const {
    MoveStyle style;
    style.speed_mps = persona_.speed_mps * factor;
    style.wobble_m = persona_.path_noise_m;
    return style;
  }
  MoveStyle HeldStyle(bool may_hesitate, bool wobble, bool overshoot) const {
    MoveStyle style;
    style.speed_mps = persona_.speed_mps;
    style.may_hesitate = may_hesitate;
    style.wobble_m = wobble ? persona_.path_noise_m : 0.0;
    style.overshoot_m = overshoot ? persona_.overshoot_m : 0.0;
    return style;
  }

  double Duration(double distance_m, double speed_mps) const {
    // Peak speed of a minimum-jerk move is 1.875 D / T.
    return std::max(options_.min_segment_s, 1.875 * distance_m / speed_mps);
  }

  Segment NewSegment(double duration_s) const {
    Segment seg;
    seg.t0_s = t_s_;
    seg.t1_s = t_s_ + duration_s;
    seg.palm_from = palm_;
    seg.palm_to = palm_;
    seg.grip_from = grip_;
    seg.grip_to = grip_;
    seg.held_index = held_;
    seg.block_from_palm = block_from_palm_;
    seg.block_centers = blocks_;
    seg.present = present_;
    return seg;
  }

  void Push(const Segment& seg) {
    segments_.push_back(seg);
    t_s_ = seg.t1_s;
    palm_ = PalmAt(seg, seg.t1_s);
    grip_ = seg.grip_to;
  }

  void Hold(double duration_s) {
    if (!(duration_s > 0)) return;
    Push(NewSegment(duration_s));
  }

  void Grip(double grip_to, double duration_s) {
    Segment seg = NewSegment(duration_s);
    seg.grip_to = grip_to;
    Push(seg);
  }

  // Moves the palm to palm_to along a straight line with the style's
  // wobble, a possible mid-way hesitation and overshoot.
  void Move(const Eigen::Vector3d& palm_to, const MoveStyle& style) {
    const double jitter = random_.Uniform(1.0 - options_.speed_jitter, 1.0 + options_.speed_jitter);
    const double hesitation_coin = random_.Uniform();
    const double hesitation_u = random_.Uniform(0.35, 0.65);
    const double hesitation_s = random_.Uniform(options_.hesitation_min_s, options_.hesitation_max_s);
    const double drift_angle = random_.Uniform(0.0, 2.0 * kPi);
    const double drift_m = random_.Uniform(options_.hesitation_drift_min_m, options_.hesitation_drift_max_m);
    const double wobble_waves = random_.Uniform() < 0.5 ? 1.0 : 2.0;
    const double wobble_side = random_.Uniform() < 0.5 ? -1.0 : 1.0;
    present_ = true;  // the arm is in view from its first move on

    const double speed_mps = style.speed_mps * jitter;
    const Eigen::Vector3d start = palm_;
    const Eigen::Vector3d delta = palm_to - start;
    const Eigen::Vector3d horizontal(delta.x(), delta.y(), 0.0);
    const double horizontal_m = horizontal.norm();
    Eigen::Vector3d end = palm_to;
    if (style.overshoot_m > 0 && horizontal_m > 1e-4) {
      end += style.overshoot_m * horizontal / horizontal_m;
    }
    Eigen::Vector3d wobble = Eigen::Vector3d::Zero();
    if (style.wobble_m > 0 && horizontal_m > 1e-3) {
      wobble =
          wobble_side * style.wobble_m * Eigen::Vector3d(-horizontal.y(), horizontal.x(), 0.0) / horizontal_m;
    }

    auto piece = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double u0, double u1,
                     double duration_s) {
      Segment seg = NewSegment(duration_s);
      seg.palm_from = from;
      seg.palm_to = to;
      seg.wobble_m = wobble;
      seg.wobble_half_waves = wobble_waves;
      seg.u0 = u0;
      seg.u1 = u1;
      Push(seg);
    };

    if (style.may_hesitate && hesitation_coin < persona_.hesitation) {
      // Two minimum-jerk moves around a near-still hold in which the hand
      // drifts a millimetre or two (Table I: hesitation mid-move).
      const Eigen::Vector3d stop = start + hesitation_u * (end - start);
      const Eigen::Vector3d drift =
          drift_m * Eigen::Vector3d(std::cos(drift_angle), std::sin(drift_angle), 0.0);
      piece(start, stop, 0.0, hesitation_u, Duration((stop - start).norm(), speed_mps));
      piece(stop, stop + drift, hesitation_u, hesitation_u, hesitation_s);
      piece(stop + drift, end, hesitation_u, 1.0, Duration((end - stop - drift).norm(), speed_mps));
    } else {
      piece(start, end, 0.0, 1.0, Duration((end - start).norm(), speed_mps));
    }
    if (end != palm_to) {
      // Settle back from the overshoot.
      Segment seg = NewSegment(Duration((palm_to - end).norm(), speed_mps));
      seg.palm_to = palm_to;
      Push(seg);
    }
    palm_ = palm_to;
  }

  void Grasp(int block_id) {
    const int index = IndexOf(block_id);
    if (index < 0) {
      Hold(options_.min_segment_s);
      return;
    }
    const Eigen::Vector3d grasp_palm = GraspPalm(index);
    const Eigen::Vector3d approach = grasp_palm + Eigen::Vector3d(0, 0, options_.approach_height_m);
    Move(approach, EmptyHandStyle(present_ ? options_.empty_hand_speed_factor : options_.entry_speed_factor));
    MoveStyle descend = EmptyHandStyle(options_.empty_hand_speed_factor);
    descend.wobble_m = 0;
    Move(grasp_palm, descend);
    Grip(1.0, options_.grip_close_s);
    held_ = index;
    block_from_palm_ = blocks_[index] - palm_;
  }

  // Palm centre high over the block's top face and a little behind it,
  // fingertips on the back half of its left and right faces: the cameras
  // (in front, above) keep seeing the top tag while the block is held.
  Eigen::Vector3d GraspPalm(int index) const {
    const double size_m = scenario_.blocks[index].size_m;
    return blocks_[index] + Eigen::Vector3d(0, options_.palm_behind_fraction * size_m,
                                            size_m / 2.0 + options_.palm_above_top_m);
  }

  void Lift(double height_m) {
    const Eigen::Vector3d target = palm_ + Eigen::Vector3d(0, 0, height_m);
    if (persona_.linger_s > 0 && height_m > 0) {
      // Fig. 5(c): the first part of the lift is slow, the block staying
      // next to its neighbours for the linger time.
      const Eigen::Vector3d slow_to = palm_ + Eigen::Vector3d(0, 0, options_.linger_fraction * height_m);
      Segment seg =
          NewSegment(std::max(persona_.linger_s, Duration(slow_to.z() - palm_.z(), persona_.speed_mps)));
      seg.palm_to = slow_to;
      Push(seg);
    }
    Move(target, HeldStyle(/*may_hesitate=*/true, /*wobble=*/false, /*overshoot=*/false));
  }

  Eigen::Vector2d TargetXy(const TargetSpec& target) const {
    if (target.kind == TargetSpec::Kind::kTo) return target.to;
    const int other = IndexOf(target.block);
    if (other < 0) return HeldCenter().head<2>();
    const double side = target.kind == TargetSpec::Kind::kRightOf ? 1.0 : -1.0;
    // Beside block c where it is now (it may have been moved earlier).
    const double offset_m = (HeldSize() + scenario_.blocks[other].size_m) / 2.0 + target.gap_m;
    return Eigen::Vector2d(blocks_[other].x() + side * offset_m, blocks_[other].y());
  }

  void Carry(const TargetSpec& target, bool on_table) {
    const Eigen::Vector2d xy = TargetXy(target);
    const double z_m = on_table && held_ >= 0 ? HeldSize() / 2.0 : HeldCenter().z();
    const Eigen::Vector3d center(xy.x(), xy.y(), z_m);
    Move(center - block_from_palm_, HeldStyle(/*may_hesitate=*/true, /*wobble=*/true, /*overshoot=*/true));
  }

  void Lower() {
    Eigen::Vector3d center = HeldCenter();
    center.z() = held_ >= 0 ? HeldSize() / 2.0 : center.z();
    Move(center - block_from_palm_, HeldStyle(/*may_hesitate=*/true, /*wobble=*/false, /*overshoot=*/false));
  }

  void LetGo(double open_s) {
    Grip(0.0, open_s);
    if (held_ >= 0) blocks_[held_] = HeldCenter();
    held_ = -1;
    block_from_palm_ = Eigen::Vector3d::Zero();
  }

  void Release() {
    const int index = held_;
    LetGo(options_.grip_open_s);
    const Eigen::Vector3d rise(0, 0, options_.release_rise_m);
    MoveStyle up = EmptyHandStyle(options_.empty_hand_speed_factor);
    up.wobble_m = 0;
    Move(palm_ + rise, up);

    const double align_coin = random_.Uniform();
    const int nudges = random_.Uniform() < 0.5 ? 1 : 2;
    Eigen::Vector2d pushes[2];
    for (auto& push : pushes) {
      const double angle = random_.Uniform(0.0, 2.0 * kPi);
      const double length_m = random_.Uniform(options_.align_min_m, options_.align_max_m);
      push = length_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    if (index >= 0 && align_coin < persona_.align) {
      // Table I: "aligned blocks after the placement": the hand comes back
      // and pushes the block a few millimetres along the table.
      for (int k = 0; k < nudges; ++k) {
        Move(GraspPalm(index), up);
        Grip(options_.align_grip, options_.grip_open_s);
        held_ = index;
        block_from_palm_ = blocks_[index] - palm_;
        Move(palm_ + Eigen::Vector3d(pushes[k].x(), pushes[k].y(), 0.0),
             HeldStyle(/*may_hesitate=*/false, /*wobble=*/false, /*overshoot=*/false));
        LetGo(options_.grip_open_s);
        Move(palm_ + rise, up);
      }
    }
    // Out of the way, resting at the teacher's edge of the table.
    Move(RestPose(), EmptyHandStyle(options_.empty_hand_speed_factor));
  }

  void Shake(double duration_s) {
    // Registration by shaking (section III of the paper): raise the block a
    // little, oscillate it mostly along x, set it back where it was.
    const Eigen::Vector3d start = palm_;
    const MoveStyle style = HeldStyle(/*may_hesitate=*/false, /*wobble=*/false, /*overshoot=*/false);
    Move(start + Eigen::Vector3d(0, 0, persona_.shake_amp_m + 0.01), style);
    if (duration_s > 0) {
      Segment seg = NewSegment(duration_s);
      seg.shake_m = persona_.shake_amp_m * Eigen::Vector3d(1.0, 0.0, options_.shake_z_ratio);
      seg.shake_hz = persona_.shake_hz;
      seg.shake_ramp_s = std::min(options_.shake_ramp_s, duration_s / 4.0);
      Push(seg);
    }
    Move(start, style);
  }

  // The back of the empty hand brushes block `block_id` on its way: the
  // hand comes down beside the block on the side away from `by`, sweeps
  // along `by` and pushes the block that far along the table (it slides
  // without turning), then rises and goes back to rest. The block moves
  // for 0.2-0.5 s, shorter for a faster person (shared/spec/scenario.md).
  // Draws one random number (the slide time) besides its moves' own.
  void Bump(int block_id, const Eigen::Vector2d& by_m) {
    const double slide_coin = random_.Uniform();
    const int index = IndexOf(block_id);
    if (index < 0 || held_ >= 0) {
      Hold(options_.min_segment_s);
      return;
    }
    const double size_m = scenario_.blocks[index].size_m;
    const double length_m = by_m.norm();
    const Eigen::Vector2d dir2 =
        length_m > 1e-9 ? Eigen::Vector2d(by_m / length_m) : Eigen::Vector2d::UnitX();
    const Eigen::Vector3d dir(dir2.x(), dir2.y(), 0.0);
    // Reach of the hand from the palm centre towards the block: the hand
    // is a paddle hand_width wide along x and thin along y, with the open
    // fingers reaching back towards the teacher (-y), as the renderer
    // draws it; the block is a square of size_m.
    const double hand_half_width_m = 0.5 * ArmState().hand_width_m;
    const double hand_reach_m =
        hand_half_width_m * std::abs(dir2.x()) +
        (dir2.y() > 0 ? options_.bump_hand_half_thickness_m : options_.bump_finger_reach_m) *
            std::abs(dir2.y());
    const double block_reach_m = 0.5 * size_m * (std::abs(dir2.x()) + std::abs(dir2.y()));
    const double gap_m = options_.bump_run_up_m;
    const Eigen::Vector3d center = blocks_[index];
    Eigen::Vector3d start = center - dir * (hand_reach_m + block_reach_m + gap_m);
    start.z() = std::max(options_.bump_palm_min_height_m, 0.5 * size_m + options_.bump_palm_above_center_m);
    const Eigen::Vector3d above = start + Eigen::Vector3d(0, 0, size_m + options_.approach_height_m);

    Move(above, EmptyHandStyle(present_ ? options_.empty_hand_speed_factor : options_.entry_speed_factor));
    MoveStyle down = EmptyHandStyle(options_.empty_hand_speed_factor);
    down.wobble_m = 0;
    Move(start, down);

    // The sweep: one minimum-jerk move over the run-up and the push, timed
    // so the block moves for slide_s (from the touch to the stop).
    const double speed_share = std::clamp(std::sqrt(0.25 / persona_.speed_mps), 0.5, 2.0);
    const double slide_s = std::clamp(options_.bump_slide_s * speed_share * (0.8 + 0.4 * slide_coin),
                                      options_.bump_slide_min_s, options_.bump_slide_max_s);
    const double total_m = gap_m + length_m;
    double touch_tau = 0.0;  // MinJerk(touch_tau) = gap / total, by bisection
    if (length_m > 1e-9) {
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (MinJerk(mid) < gap_m / total_m ? lo : hi) = mid;
      }
      touch_tau = 0.5 * (lo + hi);
    }
    // A bump of length 0 brushes the block without moving it.
    const double sweep_s = length_m > 1e-9 ? slide_s / std::max(1e-3, 1.0 - touch_tau) : slide_s;
    Segment seg = NewSegment(sweep_s);
    seg.palm_to = start + dir * total_m;
    seg.pushed_index = index;
    seg.push_palm_start = start;
    seg.push_dir = dir;
    seg.push_gap_m = gap_m;
    seg.push_length_m = length_m;
    const double touch_s = seg.t0_s + touch_tau * sweep_s;
    Push(seg);
    const Eigen::Vector3d from = blocks_[index];
    blocks_[index] = from + dir * length_m;
    bumps_.push_back({static_cast<int>(timings_.size()), block_id, touch_s, t_s_, from, blocks_[index]});

    // The hand goes on: up past the block's top, then back to rest.
    Move(palm_ + Eigen::Vector3d(0, 0, size_m + options_.release_rise_m), down);
    Move(RestPose(), EmptyHandStyle(options_.empty_hand_speed_factor));
  }

  Eigen::Vector3d RestPose() const {
    const double half_width_m = scenario_.table.size_m.x() / 2.0;
    return Eigen::Vector3d(std::clamp(palm_.x(), -half_width_m, half_width_m),
                           -scenario_.table.size_m.y() / 2.0 - options_.rest_beyond_edge_m,
                           options_.rest_height_m);
  }

  void Nudge(const Eigen::Vector2d& delta_m) {
    Move(palm_ + Eigen::Vector3d(delta_m.x(), delta_m.y(), 0.0),
         HeldStyle(/*may_hesitate=*/false, /*wobble=*/false, /*overshoot=*/false));
  }

  const Scenario& scenario_;
  const DemonstratorOptions& options_;
  const DemonstratorSpec persona_;
  Random random_;

  double t_s_ = 0.0;
  Eigen::Vector3d palm_ = Eigen::Vector3d::Zero();
  double grip_ = 0.0;
  int held_ = -1;
  Eigen::Vector3d block_from_palm_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> blocks_;
  bool present_ = false;

  std::vector<Segment> segments_;
  std::vector<Demonstrator::StepTiming> timings_;
  std::vector<Demonstrator::BumpTiming> bumps_;
};

}  // namespace

// Where a bystander's hand is at time t (absolute), or nullopt while it is
// out of view: it reaches in from beyond the far (+y) edge to above `from`,
// sweeps to above `to` at the height, and withdraws the way it came.
std::optional<ArmState> BystanderAt(const BystanderSpec& b, const Scenario& scenario,
                                    const DemonstratorOptions& options, double script_begin_s, double t_s) {
  const double sweep_begin_s = script_begin_s + b.start_s;
  const double sweep_end_s = sweep_begin_s + b.duration_s;
  const double enter_s = sweep_begin_s - kBystanderReachS;
  const double leave_s = sweep_end_s + kBystanderReachS;
  if (t_s < enter_s || t_s > leave_s) return std::nullopt;
  const Eigen::Vector3d from(b.from.x(), b.from.y(), b.height_m);
  const Eigen::Vector3d to(b.to.x(), b.to.y(), b.height_m);
  auto off_desk = [&](const Eigen::Vector3d& over) {
    return Eigen::Vector3d(over.x(), scenario.table.size_m.y() / 2.0 + options.bystander_off_edge_m,
                           b.height_m + options.bystander_off_edge_rise_m);
  };
  Eigen::Vector3d palm;
  if (t_s < sweep_begin_s) {
    palm = off_desk(from) + MinJerk((t_s - enter_s) / kBystanderReachS) * (from - off_desk(from));
  } else if (t_s <= sweep_end_s) {
    palm = from + MinJerk((t_s - sweep_begin_s) / b.duration_s) * (to - from);
  } else {
    palm = to + MinJerk((t_s - sweep_end_s) / kBystanderReachS) * (off_desk(to) - to);
  }
  ArmState arm;
  arm.present = true;
  arm.palm_in_world = palm;
  arm.wrist_in_world = palm + options.bystander_wrist_from_palm_m;
  arm.elbow_in_world = arm.wrist_in_world + options.bystander_elbow_from_wrist_m;
  arm.shoulder_from_elbow_m = options.bystander_shoulder_from_elbow_m;
  arm.grip = 0.0;
  return arm;
}

struct Demonstrator::Impl {
  Scenario scenario;  // for the bystanders and the table
  double script_begin_s = 0.0;
  std::vector<BumpTiming> bumps;
  DemonstratorOptions options;
  std::vector<int> block_ids;
  double fps = 30.0;
  double duration_s = 0.0;
  std::vector<Segment> segments;
  std::vector<StepTiming> timings;
};

Demonstrator::Demonstrator(const Scenario& scenario, const DemonstratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  CheckOptionsOrThrow(options, "Demonstrator");
  impl_->options = options;
  for (const auto& block : scenario.blocks) impl_->block_ids.push_back(block.id);
  impl_->fps = std::isfinite(scenario.fps) && scenario.fps > 0 ? scenario.fps : 30.0;
  Builder builder(scenario, impl_->options);
  builder.Build();
  impl_->segments = builder.TakeSegments();
  impl_->timings = builder.TakeTimings();
  impl_->bumps = builder.TakeBumps();
  impl_->duration_s = builder.duration_s();
  impl_->script_begin_s = impl_->timings.empty() ? options.lead_in_s : impl_->timings.front().begin_s;
  impl_->scenario.table = scenario.table;
  impl_->scenario.bystanders = scenario.bystanders;
}

Demonstrator::~Demonstrator() = default;

double Demonstrator::duration_s() const { return impl_->duration_s; }

int Demonstrator::frame_count() const {
  // Saturates instead of overflowing: a cast of 1e8 s x 30 fps to int was
  // undefined (it came out as 0 frames). The scenario loader refuses any
  // demonstration longer than kMaxDemonstrationS, far below this.
  const double frames = std::floor(impl_->duration_s * impl_->fps + 1e-9) + 1;
  if (!(frames < static_cast<double>(std::numeric_limits<int>::max())))
    return std::numeric_limits<int>::max();
  return static_cast<int>(frames);
}

double Demonstrator::FrameTime(int frame) const { return frame / impl_->fps; }

const std::vector<Demonstrator::StepTiming>& Demonstrator::step_timings() const { return impl_->timings; }

const std::vector<Demonstrator::BumpTiming>& Demonstrator::bumps() const { return impl_->bumps; }

std::vector<Demonstrator::BystanderTiming> Demonstrator::bystander_timings() const {
  std::vector<BystanderTiming> out;
  for (size_t i = 0; i < impl_->scenario.bystanders.size(); ++i) {
    const BystanderSpec& b = impl_->scenario.bystanders[i];
    BystanderTiming t;
    t.index = static_cast<int>(i);
    t.sweep_begin_s = impl_->script_begin_s + b.start_s;
    t.sweep_end_s = t.sweep_begin_s + b.duration_s;
    t.enter_s = t.sweep_begin_s - kBystanderReachS;
    t.leave_s = t.sweep_end_s + kBystanderReachS;
    out.push_back(t);
  }
  return out;
}

DeskState Demonstrator::StateAt(double t_s) const {
  const double t = std::isfinite(t_s) ? std::clamp(t_s, 0.0, impl_->duration_s) : 0.0;
  const auto& segments = impl_->segments;
  auto it = std::upper_bound(segments.begin(), segments.end(), t,
                             [](double value, const Segment& seg) { return value < seg.t0_s; });
  const Segment& seg = it == segments.begin() ? segments.front() : *(it - 1);

  DeskState state;
  state.t_s = t;
  const Eigen::Vector3d palm = PalmAt(seg, t);
  state.arm.present = seg.present;
  state.arm.palm_in_world = palm;
  state.arm.wrist_in_world = palm + impl_->options.wrist_from_palm_m;
  state.arm.elbow_in_world = state.arm.wrist_in_world + impl_->options.elbow_from_wrist_m;
  state.arm.grip = GripAt(seg, t);
  state.blocks.resize(impl_->block_ids.size());
  for (size_t i = 0; i < state.blocks.size(); ++i) {
    BlockState& block = state.blocks[i];
    block.id = impl_->block_ids[i];
    block.held = static_cast<int>(i) == seg.held_index;
    block.center_in_world = block.held ? Eigen::Vector3d(palm + seg.block_from_palm) : seg.block_centers[i];
    if (static_cast<int>(i) == seg.pushed_index) {
      const double pushed_m = PushedBy(seg, palm);
      block.center_in_world += pushed_m * seg.push_dir;
      if (pushed_m > 0 && pushed_m < seg.push_length_m) state.bumped_block = block.id;
    }
  }
  state.held_block = seg.held_index >= 0 ? impl_->block_ids[seg.held_index] : -1;
  for (size_t i = 0; i < impl_->scenario.bystanders.size(); ++i) {
    const auto arm =
        BystanderAt(impl_->scenario.bystanders[i], impl_->scenario, impl_->options, impl_->script_begin_s, t);
    if (arm) {
      state.bystander = *arm;
      state.bystander_index = static_cast<int>(i);
      break;
    }
  }
  return state;
}

}  // namespace heed
