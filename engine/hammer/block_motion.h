#pragma once

#include <deque>
#include <string>

#include <Eigen/Core>

#include "engine/perception/world_state.h"

namespace heed {

// How a block's recent motion is estimated from perception's positions.
// Positions carry ~1-3 mm of noise when two cameras see the block; with
// one camera they jitter as little but can be biased by 1-3 cm, a bias that
// changes slowly while the block is held and jumps when the second camera
// picks it up. Motion is judged from a weighted straight-line fit over a
// short window rather than from frame-to-frame differences.
struct MotionOptions {
  // Length of the fit window (s, default 0.2 = 6 frame intervals at 30 fps).
  // Longer is steadier and slower to notice a change of direction.
  double window_s = 0.2;
  // Fewest fresh (not stale) samples in the window for an estimate
  // (default 4); with fewer the block's motion is unknown this frame and its
  // models are not updated.
  int min_fit_samples = 4;
  // Position noise (1 sigma, per axis) of a block seen by two cameras
  // (m, default 0.002).
  double noise_two_cameras_m = 0.002;
  // Position noise (1 sigma, per axis) of a block seen by one camera
  // (m, default 0.004). Measured on the development set's pipeline traces:
  // under 1 mm frame to frame, but a single camera's depth can jump by 2-5
  // cm when the tags it sees change, which at 0.002 read as a spurious
  // lateral move during a sloppy demonstrator's carry. Larger values widen
  // the motion margin (about 14 mm over the window at 0.004) until a lift
  // seen by one camera is too slow to count as motion: with the stale-gap
  // bridge (pipeline), 0.004 keeps the lifts of both shared examples and
  // loses the spurious move; 0.006 loses task 2's first lift of block 1,
  // 0.008 task 1's.
  double noise_one_camera_m = 0.004;
  // Position noise of a block the stale-gap bridge interpolated while it
  // was hidden (m, default 0.001): a straight line between two sightings
  // has their offset but no frame-to-frame jitter, so a slow motion
  // hidden under the hand (a hesitant set-down) still counts as motion.
  double noise_interpolated_m = 0.001;
  // A displacement over the window counts as motion when it exceeds this
  // many standard deviations of the fitted displacement (default 3).
  double noise_sigmas = 3.0;
  // Floor of the motion margin (m over the window, default 0.004).
  double min_margin_m = 0.004;
  // How many past estimates a tracker keeps (frames, default 30).
  int history_frames = 30;

  bool Check(std::string* error) const;
};

// One block's motion at one frame, from the fit over the last window.
struct BlockMotion {
  bool valid = false;  // false: too few fresh samples, motion unknown
  int frame = 0;
  double t_s = 0;
  double size_m = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();      // fitted, at t
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();    // fitted slope
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();  // velocity * window
  Eigen::Vector3d window_start_m = Eigen::Vector3d::Zero();  // fitted, at t - window
  // Noise margin on any axis of displacement_m (m): noise_sigmas standard
  // deviations of the fitted displacement, at least min_margin_m.
  double margin_m = 0;
  // Some axis of displacement_m exceeds margin_m.
  bool moving = false;
};

// Keeps a block's recent positions and fits its motion each frame. The
// velocity perception reports is not used: it is a finite difference that
// stops (reads 0) while the block is stale.
class BlockMotionTracker {
 public:
  // Throws std::invalid_argument when the options fail Check().
  explicit BlockMotionTracker(const MotionOptions& options = MotionOptions());

  // Adds this frame's observation and returns the new estimate. Stale
  // samples (position frozen while the block is hidden) are left out of the
  // fit; a stale current sample makes the estimate invalid.
  const BlockMotion& Update(const TrackedBlock& block, int frame, double t_s);

  const BlockMotion& current() const { return estimates_.back(); }
  // The estimate `frames_back` updates ago (0 = current); an invalid
  // estimate when the tracker has not seen that many frames.
  const BlockMotion& Past(int frames_back) const;
  // The newest estimate made at or before t_s; an invalid estimate when
  // there is none in the history.
  const BlockMotion& AtOrBefore(double t_s) const;

 private:
  struct Sample {
    double t_s = 0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    double sigma_m = 0;
    bool stale = false;
  };

  MotionOptions options_;
  std::deque<Sample> samples_;
  std::deque<BlockMotion> estimates_;
  BlockMotion invalid_;
};

}  // namespace heed
