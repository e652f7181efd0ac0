#include "engine/saliency/motion_saliency.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/core/cpu_clock.h"
#include "engine/core/options_check.h"

namespace heed {

bool NormalizationOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(range_max > 0)) {
    *error = "NormalizationOptions.range_max must be > 0";
    return false;
  }
  if (!(local_max_min_fraction >= 0 && local_max_min_fraction < 1)) {
    *error = "NormalizationOptions.local_max_min_fraction must be in [0, 1)";
    return false;
  }
  return true;
}

bool MotionSaliencyOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(noise_floor_px >= 0)) {
    *error = "MotionSaliencyOptions.noise_floor_px must be >= 0";
    return false;
  }
  if (!(preblur_sigma_px >= 0)) {
    *error = "MotionSaliencyOptions.preblur_sigma_px must be >= 0";
    return false;
  }
  if (!(change_threshold_gray >= 0)) {
    *error = "MotionSaliencyOptions.change_threshold_gray must be >= 0";
    return false;
  }
  if (change_window_px < 1 || change_window_px % 2 == 0) {
    *error = "MotionSaliencyOptions.change_window_px must be odd and >= 1";
    return false;
  }
  if (change_dilate_px < 0) {
    *error = "MotionSaliencyOptions.change_dilate_px must be >= 0";
    return false;
  }
  if (centre_level_min < 0 || centre_level_max < centre_level_min) {
    *error = "MotionSaliencyOptions.centre_level_min/centre_level_max must satisfy 0 <= min <= max";
    return false;
  }
  if (delta_min < 1 || delta_max < delta_min) {
    *error = "MotionSaliencyOptions.delta_min/delta_max must satisfy 1 <= min <= max";
    return false;
  }
  if (pyramid_levels < centre_level_max + delta_max || pyramid_levels > 12) {
    *error = "MotionSaliencyOptions.pyramid_levels must be in [centre_level_max + delta_max, 12]";
    return false;
  }
  if (sum_level < 0 || sum_level > pyramid_levels) {
    *error = "MotionSaliencyOptions.sum_level must be in [0, pyramid_levels]";
    return false;
  }
  if (flow_level < -1 || flow_level > centre_level_min) {
    *error = "MotionSaliencyOptions.flow_level must be -1 (automatic) or in [0, centre_level_min]";
    return false;
  }
  if (brightness_rows_px < 1) {
    *error = "MotionSaliencyOptions.brightness_rows_px must be >= 1";
    return false;
  }
  if (flow_crop_margin_px < -1) {
    *error = "MotionSaliencyOptions.flow_crop_margin_px must be -1 (whole frame) or >= 0";
    return false;
  }
  if (flow_max_width_px < 16) {
    *error = "MotionSaliencyOptions.flow_max_width_px must be >= 16";
    return false;
  }
  if (dis_variational_iterations < -1) {
    *error = "MotionSaliencyOptions.dis_variational_iterations must be -1 (preset) or >= 0";
    return false;
  }
  if (dis_gradient_descent_iterations < -1 || dis_gradient_descent_iterations == 0) {
    *error = "MotionSaliencyOptions.dis_gradient_descent_iterations must be -1 (preset) or >= 1";
    return false;
  }
  if (dis_patch_stride < -1 || dis_patch_stride == 0) {
    *error = "MotionSaliencyOptions.dis_patch_stride must be -1 (preset) or >= 1";
    return false;
  }
  if (!(reference_motion_px > 0)) {
    *error = "MotionSaliencyOptions.reference_motion_px must be > 0";
    return false;
  }
  if (!(reference_region_fraction > 0 && reference_region_fraction <= 1)) {
    *error = "MotionSaliencyOptions.reference_region_fraction must be in (0, 1]";
    return false;
  }
  std::string sub;
  if (!normalization.Check(&sub)) {
    *error = "MotionSaliencyOptions.normalization: " + sub;
    return false;
  }
  return true;
}

