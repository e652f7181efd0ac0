#pragma once

#include <opencv2/core.hpp>

#include "engine/sim/scenario.h"

namespace heed {

// The optics and exposure stages of a simulated webcam
// (shared/spec/scenario.md, imaging), on an exposure held as CV_32FC3 gray
// levels (0..255, not yet clipped or quantised): pure functions of the
// image and the row times, so any frame can be checked alone.

// Lens blur: a Gaussian of sigma `defocus_px` (none at 0).
void ApplyDefocus(double defocus_px, cv::Mat* exposure);

// Vignetting: brightness falls as 1 - v * (r / r_corner)^2 with r the
// distance from the image centre, so the corners lose the fraction v.
// The gain map for an image of `size` (CV_32FC3).
cv::Mat VignettingGain(const cv::Size& size, double vignetting);

// Mains flicker: row r, exposed at row_time_s[r], is scaled by
// 1 - depth/2 + depth/2 * cos(2 pi hz t_row).
double FlickerGain(const FlickerSpec& flicker, double t_row_s);
void ApplyRowGains(const std::vector<double>& row_gain, cv::Mat* exposure);

// The exposure time of each image row: with a rolling shutter of readout
// `rolling_shutter_s`, row r of `rows` is exposed at t_s + readout * (r /
// (rows - 1) - 1/2), so the middle row is at the frame's time (the time
// the stream stamps on it) and the first row half the readout before it.
double RowTime(double t_s, double rolling_shutter_s, int row, int rows);

// A camera's auto exposure (shared/spec/scenario.md, imaging.auto_exposure):
// a gain on the exposure that follows the mean brightness. Each frame is
// taken at the current gain; its mean gray level m (0..1, after clipping at
// full scale) then moves the gain so that the next frame of the same scene
// would have m + rate * (target - m), i.e. `rate` of the remaining error is
// corrected per frame. The first frame starts from the converged gain (the
// camera ran before the demonstration started). Frames in order.
class AutoExposure {
 public:
  explicit AutoExposure(const AutoExposureSpec& spec) : spec_(spec) {}
  // Applies the gain to `exposure` (CV_32FC3 gray levels) and updates it
  // from the result. Returns the gain used.
  double Apply(cv::Mat* exposure);
  double gain() const { return gain_; }

 private:
  AutoExposureSpec spec_;
  bool started_ = false;
  double gain_ = 1.0;
};
// The gain stays within these (a webcam's analogue gain and exposure time
// cover about this range): a black frame does not make it run away.
constexpr double kMinAutoExposureGain = 0.2;
constexpr double kMaxAutoExposureGain = 8.0;

}  // namespace heed
