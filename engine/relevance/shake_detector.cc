#include "engine/relevance/shake_detector.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/core/options_check.h"

namespace heed {

bool ShakeOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(window_s > 0)) {
    *error = "ShakeOptions.window_s must be > 0";
    return false;
  }
  if (min_reversals < 1) {
    *error = "ShakeOptions.min_reversals must be >= 1";
    return false;
  }
  if (candidate_reversals < 1 || candidate_reversals > min_reversals) {
    *error = "ShakeOptions.candidate_reversals must be in [1, min_reversals]";
    return false;
  }
  if (!(min_swing_m > 0)) {
    *error = "ShakeOptions.min_swing_m must be > 0";
    return false;
  }
  if (!(min_half_period_s >= 0 && max_half_period_s > min_half_period_s)) {
    *error = "ShakeOptions.min_half_period_s/max_half_period_s must satisfy 0 <= min < max";
    return false;
  }
  if (!(still_s > 0) || still_min_samples < 1 || !(still_radius_m > 0)) {
    *error = "ShakeOptions.still_s, still_min_samples and still_radius_m must be > 0";
    return false;
  }
  if (!(quiet_timeout_s >= still_s)) {
    *error = "ShakeOptions.quiet_timeout_s must be >= still_s";
    return false;
  }
  return true;
}

ShakeDetector::ShakeDetector(const ShakeOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "ShakeDetector");
}

std::vector<ShakeDetector::Reversal> ShakeDetector::FindReversals() const {
  std::vector<Reversal> reversals;
  if (samples_.size() < 3) return reversals;
  const double window_start_t_s = samples_.back().t_s - options_.window_s;
  std::vector<const Sample*> window;
  for (const auto& s : samples_) {
    if (s.t_s >= window_start_t_s && s.t_s > ignore_before_t_s_) window.push_back(&s);
  }
  // A lone sample far from both of its neighbours on the adjacent frames,
  // which agree with each other, is a tracker glitch (a bad one-camera depth
  // estimate), not a swing: a real shake at a few hertz moves less than
  // min_swing_m in one frame.
  std::vector<const Sample*> kept;
  kept.reserve(window.size());
  for (size_t i = 0; i < window.size(); ++i) {
    if (i > 0 && i + 1 < window.size() && window[i - 1]->frame + 1 == window[i]->frame &&
        window[i + 1]->frame == window[i]->frame + 1) {
      const Eigen::Vector3d& before = window[i - 1]->position;
      const Eigen::Vector3d& here = window[i]->position;
      const Eigen::Vector3d& after = window[i + 1]->position;
      if ((here - before).norm() > options_.min_swing_m && (here - after).norm() > options_.min_swing_m &&
          (before - after).norm() < 0.5 * options_.min_swing_m) {
        continue;
      }
    }
    kept.push_back(window[i]);
  }
  window.swap(kept);
  if (window.size() < 3) return reversals;

  // Dominant direction of the motion in the window: the principal axis of
  // the positions (a shake along any axis, or diagonal, projects onto it).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Sample* s : window) mean += s->position;
  mean /= static_cast<double>(window.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Sample* s : window) {
    const Eigen::Vector3d d = s->position - mean;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d axis = solver.eigenvectors().col(2);

  // Reversals with hysteresis: the projected position must retrace at least
  // min_swing_m from its last extremum, so tracker noise never counts.
  const double threshold = options_.min_swing_m;
  int direction = 0;
  const Sample* high = window[0];
  const Sample* low = window[0];
  const Sample* extreme = window[0];
  auto along = [&](const Sample* s) { return axis.dot(s->position - mean); };
  for (const Sample* s : window) {
    const double value = along(s);
    if (direction == 0) {
      if (value > along(high)) high = s;
      if (value < along(low)) low = s;
      if (along(high) - along(low) >= threshold) {
        direction = high->t_s > low->t_s ? 1 : -1;
        extreme = direction > 0 ? high : low;
      }
      continue;
    }
    const double extreme_value = along(extreme);
    if ((direction > 0 && value > extreme_value) || (direction < 0 && value < extreme_value)) {
      extreme = s;
    } else if (std::abs(value - extreme_value) >= threshold) {
      reversals.push_back({extreme->frame, extreme->t_s});
      extreme = s;
      direction = -direction;
    }
  }
  return reversals;
}

bool ShakeDetector::StillSince(double t_s) const {
  std::vector<const Sample*> recent;
  for (const auto& s : samples_) {
    if (s.t_s >= t_s) recent.push_back(&s);
  }
  if (static_cast<int>(recent.size()) < options_.still_min_samples) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Sample* s : recent) mean += s->position;
  mean /= static_cast<double>(recent.size());
  for (const Sample* s : recent) {
    if ((s->position - mean).norm() > options_.still_radius_m) return false;
  }
  return true;
}

ShakeUpdate ShakeDetector::Update(int frame, double t_s, const Eigen::Vector3d& position_in_world,
                                  bool observed) {
  if (observed) {
    samples_.push_back({frame, t_s, position_in_world});
  }
  const double keep_s = std::max(options_.window_s, options_.still_s) + 1e-9;
  while (!samples_.empty() && samples_.front().t_s < t_s - keep_s) samples_.pop_front();

  const std::vector<Reversal> reversals = FindReversals();
  // The run of fast reversals that ends with the latest one.
  int chain = 0;
  size_t chain_first = 0;
  if (!reversals.empty()) {
    chain = 1;
    chain_first = reversals.size() - 1;
    for (size_t i = reversals.size() - 1; i > 0; --i) {
      const double gap_s = reversals[i].t_s - reversals[i - 1].t_s;
      if (gap_s < options_.min_half_period_s || gap_s > options_.max_half_period_s) break;
      ++chain;
      chain_first = i - 1;
    }
    last_reversal_t_s_ = std::max(last_reversal_t_s_, reversals.back().t_s);
  }

  ShakeUpdate update;
  update.reversals = chain;
  if (!in_episode_ && chain >= options_.candidate_reversals) {
    in_episode_ = true;
    recognised_in_episode_ = false;
    // The first swing of the chain began about one half period before its
    // first reversal (the swing before it may be a lift, or noise).
    const double half_period_s = chain > 1 ? (reversals.back().t_s - reversals[chain_first].t_s) / (chain - 1)
                                           : options_.max_half_period_s;
    const double start_t_s = reversals[chain_first].t_s - half_period_s;
    episode_start_frame_ = reversals[chain_first].frame;
    for (const Sample& sample : samples_) {
      if (sample.t_s >= start_t_s - 1e-9) {
        episode_start_frame_ = std::min(episode_start_frame_, sample.frame);
        break;
      }
    }
  }
  if (in_episode_ && !recognised_in_episode_ && chain >= options_.min_reversals) {
    recognised_in_episode_ = true;
    update.recognised_now = true;
  }
  if (in_episode_ && !update.recognised_now) {
    const double quiet_s = t_s - last_reversal_t_s_;
    const bool still = quiet_s >= options_.still_s && StillSince(t_s - options_.still_s);
    if (still || quiet_s >= options_.quiet_timeout_s) {
      in_episode_ = false;
      // The reversals of this episode must not start the next one.
      ignore_before_t_s_ = t_s;
    }
  }
  update.shaking = in_episode_;
  update.episode_start_frame = in_episode_ ? episode_start_frame_ : -1;
  return update;
}

}  // namespace heed