int MotionSaliencyOptions::FlowLevelFor(int width_px) const {
  if (flow_level >= 0) return flow_level;
  int level = 0;
  while (level < centre_level_min && (width_px >> level) > flow_max_width_px) ++level;
  return level;
}

namespace {

// The smallest side of the box the flow is computed over, pixels at the
// flow level: four of DIS's 8 px patches.
constexpr int kMinFlowCropSidePx = 32;

// Grows the interval [*start, *start + *length) about its centre to at
// least `min_length`, kept inside [0, limit).
void GrowToAtLeast(int min_length, int limit, int* start, int* length) {
  const int target = std::min(min_length, limit);
  if (*length >= target) return;
  *start = std::clamp(*start - (target - *length) / 2, 0, limit - target);
  *length = target;
}

// Makes `*m` a buffer of `size` and `type` that nothing else holds: the
// same memory as last frame when only this object holds it (no allocation
// in the steady state), a new one when a caller still holds the last
// frame's (a map a caller kept must not change under it).
void OwnedBuffer(cv::Mat* m, const cv::Size& size, int type) {
  if (m->u != nullptr && m->u->refcount > 1) m->release();
  m->create(size, type);
}

}  // namespace

void NormalizeItti(const cv::Mat& map, const NormalizationOptions& options, double reference_max,
                   MotionChannelBuffers* buffers, cv::Mat* out) {
  CV_Assert(map.type() == CV_32FC1);
  double map_max = 0;
  cv::minMaxLoc(map, nullptr, &map_max);
  const double m_range = options.range_max;
  const double denominator = std::max(map_max, reference_max);
  if (!(denominator > 0)) {
    out->create(map.size(), CV_32F);
    out->setTo(0.0f);
    return;
  }
  cv::Mat& scaled = buffers->scaled;
  map.convertTo(scaled, CV_32F, m_range / denominator);

  // Local maxima: one per 8-connected region above local_max_min_fraction
  // of M, valued at the region's maximum. Counting every pixel that tops its
  // 3x3 neighbours would count the noise bumps on one moving object (the
  // flow magnitude is never smooth) as competing peaks and suppress the
  // object itself; a region is one object's response (docs/saliency.md).
  const double min_peak = options.local_max_min_fraction * m_range;
  cv::compare(scaled, min_peak, buffers->above, cv::CMP_GT);
  const int count = cv::connectedComponents(buffers->above, buffers->labels, 8, CV_32S);
  std::vector<float>& peak = buffers->peaks;
  peak.assign(static_cast<size_t>(std::max(count, 1)), 0.0f);
  for (int y = 0; y < scaled.rows; ++y) {
    const float* value = scaled.ptr<float>(y);
    const int* label = buffers->labels.ptr<int>(y);
    for (int x = 0; x < scaled.cols; ++x) {
      if (label[x] > 0) peak[label[x]] = std::max(peak[label[x]], value[x]);
    }
  }
  // Average of the local maxima other than the global one (one instance of
  // the global value is left out; equal peaks elsewhere still count).
  double m_mean = 0;
  if (peak.size() > 2) {  // label 0 is the background: two regions or more
    const auto global = std::max_element(peak.begin() + 1, peak.end());
    double sum = 0;
    for (auto it = peak.begin() + 1; it != peak.end(); ++it) {
      if (it != global) sum += *it;
    }
    m_mean = sum / static_cast<double>(peak.size() - 2);
  }
  const double weight = (m_range - m_mean) * (m_range - m_mean);
  scaled.convertTo(*out, CV_32F, weight);
}

cv::Mat NormalizeItti(const cv::Mat& map, const NormalizationOptions& options, double reference_max) {
  MotionChannelBuffers buffers;
  cv::Mat out;
  NormalizeItti(map, options, reference_max, &buffers, &out);
  return out;
}

