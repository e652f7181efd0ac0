#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/core/status.h"

namespace heed {

// Dense optical flow algorithm behind the motion channel.
enum class FlowMethod {
  kDisUltrafast,  // cv::DISOpticalFlow, PRESET_ULTRAFAST
  kDisFast,       // cv::DISOpticalFlow, PRESET_FAST
  kFarneback,     // cv::calcOpticalFlowFarneback, OpenCV's usual settings
};

// Parameters of Itti's map normalisation operator N(.) (Itti, Koch & Niebur
// 1998, section 2.1, cited by the paper's section III-A as [7]).
struct NormalizationOptions {
  // M, the fixed range [0, M] a map is brought to before weighting.
  // Unitless. Default 1.
  double range_max = 1.0;
  // Regions of the map above this fraction of M are the peaks whose maxima
  // enter the average m; below it, a residue does not count as a competing
  // peak. Unitless, default 0.1.
  double local_max_min_fraction = 0.1;
  bool Check(std::string* error) const;
};

// Options of the motion saliency map (paper, section III-A: the motion
// channel of Itti, Koch & Niebur 1998 built on optical flow).
struct MotionSaliencyOptions {
  // Optical flow algorithm; see docs/saliency.md for the measurements behind
  // the default. Default kDisFast.
  FlowMethod flow_method = FlowMethod::kDisFast;
  // Flow magnitude that sensor noise alone produces, in pixels per frame at
  // the input resolution; it is subtracted (soft threshold) so a still scene
  // contributes nothing. Default 0.4 px/frame (measured, docs/saliency.md).
  double noise_floor_px = 0.4;
  // Standard deviation of the Gaussian blur applied to the gray frames
  // before the flow, in pixels at the input resolution; 0 disables it. It
  // takes the edge off sensor noise in textureless areas. It is applied at
  // the flow level, after the pyrDown (which low-passes already), with the
  // sigma divided by 2^level. Default 1.0 px.
  double preblur_sigma_px = 1.0;
  // Change gate. DIS flow on textureless, noisy areas (a plain desk) runs
  // away to tens of px/frame (measured, docs/saliency.md), so the flow counts
  // only where the blurred frames changed: the mean absolute frame difference
  // over a change_window_px square must exceed change_threshold_gray (gray
  // levels; 0 disables the gate). Default 3 (sensor noise of sigma 2 gives
  // under 1 after the window average).
  double change_threshold_gray = 3.0;
  // Side of the averaging window of the change gate, pixels, odd. Default 7.
  int change_window_px = 7;
  // The gate is dilated by this radius, pixels, so the flow inside a moving
  // uniform object (whose interior does not change) next to its changing
  // edges still counts. Default 8.
  int change_dilate_px = 8;
  // Centre levels c of the dyadic pyramid (Itti 1998: c in {2, 3, 4}).
  int centre_level_min = 2;
  int centre_level_max = 4;
  // Centre-surround offsets delta, s = c + delta (Itti 1998: {3, 4}).
  int delta_min = 3;
  int delta_max = 4;
  // Deepest pyramid level built (Itti 1998: 8). Must be >= centre_level_max
  // + delta_max.
  int pyramid_levels = 8;
  // Level at which the centre-surround maps are summed (Itti 1998: 4).
  int sum_level = 4;
  // N(.) parameters for each centre-surround map and for the channel.
  NormalizationOptions normalization;
  // Apply N(.) once more to the summed channel, as Itti does per channel.
  // Default true.
  bool normalize_channel = true;
  // Reference motion used for the absolute scale: a square patch of
  // `reference_region_fraction` of the image width moving at
  // `reference_motion_px` per frame maps to saliency 1. Slower motion gives
  // proportionally less; the per-frame scale is max(map max, reference map
  // max). Default 2 px/frame (a block at 0.25 m/s, about 1 m away, seen with
  // fx = 480 px at 30 fps moves 4 px/frame; half of that already counts).
  double reference_motion_px = 2.0;
  // Side of the reference patch as a fraction of the image width. Default
  // 0.1 (64 px at 640 px width, about the hand and a block together).
  double reference_region_fraction = 0.1;
  // Pyramid level at which the flow and the change gate are computed: the
  // motion channel reads nothing finer than centre_level_min, so the flow
  // can be computed on the gray frames pyrDown-ed this many times (each
  // level a quarter of the pixels) and enter the pyramid there. The noise
  // floor and the change gate's sizes stay in input pixels (converted); the
  // flow kept for callers is brought back to the input resolution. 0 =
  // input resolution; at most centre_level_min. Default -1: chosen from the
  // frame width (FlowLevelFor), so that the flow costs the same at 640x480
  // and 1280x720 (docs/saliency.md, docs/performance.md).
  int flow_level = -1;
  // With flow_level -1: the flow is computed at the finest level whose
  // width is at most this, pixels (capped at centre_level_min). Default 160:
  // level 0 up to 160 px wide, 1 at 320x240, 2 (= centre_level_min) at
  // 640x480 and 1280x720.
  int flow_max_width_px = 160;
  // The flow level used for frames `width_px` wide (flow_level, or the
  // automatic choice above). Options are assumed checked.
  int FlowLevelFor(int width_px) const;
  // DIS settings at the flow level (FlowMethod kDis*), -1 = the preset's.
  // DIS's finest scale is always the preset's lowered by the flow level, so
  // its patches cover the same part of the scene at every level. The
  // defaults were chosen for the cost per frame against the saliency maps
  // and TRV of the shared examples (docs/saliency.md):
  // Variational refinement iterations per scale (FAST: 5). Default 0: the
  // refinement cost more than the rest of the flow and the map, read at 4 px
  // per level-2 pixel and smoothed by the pyramid, does not need it.
  int dis_variational_iterations = 0;
  // Gradient descent iterations of each patch (FAST: 16). Default -1.
  int dis_gradient_descent_iterations = -1;
  // Patch stride at the finest scale, pixels of that scale (FAST: 4).
  // Default -1.
  int dis_patch_stride = -1;
  // The flow is computed only over the bounding box of the change gate
  // (the flow outside it is zeroed anyway), grown by this margin in input
  // pixels for DIS's context, and skipped when the gate is closed
  // everywhere (a still scene). -1: always over the whole frame. Default 64
  // (two DIS patches at the flow level 2).
  int flow_crop_margin_px = 64;
  // The motion channel reads motion, not brightness change: a webcam's auto
  // exposure steps the whole frame's brightness when an arm enters the
  // view, mains flicker under a rolling shutter puts bright and dark bands
  // across it, a lamp switched on brightens it. With this on, each frame's
  // rows are brought to the previous frame's brightness before the change
  // gate and the flow: the gain of each row is the ratio of the two
  // frames' pixels over brightness_rows_px rows, taken as the mode of the
  // pixels' ratios (the desk's pixels share it; a moving hand's scatter). Default true (docs/saliency.md).
  bool normalize_brightness = true;
  // Rows (input pixels) over which the per-row gains are averaged. A
  // 100 Hz flicker read out over 30 ms has a period of 160 rows at 480
  // rows, so the average must stay well below that. Default 24, >= 1.
  int brightness_rows_px = 24;
  // Keep the last flow field so callers (overlays, shake aid) can read it
  // (flow(), made at the input resolution only when a caller asks).
  // Default true.
  bool keep_flow = true;

