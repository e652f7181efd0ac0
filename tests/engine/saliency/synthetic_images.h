#pragma once

// Synthetic camera images for the saliency tests and benchmark.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace heed {

// A smooth random texture: uniform noise blurred, stretched to [40, 215].
inline cv::Mat Texture(cv::Size size, uint64_t seed, double blur_sigma_px) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), blur_sigma_px);
  cv::normalize(noise, noise, 40, 215, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

// Adds Gaussian sensor noise of `sigma` gray levels to a gray image, as the
// simulator does, and returns it as BGR (what a frame source delivers).
inline cv::Mat AddNoise(const cv::Mat& image, double sigma, cv::RNG* rng) {
  cv::Mat noise(image.size(), CV_32F);
  rng->fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat sum;
  image.convertTo(sum, CV_32F);
  sum += noise;
  cv::Mat out;
  sum.convertTo(out, CV_8U);
  cv::Mat bgr;
  cv::cvtColor(out, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace heed
