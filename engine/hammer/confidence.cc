#include "engine/hammer/confidence.h"

namespace heed {

void Confidence::Update(bool correct) {
  const double step = 1.0 + rewards_;
  if (correct) {
    running_ += step;
    ++rewards_;
  } else {
    running_ -= step;
    if (running_ <= 0) {
      running_ = 0;
      rewards_ = 0;
    }
  }
}

double ConfRatio(double conf_max, double mu, double lead_factor) {
  if (mu <= 0 || lead_factor <= 0) return 0.0;
  return conf_max / (lead_factor * mu);
}

}  // namespace heed