  bool Check(std::string* error) const;
};

// One frame's motion saliency.
struct SaliencyResult {
  Status status;
  // CV_32F, image size, values in [0, 1]; all zeros on the first frame of a
  // stream (there is no motion to measure yet).
  cv::Mat saliency;
  // Map maximum before the final scaling, in units of the reference map's
  // maximum: below 1 the frame was scaled by the reference, not by itself.
  double relative_max = 0;
  bool has_motion_estimate = false;  // false on the first frame
};

// N(.) of Itti, Koch & Niebur 1998: brings `map` (CV_32F, non-negative) to
// [0, M], finds the average m of its local maxima other than the global one
// and multiplies by (M - m)^2. One strong peak is promoted; many comparable
// peaks are suppressed. A local maximum is the top of one 8-connected region
// above local_max_min_fraction * M (so the noise bumps on one object count
// once).
// `reference_max` is an absolute reference in the map's unit: a map whose
// maximum is below it is scaled as if its maximum were reference_max, so a
// weak map stays weak instead of being stretched to M (a still scene must
// not have its noise amplified). 0 gives Itti's operator exactly.
cv::Mat NormalizeItti(const cv::Mat& map, const NormalizationOptions& options, double reference_max = 0.0);

// The motion channel from a non-negative feature map (flow magnitude after
// the noise floor, CV_32F, at the input resolution): Gaussian pyramid,
// centre-surround differences |C(c) - S(s)|, N(.) of each, sum at
// `sum_level`, N(.) of the sum. Returns the map at `sum_level` resolution,
// unscaled. Each centre-surround map is normalised with reference
// options.reference_motion_px, the channel with `channel_reference_max`
// (0: Itti's operator). `sum_max`, when given, receives the maximum of the sum
// before the channel's N(.). Options are assumed checked.
// `feature_level` is the pyramid level `feature` is at (0 = input
// resolution; MotionSaliencyOptions::flow_level).
cv::Mat MotionChannel(const cv::Mat& feature, const MotionSaliencyOptions& options,
                      double channel_reference_max, double* sum_max = nullptr, int feature_level = 0);

// Working buffers of the motion channel, kept between frames so that the
// per-frame path allocates nothing once the image size is stable (issue 11:
// no per-frame allocations in the hot loop).
struct MotionChannelBuffers {
  std::vector<cv::Mat> pyramid;
  cv::Mat surround, difference, normalized, at_sum, sum;
  // NormalizeItti's scratch: the scaled map, its mask above the peak
  // threshold, the region labels and the regions' maxima.
  cv::Mat scaled, above, labels;
  std::vector<float> peaks;
};

// NormalizeItti into `out` (may be `map`), with `buffers`' scratch.
void NormalizeItti(const cv::Mat& map, const NormalizationOptions& options, double reference_max,
                   MotionChannelBuffers* buffers, cv::Mat* out);

// MotionChannel into `channel`, with `buffers` reused from call to call.
void MotionChannel(const cv::Mat& feature, const MotionSaliencyOptions& options, double channel_reference_max,
                   int feature_level, MotionChannelBuffers* buffers, cv::Mat* channel,
                   double* sum_max = nullptr);

// Motion saliency for one camera stream. Keeps the previous frame; one
// instance per camera, each used from a single thread.
class MotionSaliency {
 public:
  explicit MotionSaliency(const MotionSaliencyOptions& options = {});