void MotionChannel(const cv::Mat& feature, const MotionSaliencyOptions& options, double channel_reference_max,
                   int feature_level, MotionChannelBuffers* buffers, cv::Mat* channel, double* sum_max) {
  CV_Assert(feature.type() == CV_32FC1);
  CV_Assert(feature_level >= 0 && feature_level <= options.centre_level_min);
  std::vector<cv::Mat>& pyramid = buffers->pyramid;
  pyramid.resize(static_cast<size_t>(options.pyramid_levels) + 1);
  pyramid[feature_level] = feature;  // the levels above it are never read
  for (int level = feature_level + 1; level <= options.pyramid_levels; ++level) {
    const cv::Mat& above = pyramid[level - 1];
    if (above.cols < 2 || above.rows < 2) {
      pyramid[level] = above;  // a tiny image: the pyramid bottoms out
    } else {
      // A level that shares the one above (after a tiny image) must not be
      // written into: it gets its own buffer again.
      if (pyramid[level].data == above.data) pyramid[level].release();
      cv::pyrDown(above, pyramid[level]);
    }
  }
  const cv::Size sum_size = pyramid[options.sum_level].size();
  cv::Mat& sum = buffers->sum;
  sum.create(sum_size, CV_32F);
  sum.setTo(0.0f);
  for (int c = options.centre_level_min; c <= options.centre_level_max; ++c) {
    for (int delta = options.delta_min; delta <= options.delta_max; ++delta) {
      const int s = c + delta;
      // Across-scale difference: the surround is interpolated to the
      // centre's resolution (Itti 1998, section 2.1).
      cv::resize(pyramid[s], buffers->surround, pyramid[c].size(), 0, 0, cv::INTER_LINEAR);
      cv::absdiff(pyramid[c], buffers->surround, buffers->difference);
      NormalizeItti(buffers->difference, options.normalization, options.reference_motion_px, buffers,
                    &buffers->normalized);
      const int interpolation = buffers->normalized.cols > sum_size.width ? cv::INTER_AREA : cv::INTER_LINEAR;
      cv::resize(buffers->normalized, buffers->at_sum, sum_size, 0, 0, interpolation);
      sum += buffers->at_sum;
    }
  }
  pyramid[feature_level].release();  // the caller's; not kept
  if (sum_max != nullptr) cv::minMaxLoc(sum, nullptr, sum_max);
  if (!options.normalize_channel) {
    sum.copyTo(*channel);
    return;
  }
  NormalizeItti(sum, options.normalization, channel_reference_max, buffers, channel);
}

cv::Mat MotionChannel(const cv::Mat& feature, const MotionSaliencyOptions& options,
                      double channel_reference_max, double* sum_max, int feature_level) {
  MotionChannelBuffers buffers;
  cv::Mat channel;
  MotionChannel(feature, options, channel_reference_max, feature_level, &buffers, &channel, sum_max);
  return channel;
}

MotionSaliency::MotionSaliency(const MotionSaliencyOptions& options) : options_(options) {
  CheckOptionsOrThrow(options_, "MotionSaliency");
  if (options_.flow_method != FlowMethod::kFarneback) {
    dis_ = cv::DISOpticalFlow::create(options_.flow_method == FlowMethod::kDisUltrafast
                                          ? cv::DISOpticalFlow::PRESET_ULTRAFAST
                                          : cv::DISOpticalFlow::PRESET_FAST);
    dis_finest_scale_ = dis_->getFinestScale();
    if (options_.dis_variational_iterations >= 0) {
      dis_->setVariationalRefinementIterations(options_.dis_variational_iterations);
    }
    if (options_.dis_gradient_descent_iterations > 0) {
      dis_->setGradientDescentIterations(options_.dis_gradient_descent_iterations);
    }
    if (options_.dis_patch_stride > 0) {
      // The stride must not exceed the patch size (OpenCV's requirement).
      dis_->setPatchStride(std::min(options_.dis_patch_stride, dis_->getPatchSize()));
    }
  }
}

