#include "engine/hammer/block_motion.h"

#include <algorithm>
#include <cmath>

#include "engine/core/options_check.h"

namespace heed {

bool MotionOptions::Check(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(window_s > 0)) return fail("MotionOptions.window_s must be > 0 s");
  if (min_fit_samples < 2) return fail("MotionOptions.min_fit_samples must be >= 2");
  if (!(noise_two_cameras_m > 0)) return fail("MotionOptions.noise_two_cameras_m must be > 0 m");
  if (!(noise_one_camera_m > 0)) return fail("MotionOptions.noise_one_camera_m must be > 0 m");
  if (!(noise_interpolated_m > 0)) return fail("MotionOptions.noise_interpolated_m must be > 0 m");
  if (!(noise_sigmas > 0)) return fail("MotionOptions.noise_sigmas must be > 0");
  if (!(min_margin_m >= 0)) return fail("MotionOptions.min_margin_m must be >= 0 m");
  if (history_frames < 2) return fail("MotionOptions.history_frames must be >= 2");
  return true;
}

BlockMotionTracker::BlockMotionTracker(const MotionOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "BlockMotionTracker");
  estimates_.push_back(invalid_);
}

const BlockMotion& BlockMotionTracker::Past(int frames_back) const {
  if (frames_back < 0 || frames_back >= static_cast<int>(estimates_.size())) return invalid_;
  return estimates_[estimates_.size() - 1 - frames_back];
}

const BlockMotion& BlockMotionTracker::AtOrBefore(double t_s) const {
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it) {
    if (it->valid && it->t_s <= t_s + 1e-9) return *it;
  }
  return invalid_;
}

const BlockMotion& BlockMotionTracker::Update(const TrackedBlock& block, int frame, double t_s) {
  Sample sample;
  sample.t_s = t_s;
  sample.position_m = block.position_in_world;
  sample.sigma_m = block.interpolated   ? options_.noise_interpolated_m
                   : block.seen_by >= 2 ? options_.noise_two_cameras_m
                                        : options_.noise_one_camera_m;
  sample.stale = block.stale || !block.ever_seen;
  samples_.push_back(sample);
  // Keep a little more than the window so a late frame does not starve it.
  while (!samples_.empty() && t_s - samples_.front().t_s > 2.0 * options_.window_s + 1e-9) {
    samples_.pop_front();
  }

  BlockMotion motion;
  motion.frame = frame;
  motion.t_s = t_s;
  motion.size_m = block.size_m;

  // Weighted least squares p(t) = c + v (t - t_s), weights 1 / sigma^2.
  double sw = 0, st = 0, stt = 0, first_t = t_s;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero(), stp = Eigen::Vector3d::Zero();
  int count = 0;
  for (const Sample& s : samples_) {
    if (s.stale || t_s - s.t_s > options_.window_s + 1e-6) continue;
    const double w = 1.0 / (s.sigma_m * s.sigma_m);
    const double t = s.t_s - t_s;
    sw += w;
    st += w * t;
    stt += w * t * t;
    sp += w * s.position_m;
    stp += w * t * s.position_m;
    first_t = std::min(first_t, s.t_s);
    ++count;
  }
  const double det = sw * stt - st * st;
  const bool enough = !sample.stale && count >= options_.min_fit_samples &&
                      (t_s - first_t) >= 0.5 * options_.window_s && det > 0;
  if (enough) {
    motion.valid = true;
    motion.velocity_mps = (sw * stp - st * sp) / det;
    motion.position_m = (sp - motion.velocity_mps * st) / sw;
    motion.displacement_m = motion.velocity_mps * options_.window_s;
    motion.window_start_m = motion.position_m - motion.displacement_m;
    const double slope_sigma = std::sqrt(sw / det);
    motion.margin_m =
        std::max(options_.min_margin_m, options_.noise_sigmas * slope_sigma * options_.window_s);
    motion.moving = motion.displacement_m.cwiseAbs().maxCoeff() > motion.margin_m;
  } else {
    motion.position_m = block.position_in_world;
    motion.window_start_m = block.position_in_world;
  }
  estimates_.push_back(motion);
  while (static_cast<int>(estimates_.size()) > options_.history_frames) estimates_.pop_front();
  return estimates_.back();
}

}  // namespace heed
