#include "engine/sim/camera_effects.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Mean gray level of an exposure as the camera meters it: clipped at full
// scale, the three channels averaged, 0..1.
double MeteredMean(const cv::Mat& exposure, double gain) {
  cv::Mat clipped;
  cv::min(exposure * gain, 255.0, clipped);
  const cv::Scalar m = cv::mean(clipped);
  return (m[0] + m[1] + m[2]) / (3.0 * 255.0);
}

}  // namespace

void ApplyDefocus(double defocus_px, cv::Mat* exposure) {
  if (!(defocus_px > 0)) return;
  cv::GaussianBlur(*exposure, *exposure, cv::Size(0, 0), defocus_px, defocus_px, cv::BORDER_REFLECT);
}

cv::Mat VignettingGain(const cv::Size& size, double vignetting) {
  cv::Mat gain(size, CV_32FC3);
  const double cx = (size.width - 1) / 2.0;
  const double cy = (size.height - 1) / 2.0;
  const double corner2 = std::max(cx * cx + cy * cy, 1e-9);
  for (int v = 0; v < size.height; ++v) {
    cv::Vec3f* row = gain.ptr<cv::Vec3f>(v);
    for (int u = 0; u < size.width; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / corner2;
      const float g = static_cast<float>(1.0 - vignetting * r2);
      row[u] = cv::Vec3f(g, g, g);
    }
  }
  return gain;
}

double FlickerGain(const FlickerSpec& flicker, double t_row_s) {
  if (!flicker.on) return 1.0;
  return 1.0 - flicker.depth / 2 + flicker.depth / 2 * std::cos(2 * kPi * flicker.hz * t_row_s);
}

void ApplyRowGains(const std::vector<double>& row_gain, cv::Mat* exposure) {
  for (int v = 0; v < exposure->rows && v < static_cast<int>(row_gain.size()); ++v) {
    if (row_gain[static_cast<size_t>(v)] == 1.0) continue;
    cv::Mat row = exposure->row(v);
    row *= row_gain[static_cast<size_t>(v)];
  }
}

double RowTime(double t_s, double rolling_shutter_s, int row, int rows) {
  if (rows <= 1 || !(rolling_shutter_s > 0)) return t_s;
  return t_s + rolling_shutter_s * (static_cast<double>(row) / (rows - 1) - 0.5);
}

double AutoExposure::Apply(cv::Mat* exposure) {
  if (!started_) {
    // Converged on the first frame: a few steps of the full correction
    // (clipping makes the mean's response to the gain less than linear).
    gain_ = 1.0;
    for (int i = 0; i < 8; ++i) {
      const double m = MeteredMean(*exposure, gain_);
      if (m <= 1e-6) break;
      gain_ = std::clamp(gain_ * spec_.target / m, kMinAutoExposureGain, kMaxAutoExposureGain);
    }
    started_ = true;
  }
  const double used = gain_;
  *exposure *= used;
  const double m = MeteredMean(*exposure, 1.0);
  if (m > 1e-6) {
    const double wanted = m + spec_.rate * (spec_.target - m);
    gain_ = std::clamp(gain_ * wanted / m, kMinAutoExposureGain, kMaxAutoExposureGain);
  } else {
    gain_ = std::clamp(gain_ * (1 + spec_.rate), kMinAutoExposureGain, kMaxAutoExposureGain);
  }
  return used;
}

}  // namespace heed