void MotionSaliency::SetLevelFor(const cv::Size& size) {
  level_ = options_.FlowLevelFor(size.width);
  // DIS already estimates at a coarser scale (its finest scale, 2 in both
  // presets: a quarter of the resolution) and upsamples. On frames
  // pyrDown-ed level_ times the same estimate is level_ scales less fine,
  // so patches cover the same part of the scene.
  if (dis_) dis_->setFinestScale(std::max(0, dis_finest_scale_ - level_));
}

void MotionSaliency::Reset() {
  previous_gray_.release();
  kept_level_flow_.release();
  flow_.release();
  flow_valid_ = false;
}

const cv::Mat& MotionSaliency::flow() const {
  if (flow_valid_) return flow_;
  flow_valid_ = true;
  if (kept_level_flow_.empty()) {
    flow_.release();
    return flow_;
  }
  const double start_s = ThreadCpuSeconds();
  OwnedBuffer(&flow_, previous_size_, CV_32FC2);
  if (kept_level_flow_.size() == previous_size_) {
    kept_level_flow_.copyTo(flow_);
  } else {
    // Already in input pixels: the upsampling only spreads it.
    cv::resize(kept_level_flow_, flow_, previous_size_, 0, 0, cv::INTER_LINEAR);
  }
  last_flow_upsample_cpu_s_ = ThreadCpuSeconds() - start_s;
  return flow_;
}

double MotionSaliency::ReferenceMax(const cv::Size& image_size) {
  if (image_size == reference_size_ && reference_max_ > 0) return reference_max_;
  // The reference: a square patch moving at reference_motion_px on a still
  // background, after the same noise floor as real frames.
  cv::Mat feature = cv::Mat::zeros(image_size, CV_32F);
  const int side =
      std::max(1, static_cast<int>(std::lround(options_.reference_region_fraction * image_size.width)));
  const cv::Rect patch((image_size.width - side) / 2, (image_size.height - side) / 2,
                       std::min(side, image_size.width), std::min(side, image_size.height));
  feature(patch).setTo(std::max(0.0, options_.reference_motion_px - options_.noise_floor_px));
  const cv::Mat channel = MotionChannel(feature, options_, 0.0, &reference_sum_max_);
  // Measured after the same upsampling as real maps, so a frame with exactly
  // the reference motion scales to a maximum of 1.
  cv::Mat upsampled;
  cv::resize(channel, upsampled, image_size, 0, 0, cv::INTER_LINEAR);
  double channel_max = 0;
  cv::minMaxLoc(upsampled, nullptr, &channel_max);
  reference_size_ = image_size;
  // A degenerate option set (reference below the noise floor) still needs a
  // positive scale; the smallest float keeps every map at zero.
  reference_max_ = std::max(channel_max, 1e-12);
  reference_sum_max_ = std::max(reference_sum_max_, 1e-12);
  return reference_max_;
}

void MotionSaliency::ToGray(const cv::Mat& frame) {
  // At level 0 straight into gray_; otherwise at the input resolution into
  // gray_levels_[0], pyrDown-ed level by level, the last level into gray_.
  if (gray_levels_.size() < static_cast<size_t>(level_)) gray_levels_.resize(level_);
  cv::Mat& full = level_ == 0 ? gray_ : gray_levels_[0];
  if (frame.channels() == 3) {
    cv::cvtColor(frame, full, cv::COLOR_BGR2GRAY);
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame, full, cv::COLOR_BGRA2GRAY);
  } else {
    frame.copyTo(full);
  }
  for (int level = 1; level <= level_; ++level) {
    cv::pyrDown(gray_levels_[level - 1], level == level_ ? gray_ : gray_levels_[level]);
  }
  // Blurred at the flow level: pyrDown low-passes already, and a sigma in
  // input pixels is 2^-level pixels there, so the blur touches 4^-level of
  // the pixels it did at the input resolution.
  const double sigma = options_.preblur_sigma_px / static_cast<double>(1 << level_);
  if (sigma > 0) cv::GaussianBlur(gray_, gray_, cv::Size(0, 0), sigma);
}

