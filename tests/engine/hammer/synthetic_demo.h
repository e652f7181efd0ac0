#pragma once

// Hand-written demonstration trajectories for the recogniser's tests: a
// single simulated hand moves one block at a time along minimum-jerk
// segments, with the persona effects of the scenario spec (pauses,
// hesitation, overshoot, lingering lifts, nudges, shakes), and perception's
// noise is added on top (Gaussian position noise, stale frames while the
// hand covers a block). It is not the project's simulator: it exists so
// the recogniser's tests do not depend on simulator truth.

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/hammer/hammer.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {
namespace synthetic {

struct DemoFrame {
  WorldState world;
  RelevanceFrame relevance;
};

class SyntheticDemo {
 public:
  struct Persona {
    double speed_mps = 0.25;      // peak speed of a loaded (minimum-jerk) move
    double min_segment_s = 0.25;  // shortest move
    double pause_s = 0.3;         // still time after each step
    double fps = 30;
  };

  SyntheticDemo(const std::map<int, Eigen::Vector2d>& blocks_xy, double size_m = 0.06) : size_m_(size_m) {
    for (const auto& [id, xy] : blocks_xy) {
      truth_[id] = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * size_m);
      order_.push_back(id);
    }
    Still(0.5);
  }

  Persona& persona() { return persona_; }

  // Blocks always relevant (e.g. a TRV left high by spill or an earlier move).
  void SetAlwaysRelevant(std::vector<int> ids) { always_relevant_ = std::move(ids); }
  // A block's TRV as the fake relevance stage reports it once touched
  // (default 50) or when always relevant.
  void SetTrv(int id, double trv) { trv_override_[id] = trv; }
  // The relevance stage's lag: block `id` is relevant (and has its TRV)
  // only from `delay_s` after the hand began to reach for it (eq. 1's TRV
  // rises slowly while the hand takes most of the saliency).
  void SetRelevanceDelay(int id, double delay_s) { relevance_delay_s_[id] = delay_s; }
  // Saliency spill: a block the held block passes within `radius_m`
  // (horizontally) of is relevant for `memory_s` afterwards, with TRV 20
  // (default 0.09 m, 4 s; radius 0 turns spill off).
  void SetSpill(double radius_m, double memory_s) {
    spill_radius_m_ = radius_m;
    spill_memory_s_ = memory_s;
  }

  // Holds everything still.
  void Still(double seconds) {
    const int n = Frames(seconds);
    for (int i = 0; i < n; ++i) Push();
  }

  // The hand reaches block `id` and closes on it: the block is hidden
  // (stale) for `hidden_s` at the end of the reach.
  void Grasp(int id, double reach_s = 0.5, double hidden_s = 0.2) {
    held_ = id;
    touched_.insert(id);
    const int n = Frames(reach_s);
    const int hidden = Frames(hidden_s);
    for (int i = 0; i < n; ++i) {
      if (i >= n - hidden) stale_now_.insert(id);
      Push();
      stale_now_.clear();
    }
  }

  // Raises the held block by h; the first `linger_fraction` of the height
  // takes `linger_s` (slow start, Fig. 5(c)).
  void Lift(double h, double linger_s = 0, double linger_fraction = 0.25) {
    if (linger_s > 0) {
      MoveHeldTo(Held() + Eigen::Vector3d(0, 0, h * linger_fraction), linger_s);
      MoveHeldTo(Held() + Eigen::Vector3d(0, 0, h * (1 - linger_fraction)));
    } else {
      MoveHeldTo(Held() + Eigen::Vector3d(0, 0, h));
    }
    Still(persona_.pause_s);
  }

  // Runs the steps in `steps` (Lift, Lower, ...) with the held block hidden
  // by the hand: the tracker holds the position it had before them (no
  // stale-gap bridge in front of HAMMER here).
  template <typename Steps>
  void WhileHidden(Steps steps) {
    stale_now_.insert(held_);
    steps();
    stale_now_.clear();
  }

  // Carries the held block horizontally to (x, y) at its height. With
  // `hesitate_at` in (0, 1) it stops there for `hesitate_s`; with
  // `overshoot_m` it goes that far past the target and settles back.
  void Carry(double x, double y, double hesitate_at = 0, double hesitate_s = 0, double overshoot_m = 0,
             double wobble_m = 0) {
    const Eigen::Vector3d from = Held();
    Eigen::Vector3d to(x, y, from.z());
    const Eigen::Vector3d dir = (to - from).normalized();
    wobble_m_ = wobble_m;
    if (hesitate_at > 0 && hesitate_at < 1) {
      MoveHeldTo(from + hesitate_at * (to - from));
      const int n = Frames(hesitate_s);
      for (int i = 0; i < n; ++i) {
        truth_[held_] += Eigen::Vector3d(0.0015 / n, 0, 0);  // drift of the hand
        Push();
      }
    }
    if (overshoot_m > 0) {
      MoveHeldTo(to + dir * overshoot_m);
      wobble_m_ = 0;
      MoveHeldTo(to, persona_.min_segment_s);
    } else {
      MoveHeldTo(to);
    }
    wobble_m_ = 0;
    Still(persona_.pause_s);
  }
  void CarryRightOf(int other, double gap = 0.02, double hesitate_at = 0, double hesitate_s = 0,
                    double overshoot_m = 0) {
    const Eigen::Vector3d o = truth_.at(other);
    Carry(o.x() + size_m_ + gap, o.y(), hesitate_at, hesitate_s, overshoot_m);
  }
  void CarryLeftOf(int other, double gap = 0.02, double hesitate_at = 0, double hesitate_s = 0,
                   double overshoot_m = 0) {
    const Eigen::Vector3d o = truth_.at(other);
    Carry(o.x() - size_m_ - gap, o.y(), hesitate_at, hesitate_s, overshoot_m);
  }

  // Puts the held block down on the table.
  void Lower() {
    Eigen::Vector3d to = Held();
    to.z() = 0.5 * size_m_;
    MoveHeldTo(to);
  }

  // Opens the hand; `nudges` are small pushes (dx, dy) on the table right
  // after (Table I, aligning).
  void Release(const std::vector<Eigen::Vector2d>& nudges = {}) {
    Still(0.2);
    for (const Eigen::Vector2d& d : nudges) {
      Still(0.15);
      MoveHeldTo(Held() + Eigen::Vector3d(d.x(), d.y(), 0), 0.25);
    }
    held_ = -1;
    Still(0.3 + persona_.pause_s);
  }

  // Oscillates the held block along x (and a little z) for `seconds`; the
  // fake relevance stage flags it as shaking from `flag_delay_s` after the
  // start until the end, and registers it then.
  void Shake(double seconds, double hz = 4, double amp_m = 0.03, double flag_delay_s = 0.3) {
    const int id = held_;
    const Eigen::Vector3d centre = Held();
    const int n = Frames(seconds);
    const int delay = Frames(flag_delay_s);
    for (int i = 0; i < n; ++i) {
      const double t = i / persona_.fps;
      const double envelope = std::min({1.0, t / 0.25, (seconds - t) / 0.25});
      const double phase = std::sin(2 * M_PI * hz * t);
      truth_[id] =
          centre + Eigen::Vector3d(amp_m * envelope * phase, 0, 0.3 * amp_m * envelope * std::abs(phase));
      if (i >= delay) {
        shaking_now_.insert(id);
        registered_.insert(id);
      }
      Push();
      shaking_now_.clear();
    }
    truth_[id] = centre;
    Still(0.2);
  }

  // The empty hand brushes block `id` (no grasp; the hand is elsewhere
  // otherwise): it slides by (dx, dy) on the table in `duration_s`, the
  // scenario spec's `bump` step. With `raises_trv` the fake relevance stage
  // counts it as touched from then on (a TRV that the impulse pushed over
  // the threshold); otherwise its relevance is left as it was.
  void Bump(int id, double dx, double dy, double duration_s = 0.3, bool raises_trv = true) {
    const int held = held_;
    held_ = id;
    if (raises_trv) touched_.insert(id);
    MoveHeldTo(Held() + Eigen::Vector3d(dx, dy, 0), duration_s);
    held_ = held;
    Still(0.3 + persona_.pause_s);
  }

  // The noisy per-frame output of perception and the fake relevance stage.
  // `noise_m` is the 1-sigma position noise per axis.
  std::vector<DemoFrame> Render(unsigned seed, double noise_m = 0.002) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise_m);
    std::vector<DemoFrame> out;
    std::map<int, Eigen::Vector3d> last_seen;
    std::map<int, Eigen::Vector3d> previous;
    std::map<int, double> spill_until;
    std::map<int, size_t> first_touched;
    std::set<int> registered_before;
    for (size_t f = 0; f < frames_.size(); ++f) {
      const RawFrame& raw = frames_[f];
      for (int id : raw.touched) first_touched.emplace(id, f);
      DemoFrame frame;
      frame.world.frame = static_cast<int>(f);
      frame.world.t_s = f / persona_.fps;
      frame.world.camera_pose_valid = {true, true};
      for (int id : order_) {
        TrackedBlock b;
        b.id = id;
        b.size_m = size_m_;
        b.ever_seen = true;
        const bool stale = raw.stale.count(id) > 0 && last_seen.count(id);
        if (stale) {
          b.position_in_world = last_seen.at(id);
          b.stale = true;
          b.seen_by = 0;
        } else {
          b.position_in_world = raw.truth.at(id) + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
          b.seen_by = 2;
          last_seen[id] = b.position_in_world;
        }
        if (previous.count(id)) {
          b.velocity_mps = (b.position_in_world - previous.at(id)) * persona_.fps;
        }
        previous[id] = b.position_in_world;
        frame.world.blocks.push_back(b);
      }
      RelevanceFrame& r = frame.relevance;
      r.frame = frame.world.frame;
      r.t_s = frame.world.t_s;
      std::set<int> relevant;
      for (int id : raw.touched) {
        auto delay = relevance_delay_s_.find(id);
        if (delay == relevance_delay_s_.end() || f >= first_touched.at(id) + delay->second * persona_.fps) {
          relevant.insert(id);
        }
      }
      relevant.insert(always_relevant_.begin(), always_relevant_.end());
      relevant.insert(raw.registered.begin(), raw.registered.end());
      if (raw.held >= 0) {
        for (int id : order_) {
          if (id == raw.held) continue;
          const Eigen::Vector3d d = raw.truth.at(raw.held) - raw.truth.at(id);
          if (std::hypot(d.x(), d.y()) < spill_radius_m_)
            spill_until[id] = f + spill_memory_s_ * persona_.fps;
        }
      }
      std::set<int> spilled;
      for (const auto& [id, until] : spill_until) {
        if (f <= until && !relevant.count(id)) spilled.insert(id);
      }
      for (int id : order_) {
        double trv = relevant.count(id) ? 50.0 : spilled.count(id) ? 20.0 : 0.0;
        if (relevant.count(id) && trv_override_.count(id)) trv = trv_override_.at(id);
        r.trv[id] = trv;
      }
      relevant.insert(spilled.begin(), spilled.end());
      r.relevant.assign(relevant.begin(), relevant.end());
      r.registered.assign(raw.registered.begin(), raw.registered.end());
      r.shaking.assign(raw.shaking.begin(), raw.shaking.end());
      // The shake is recognised where the block first counts as registered.
      for (int id : raw.registered) {
        if (registered_before.count(id)) continue;
        r.shakes_recognised.push_back(id);
        r.new_registrations.push_back({id, r.frame, r.t_s});
      }
      registered_before = raw.registered;
      out.push_back(frame);
    }
    return out;
  }

  int frame_count() const { return static_cast<int>(frames_.size()); }
  Eigen::Vector3d TruthOf(int id) const { return truth_.at(id); }

 private:
  struct RawFrame {
    std::map<int, Eigen::Vector3d> truth;
    std::set<int> stale;
    std::set<int> touched;
    std::set<int> registered;
    std::set<int> shaking;
    int held = -1;
  };

  int Frames(double seconds) const {
    return std::max(0, static_cast<int>(std::lround(seconds * persona_.fps)));
  }
  Eigen::Vector3d Held() const { return truth_.at(held_); }

  // Minimum-jerk move of the held block; duration from the persona speed
  // unless given.
  void MoveHeldTo(const Eigen::Vector3d& to, double duration_s = 0) {
    const Eigen::Vector3d from = Held();
    const double dist = (to - from).norm();
    // A minimum-jerk move peaks at 1.875 times its mean speed.
    if (duration_s <= 0) {
      duration_s = std::max(persona_.min_segment_s, 1.875 * dist / persona_.speed_mps);
    }
    const int n = std::max(1, Frames(duration_s));
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(to - from);
    if (side.norm() > 0) side.normalize();
    for (int i = 1; i <= n; ++i) {
      const double tau = static_cast<double>(i) / n;
      const double s = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
      truth_[held_] = from + s * (to - from) + side * wobble_m_ * std::sin(M_PI * tau);
      Push();
    }
  }

  void Push() {
    RawFrame raw;
    raw.truth = truth_;
    raw.stale = stale_now_;
    raw.touched = touched_;
    raw.registered = registered_;
    raw.shaking = shaking_now_;
    raw.held = held_;
    frames_.push_back(raw);
  }

  double size_m_;
  Persona persona_;
  std::map<int, Eigen::Vector3d> truth_;
  std::vector<int> order_;
  std::vector<int> always_relevant_;
  std::map<int, double> trv_override_;
  std::map<int, double> relevance_delay_s_;
  int held_ = -1;
  double wobble_m_ = 0;
  double spill_radius_m_ = 0.09;
  double spill_memory_s_ = 4.0;
  std::set<int> touched_, registered_, stale_now_, shaking_now_;
  std::vector<RawFrame> frames_;
};