  // Takes the next frame (8-bit BGR or gray) and returns the saliency of the
  // motion between the previous frame and this one.
  SaliencyResult Process(const cv::Mat& frame);

  // Forgets the previous frame; the next Process starts a new stream.
  void Reset();

  // The flow of the last processed pair (CV_32FC2, pixels per frame, input
  // resolution), zero outside the change gate (where DIS output is not
  // motion); empty before the second frame or when keep_flow is off. Made
  // from level_flow() on the first call after each Process (bilinear
  // upsampling), so a frame nobody reads the flow of does not pay for it;
  // its CPU time is last_flow_upsample_cpu_s(). Not thread-safe against a
  // concurrent Process (one thread per instance, as for Process).
  const cv::Mat& flow() const;
  // The same flow at the flow level (flow_level(): 2^level input pixels a
  // pixel), already in input pixels per frame; empty as flow() is.
  const cv::Mat& level_flow() const { return kept_level_flow_; }
  int flow_level() const { return level_; }
  // CPU seconds the last flow() upsampling took (0 when it was not asked
  // for since the last Process).
  double last_flow_upsample_cpu_s() const { return last_flow_upsample_cpu_s_; }
  const MotionSaliencyOptions& options() const { return options_; }
  // CPU seconds the last Process spent in the optical flow, and in all of
  // it (flow included), on the calling thread: `heed bench`'s stage times.
  double last_flow_cpu_s() const { return last_flow_cpu_s_; }
  double last_cpu_s() const { return last_cpu_s_; }

  // The maximum of the unscaled channel for the reference motion at this
  // image size (the absolute scale of the map; see the options).
  double ReferenceMax(const cv::Size& image_size);

 private:
  SaliencyResult ProcessTimed(const cv::Mat& frame);
  // Gray, pre-blurred, pyrDown-ed to level_ into gray_.
  void ToGray(const cv::Mat& frame);
  // Scales gray_'s rows to previous_gray_'s brightness (normalize_brightness).
  void MatchBrightness();
  std::vector<double> row_gain_;
  std::vector<int> row_counts_;
  std::vector<double> row_sums_;
  std::array<double, 256> log_table_ = [] {
    std::array<double, 256> t{};
    for (int i = 1; i < 256; ++i) t[static_cast<size_t>(i)] = std::log(static_cast<double>(i));
    return t;
  }();
  void ComputeFlow(const cv::Mat& previous, const cv::Mat& current, cv::Mat* flow);
  // Sets level_ for frames of `size` and DIS's finest scale to match.
  void SetLevelFor(const cv::Size& size);

  MotionSaliencyOptions options_;
  cv::Ptr<cv::DISOpticalFlow> dis_;
  int dis_finest_scale_ = 0;      // the preset's, at the input resolution
  int level_ = 0;                 // the flow level of the current stream
  cv::Mat gray_, previous_gray_;  // at level_
  // Scratch: [0] the gray frame at the input resolution, [l] level l.
  std::vector<cv::Mat> gray_levels_;
  cv::Size previous_size_;  // of the input frame
  // Per-frame scratch at level_: the flow, the change gate, the feature map.
  // box_*: the gate's box copied out for the flow.
  cv::Mat box_previous_, box_current_;
  cv::Mat level_flow_, box_flow_, difference_, unchanged_, changed_, gate_kernel_, magnitude_;
  cv::Mat components_[2];
  cv::Mat channel_;
  MotionChannelBuffers channel_buffers_;
  // The gated flow in input px/frame at level_, and the input-resolution
  // flow made from it on demand (flow_valid_: made for this frame).
  cv::Mat kept_level_flow_;
  mutable cv::Mat flow_;
  mutable bool flow_valid_ = false;
  mutable double last_flow_upsample_cpu_s_ = 0;
  cv::Mat saliency_;  // the returned map, reused when no caller holds it
  cv::Size reference_size_;
  double reference_sum_max_ = 0;  // sum before the channel N(.), reference motion
  double reference_max_ = 0;      // final channel maximum, reference motion
  double last_flow_cpu_s_ = 0;
  double last_cpu_s_ = 0;
};

}  // namespace heed