void MotionSaliency::MatchBrightness() {
  const int rows = gray_.rows;
  const int cols = gray_.cols;
  if (rows == 0 || cols == 0 || previous_gray_.size() != gray_.size()) return;
  // The gain of a row is the mode of its pixels' brightness ratios to the
  // previous frame: the desk's pixels all share the ratio of a brightness
  // change, while a moving hand or block gives scattered ratios, so the
  // mode holds even where the hand covers most of a row. Log ratios in
  // bins of 0.01 over +-0.7 (a factor of two), counted over the rows of
  // the averaging window; the gain is the mean log ratio of the modal bin
  // and its neighbours.
  constexpr int kBins = 141;
  constexpr double kBinWidth = 0.01;
  constexpr int kClusterBins = 5;
  // Pixels too dark to measure (the floor beyond the table in shadow) do
  // not count.
  constexpr int kMinGray = 12;
  row_counts_.assign(static_cast<size_t>(rows) * kBins, 0);
  row_sums_.assign(static_cast<size_t>(rows) * kBins, 0.0);
  for (int r = 0; r < rows; ++r) {
    const uchar* now = gray_.ptr<uchar>(r);
    const uchar* before = previous_gray_.ptr<uchar>(r);
    int* counts = row_counts_.data() + static_cast<size_t>(r) * kBins;
    double* sums = row_sums_.data() + static_cast<size_t>(r) * kBins;
    for (int u = 0; u < cols; ++u) {
      if (now[u] < kMinGray || before[u] < kMinGray) continue;
      const double log_ratio = log_table_[before[u]] - log_table_[now[u]];
      const int bin = static_cast<int>(std::lround(log_ratio / kBinWidth)) + kBins / 2;
      if (bin < 0 || bin >= kBins) continue;
      ++counts[bin];
      sums[bin] += log_ratio;
    }
  }
  // Each row's own log gain (its pixels' modal ratio), then their average
  // over the window's rows.
  std::vector<double> row_log_gain(static_cast<size_t>(rows), 0.0);
  std::vector<int> measured(static_cast<size_t>(rows), 0);
  for (int r = 0; r < rows; ++r) {
    const int* counts = row_counts_.data() + static_cast<size_t>(r) * kBins;
    const double* sums = row_sums_.data() + static_cast<size_t>(r) * kBins;
    int best = -1, best_count = 0;
    for (int b = 1; b + 1 < kBins; ++b) {
      const int c = counts[b - 1] + counts[b] + counts[b + 1];
      if (c > best_count) {
        best_count = c;
        best = b;
      }
    }
    // Too few pixels to tell: the row does not count.
    if (best < 0 || best_count < cols / 8) continue;
    // The cluster's mean over +-kClusterBins around the mode: the pixels'
    // noise spreads the desk's ratio over several bins.
    double cluster_sum = 0;
    int cluster_count = 0;
    for (int b = std::max(0, best - kClusterBins); b <= std::min(kBins - 1, best + kClusterBins); ++b) {
      cluster_sum += sums[b];
      cluster_count += counts[b];
    }
    row_log_gain[static_cast<size_t>(r)] = cluster_sum / cluster_count;
    measured[static_cast<size_t>(r)] = 1;
  }
  const int half = std::max(0, (options_.brightness_rows_px >> level_) / 2);
  row_gain_.assign(static_cast<size_t>(rows), 1.0);
  bool any = false;
  for (int r = 0; r < rows; ++r) {
    double sum = 0;
    int n = 0;
    for (int k = std::max(0, r - half); k <= std::min(rows - 1, r + half); ++k) {
      if (!measured[static_cast<size_t>(k)]) continue;
      sum += row_log_gain[static_cast<size_t>(k)];
      ++n;
    }
    if (n == 0) continue;
    const double gain = std::exp(sum / n);
    row_gain_[static_cast<size_t>(r)] = gain;
    any = any || std::abs(gain - 1.0) > 0.005;
  }
  if (!any) return;
  for (int r = 0; r < rows; ++r) {
    const double gain = row_gain_[static_cast<size_t>(r)];
    if (std::abs(gain - 1.0) <= 0.005) continue;
    cv::Mat row = gray_.row(r);
    row.convertTo(row, -1, gain);
  }
}