// Runs HAMMER over `frames` as the lagged recogniser feeds it: each frame
// with the blocks relevant at any of the next `ahead_frames` frames (those
// it has seen by the time it decides; HammerOptions::gate_models). Returns
// every HammerFrame.
inline std::vector<HammerFrame> RunWithLookahead(Hammer& hammer, const std::vector<DemoFrame>& frames,
                                                 int ahead_frames = 300) {
  std::vector<HammerFrame> out;
  std::map<int, int> counts;
  size_t next = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (; next < frames.size() && next <= f + ahead_frames; ++next) {
      for (int id : frames[next].relevance.relevant) ++counts[id];
    }
    std::set<int> ahead;
    for (const auto& [id, n] : counts) {
      if (n > 0) ahead.insert(id);
    }
    out.push_back(hammer.Update(frames[f].world, frames[f].relevance, ahead));
    for (int id : frames[f].relevance.relevant) --counts[id];
  }
  return out;
}

// The paper's task 2 (resources/scenarios/task2-example.json): block 4 is
// registered by a shake, block 3 is moved (its TRV stays high), block 1 is
// set down left of 4, then right of 4, between 4 and 3 (Fig. 5(d)).
inline void ScriptTask2(SyntheticDemo& demo, double last_gap_m = 0.02) {
  demo.Grasp(4);
  demo.Shake(1.5);
  demo.Release();
  demo.Grasp(3);
  demo.Lift(0.06);
  demo.Carry(0.05, 0.05);
  demo.Lower();
  demo.Release();
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryLeftOf(4);
  demo.Lower();
  demo.Release();
  demo.Grasp(1);
  demo.Lift(0.1);
  demo.CarryRightOf(4, last_gap_m);
  demo.Lower();
  demo.Release();
  demo.Still(1.0);
}

inline SyntheticDemo Task2Desk() {
  return SyntheticDemo({{4, {-0.1, 0.05}}, {2, {-0.3, -0.12}}, {3, {0.3, 0.05}}, {1, {0.22, -0.1}}});
}

}  // namespace synthetic
}  // namespace heed
