#pragma once

namespace heed {

// The confidence of one inverse model, eq. (2) of the paper:
//   conf(t) = conf(t-1) + 1 + N_r   if the forward model's prediction was correct,
//   conf(t) = conf(t-1) - 1 - N_r   otherwise,
// with N_r the number of times the model has been rewarded in the past.
//
// Readings (docs/recognition.md):
// - N_r is the number of rewards *before* this one, so a model's first
//   correct prediction adds 1, the second 2, and so on (1, 3, 6, 10, 15).
// - The running value is floored at 0 and keeps counting; eps (10 in the
//   paper) applies to the value *reported*: it reads 0 while the running
//   value is under eps. Clamping the running value itself would keep every
//   model at 0 for ever (0 + 1 < 10).
// - N_r counts the rewards of the current run of non-zero confidence: it
//   resets to 0 when the running value falls back to 0. Without a reset N_r
//   grows without bound over a long demonstration and one lucky frame would
//   lift a long-dead model straight over eps. It is not reset when the
//   block comes to rest: a model left at a high value with N_r = 0 would
//   then take hundreds of frames to fall back.
class Confidence {
 public:
  // Applies one step of eq. (2).
  void Update(bool correct);

  // The running value (floored at 0, not thresholded).
  double running() const { return running_; }
  // The value as reported: 0 while running() < epsilon, running() otherwise.
  double Reported(double epsilon) const { return running_ < epsilon ? 0.0 : running_; }
  // N_r: rewards in the current run of non-zero confidence.
  int rewards() const { return rewards_; }

 private:
  double running_ = 0;
  int rewards_ = 0;
};

// Eq. (3): conf_ratio = conf_max / (lead_factor * mu), lead_factor = 2 in the
// paper. Returns 0 when mu <= 0 (nothing to lead over).
double ConfRatio(double conf_max, double mu, double lead_factor);

}  // namespace heed