void MotionSaliency::ComputeFlow(const cv::Mat& previous, const cv::Mat& current, cv::Mat* flow) {
  if (dis_) {
    dis_->calc(previous, current, *flow);
  } else {
    cv::calcOpticalFlowFarneback(previous, current, *flow, 0.5, 3, 15, 3, 5, 1.2, 0);
  }
}

SaliencyResult MotionSaliency::Process(const cv::Mat& frame) {
  const double start_s = ThreadCpuSeconds();
  last_flow_cpu_s_ = 0;
  SaliencyResult result = ProcessTimed(frame);
  last_cpu_s_ = ThreadCpuSeconds() - start_s;
  return result;
}

SaliencyResult MotionSaliency::ProcessTimed(const cv::Mat& frame) {
  SaliencyResult result;
  if (frame.empty()) {
    result.status = Status::Error("MotionSaliency::Process: the frame is empty");
    return result;
  }
  if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3 && frame.channels() != 4)) {
    result.status = Status::Error("MotionSaliency::Process: expected an 8-bit gray or BGR frame, got type " +
                                  std::to_string(frame.type()));
    return result;
  }
  OwnedBuffer(&saliency_, frame.size(), CV_32F);
  result.saliency = saliency_;
  const bool restart = previous_gray_.empty() || previous_size_ != frame.size();
  if (restart) {
    result.saliency.setTo(0.0f);
    if (!previous_gray_.empty()) {
      result.status = Status::Error(
          "MotionSaliency::Process: frame size changed from " + std::to_string(previous_size_.width) + "x" +
          std::to_string(previous_size_.height) + " to " + std::to_string(frame.cols) + "x" +
          std::to_string(frame.rows) + "; the motion estimate restarts from this frame");
    }
    kept_level_flow_.release();
    flow_.release();
    flow_valid_ = false;
    SetLevelFor(frame.size());
    ToGray(frame);
    std::swap(previous_gray_, gray_);
    previous_size_ = frame.size();
    return result;
  }
  ToGray(frame);
  if (options_.normalize_brightness) MatchBrightness();

  // The gate's sizes are in input pixels; at flow level L one pixel is 2^L.
  // The gate comes first: it needs only the frames, and the flow is only
  // computed over where it is open.
  const int level = level_;
  const bool gated = options_.change_threshold_gray > 0;
  if (gated) {
    cv::absdiff(previous_gray_, gray_, difference_);
    const int window = std::max(1, (options_.change_window_px >> level) | 1);
    if (window > 1) cv::blur(difference_, difference_, cv::Size(window, window));
    // Where nothing changed; eroding it is dilating the changed area (the
    // gate grows by dilate_px around what changed).
    cv::compare(difference_, options_.change_threshold_gray, unchanged_, cv::CMP_LE);
    const int dilate_px = options_.change_dilate_px >> level;
    if (dilate_px > 0) {
      const int side = 2 * dilate_px + 1;
      if (gate_kernel_.rows != side) gate_kernel_ = cv::Mat::ones(side, side, CV_8U);
      cv::erode(unchanged_, unchanged_, gate_kernel_);
    }
  }

  const double flow_start_s = ThreadCpuSeconds();
  // The flow counts only inside the gate, so it is computed over the gate's
  // bounding box grown by flow_crop_margin_px (DIS needs context around the
  // moving part), and not at all when nothing changed. -1: the whole frame.
  const cv::Rect whole(0, 0, gray_.cols, gray_.rows);
  cv::Rect box = whole;
  if (gated && options_.flow_crop_margin_px >= 0) {
    cv::bitwise_not(unchanged_, changed_);
    box = cv::boundingRect(changed_);
    if (!box.empty()) {
      const int margin = (options_.flow_crop_margin_px + (1 << level) - 1) >> level;
      box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) & whole;
      // DIS needs a few patches to work with; a small box is grown to them.
      GrowToAtLeast(kMinFlowCropSidePx, whole.width, &box.x, &box.width);
      GrowToAtLeast(kMinFlowCropSidePx, whole.height, &box.y, &box.height);
    }
  }
  level_flow_.create(gray_.size(), CV_32FC2);
  if (box.empty()) {
    level_flow_.setTo(cv::Scalar(0.0f, 0.0f));
  } else if (box == whole) {
    // Released first: DIS takes a flow of the right size on input as its
    // initial estimate, and last frame's (gated) flow would change the result.
    level_flow_.release();
    ComputeFlow(previous_gray_, gray_, &level_flow_);
  } else {
    level_flow_.setTo(cv::Scalar(0.0f, 0.0f));
    // DIS takes continuous images only: the box is copied out.
    previous_gray_(box).copyTo(box_previous_);
    gray_(box).copyTo(box_current_);
    box_flow_.release();  // no initial estimate, as above
    ComputeFlow(box_previous_, box_current_, &box_flow_);
    box_flow_.copyTo(level_flow_(box));
  }
  last_flow_cpu_s_ = ThreadCpuSeconds() - flow_start_s;
  std::swap(previous_gray_, gray_);

  // Feature map: flow magnitude minus the noise floor (px/frame), so noise
  // alone contributes nothing (soft threshold keeps the map continuous).
  cv::split(level_flow_, components_);
  cv::magnitude(components_[0], components_[1], magnitude_);
  const double to_input_px = static_cast<double>(1 << level);
  // In px/frame at the input resolution, less the noise floor, at least 0.
  magnitude_.convertTo(magnitude_, CV_32F, to_input_px, -options_.noise_floor_px);
  cv::max(magnitude_, 0.0, magnitude_);
  if (gated) magnitude_.setTo(0.0f, unchanged_);
  flow_valid_ = false;
  last_flow_upsample_cpu_s_ = 0;
  if (options_.keep_flow) {
    // Callers read the flow in input pixels; flow() brings it to the input
    // resolution when one asks.
    OwnedBuffer(&kept_level_flow_, level_flow_.size(), CV_32FC2);
    level_flow_.convertTo(kept_level_flow_, CV_32FC2, to_input_px);
    if (gated) kept_level_flow_.setTo(cv::Scalar(0.0f, 0.0f), unchanged_);
  } else {
    kept_level_flow_.release();
  }

  const double reference_max = ReferenceMax(frame.size());
  MotionChannel(magnitude_, options_, reference_sum_max_, level, &channel_buffers_, &channel_);
  cv::resize(channel_, result.saliency, frame.size(), 0, 0, cv::INTER_LINEAR);
  double channel_max = 0;
  cv::minMaxLoc(result.saliency, nullptr, &channel_max);
  result.relative_max = channel_max / reference_max;
  result.has_motion_estimate = true;

  // Absolute scale: divide by max(map max, reference max), so a frame with
  // less motion than the reference is not stretched to 1. The channel is
  // non-negative (N(.) of non-negative maps) and the scale makes its
  // maximum at most 1, so this is already in [0, 1]; the clamp only takes
  // rounding off.
  result.saliency.convertTo(result.saliency, CV_32F, 1.0 / std::max(channel_max, reference_max));
  cv::min(result.saliency, 1.0, result.saliency);
  cv::max(result.saliency, 0.0, result.saliency);
  return result;
}

}  // namespace heed
