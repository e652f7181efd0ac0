#pragma once

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace heed {

// Parameters of the shake (registration) gesture of the paper's section
// III-C: the demonstrator shakes a block to say "this one matters". A shake
// is repeated reversals of the block's motion along its dominant direction,
// at a few hertz, with swings larger than the tracker's noise.
struct ShakeOptions {
  // Length of the sliding window the reversals are counted in, seconds.
  // Default 1.5 s.
  double window_s = 1.5;
  // Reversals of the dominant direction needed to recognise a shake (and
  // register the block). Default 3 (one and a half oscillations).
  int min_reversals = 3;
  // Reversals after which the block is already reported as shaking (so the
  // gesture's first swings are not read as actions). Must be <=
  // min_reversals. Default 2.
  int candidate_reversals = 2;
  // Smallest swing between two reversals, metres, along the dominant
  // direction: above the tracker's noise, above the overshoot and nudges of
  // ordinary placing. Default 0.02 m: a shake swings 5-8 cm from end to
  // end, while a block seen by one camera whose depth flips between two
  // tag poses wobbles by up to 1.5-2 cm (at 0.015 m that registered an
  // untouched or a carried block in 5 of 11 task 2 development scenarios).
  double min_swing_m = 0.02;
  // Time between successive reversals (a half period), seconds: shorter than
  // min is a tracker glitch, longer than max is not "a few hertz". Defaults
  // 0.05 s and 0.4 s (about 1.25 to 10 Hz).
  double min_half_period_s = 0.05;
  double max_half_period_s = 0.4;
  // The episode ends once the block has been still again: its observed
  // positions over the last still_s seconds (at least still_min_samples of
  // them) stay within still_radius_m of their mean and no reversal happened
  // in that time. Defaults 0.3 s, 3 samples, 0.01 m.
  double still_s = 0.3;
  int still_min_samples = 3;
  double still_radius_m = 0.01;
  // An episode also ends after this long without a reversal even if the
  // block never looks still (carried away while hidden), seconds. Default
  // 2.0 s.
  double quiet_timeout_s = 2.0;

  bool Check(std::string* error) const;
};

// What the shake detector says about one frame of one block.
struct ShakeUpdate {
  bool shaking = false;          // inside a shake episode this frame
  bool recognised_now = false;   // the episode reached min_reversals now
  int episode_start_frame = -1;  // frame where the episode's first swing began
  int reversals = 0;             // fast reversals in the current window
};

// Shake detection for one block from its tracked 3-D positions. Frames where
// the block was not observed (stale, held in the hand) are skipped: the
// oscillation is read from the observed samples alone, so a shake seen by
// one camera or with gaps still counts.
class ShakeDetector {
 public:
  explicit ShakeDetector(const ShakeOptions& options = {});

  // Feeds one frame. `observed` is false when the position is not a fresh
  // measurement (stale track); the position is then ignored.
  ShakeUpdate Update(int frame, double t_s, const Eigen::Vector3d& position_in_world, bool observed);

  bool in_episode() const { return in_episode_; }

 private:
  struct Sample {
    int frame;
    double t_s;
    Eigen::Vector3d position;
  };
  struct Reversal {
    int frame;
    double t_s;
  };
  // Reversals of the window's samples along their principal direction.
  std::vector<Reversal> FindReversals() const;
  bool StillSince(double t_s) const;

  ShakeOptions options_;
  std::deque<Sample> samples_;
  bool in_episode_ = false;
  bool recognised_in_episode_ = false;
  int episode_start_frame_ = -1;
  double last_reversal_t_s_ = -1e300;
  double ignore_before_t_s_ = -1e300;  // end of the last episode
};

}  // namespace heed
