#pragma once

#include <array>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/status.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/relevance/shake_detector.h"
#include "engine/relevance/trv_integrator.h"

namespace heed {

// How the two cameras' mean saliency over a block's region is combined into
// the I_m / S term of eq. (1).
enum class CameraCombination {
  // Mean over the cameras whose region is valid. Motion that really moves
  // the block is salient in both views, while the arm passing between one
  // camera and a block spills onto it in that view only (parallax), so the
  // mean halves that spill.
  kMean,
  // Maximum over the valid cameras: more sensitive when one view of the
  // block is hidden.
  kMax,
};

// Options of the Task Relevance Value (paper, section III-A, eq. (1)) and
// of registration by shaking (section III-C).
struct RelevanceOptions {
  // alpha of eq. (1): gain of the mean saliency over the block per frame.
  // Default 10 (paper, eq. (1)).
  double alpha = 10.0;
  // gamma of eq. (1): decay per frame (per Update call). Default 0.02
  // (paper, eq. (1)).
  double gamma = 0.02;
  // A block is relevant while its TRV is above this (or it is registered).
  // The paper gives no value ("comes from the noise"). Default 10 (one
  // frame's worth of full saliency, alpha): the untouched blocks of the two
  // examples peaked at 4.0 and 0 (2.5x margin), and grasped blocks cross it
  // within 9 frames of starting to move. Re-measure with peak_trv() on more
  // scenarios (docs/saliency.md).
  double threshold = 10.0;
  // How the cameras are combined. Default kMean (see CameraCombination).
  CameraCombination camera_combination = CameraCombination::kMean;
  // A camera's region counts only when at least this many of its pixels
  // fall inside the image. Default 16 px.
  double min_region_area_px = 16.0;
  // ... and at least this fraction of the hull's area is inside the image
  // (a block mostly out of view is judged by the other camera). Default 0.5.
  double min_inside_fraction = 0.5;
  // Attribution: when true, a block that perception sees this frame (not
  // stale) and that has not moved more than still_displacement_m over the
  // last still_window_s gains nothing from the saliency over its region:
  // that motion belongs to the arm or a carried block passing over or next
  // to it in the image, not to the block (section III-A: the TRV rises "when
  // the demonstrator starts manipulating the object"). A block held in the
  // hand is hidden (stale) or moving, so it still gains. Measured on the
  // task1 example: untouched blocks' peak TRV 208 without, 18 with it
  // (docs/saliency.md). Default true.
  bool attribute_to_moving_blocks = true;
  // Displacement of the tracked position over still_window_s under which a
  // seen block counts as standing still, metres. Default 0.01 m (above the
  // tracker's noise).
  double still_displacement_m = 0.01;
  // The same for a position seen by one camera only, whose depth comes from
  // the tag's apparent size and jumps by a few centimetres, metres. Larger
  // hides a slow lift seen by one camera (task2 example: 6 cm in 1 s);
  // smaller lets depth jumps count as motion. Default 0.025 m.
  double still_displacement_one_camera_m = 0.025;
  // Time span of that displacement, seconds. Default 0.3 s.
  double still_window_s = 0.3;
  // Heed's form of eq. (1)'s increase (TrvIntegrator, docs/recognition.md
  // "TRV form"): the I_m / S of a run of attributable motion is credited
  // only once the run has lasted this long, then at once; a shorter run
  // (a bump's 0.2-0.5 s slide plus still_window_s until it is seen still
  // again) adds nothing. 0 credits every frame, as eq. (1) reads literally
  // (`heed eval --ablate trv-persist` sets 0 and confirm_by_displacement
  // false). Measured from pixels on the distraction set with the impulse
  // rule off: a bumped untouched block's TRV crossed the threshold with
  // 0 and stayed under it with 1.0 (docs/evaluation.md, "Distractions")
  // (s, default 1.0).
  double persist_s = 1.0;
  // A run's frames without stimulus shorter than this do not end it (a
  // frame where the block's region is not measurable, a brief pause of the
  // hand) (s, default 0.3).
  double run_gap_s = 0.3;
  // ... and only once the block has been seen displaced (beyond
  // still_displacement_m, or still_displacement_one_camera_m with one
  // camera) from where it last stood still: a forearm passing over a block
  // hides it (and its region takes the arm's saliency) without moving it
  // (default true, measured with persist_s).
  bool confirm_by_displacement = true;
  // ... and only by a displacement that the back of a hand brushing past
  // cannot give (issue 14): the block lifted at least deliberate_lift_m
  // above where it stood (deliberate_lift_one_camera_m when either sighting
  // is one camera's, whose depth is unsure by a few centimetres), or moved
  // farther than knock_reach_m along the table (knock_reach_one_camera_m).
  // A knock slides a block a few centimetres without lifting it; a grasp
  // lifts it, or slides it farther. Without this a bumped untouched block
  // became relevant (TRV 31 for a 4 cm knock between two steps)
  // and could close a place's decision before its reference was (default
  // true, with confirm_by_displacement).
  bool confirm_deliberate = true;
  double deliberate_lift_m = 0.02;
  double deliberate_lift_one_camera_m = 0.04;
  double knock_reach_m = 0.08;
  double knock_reach_one_camera_m = 0.10;
  // Where a block last stood still, which its displacement is measured
  // from, moves only once it has stood still (seen, no stimulus) this long.
  // A hesitant teacher stops a slide or a carry mid-way for up to 0.8 s
  // (the format's hesitation; the tracker needs still_window_s of it to
  // see the block still), and measured from the stop each part of a 10-13
  // cm slide is shorter than a knock's reach, so the slide was never
  // credited. A knock leaves the block still for far longer than this
  // before anything moves it again (s, default 1.0).
  double anchor_settle_s = 1.0;
  // Ablation: when false, every block is relevant (TRVs are still
  // computed and reported). Default true.
  bool use_trv = true;
  // Ablation: when false, no block is ever registered (shake episodes are
  // still reported in RelevanceFrame::shaking, since a shake is not an
  // action either way). Default true.
  bool use_registration = true;
  // The shake gesture (section III-C) in the tracked 3-D positions, metres.
  ShakeOptions shake;
  // The same gesture in each camera's image, read from the optical flow
  // inside the block's hull (integrated to a displacement), for when the
  // hand hides the block's tags for the whole shake (measured on the task2
  // example: block 4 is stale throughout). The fields are read in pixels
  // instead of metres: min_swing_m is 8 px, still_radius_m 2 px by default.
  // Only used by the Update overload that takes the flow.
  ShakeOptions image_shake = DefaultImageShake();
  static ShakeOptions DefaultImageShake() {
    ShakeOptions options;
    options.min_swing_m = 8.0;     // px
    options.still_radius_m = 2.0;  // px
    return options;
  }

  bool Check(std::string* error) const;
};

// Mean saliency of a block's image region in one camera: the convex hull
// rasterised (cv::fillConvexPoly), clipped to the image. `valid` is false
// when the hull is empty, the map is empty or the region is too small or
// mostly outside the image.
struct RegionSaliency {
  bool valid = false;
  double sum = 0;      // I_m, sum of the saliency over the region
  double area_px = 0;  // S, region pixels inside the image
};
RegionSaliency MeasureRegion(const cv::Mat& saliency, const std::vector<cv::Point2f>& hull,
                             const RelevanceOptions& options);

// The relevant blocks, sorted: TRV over options.threshold (every block in
// `trv` with use_trv off), or registered.
std::vector<int> RelevantBlocks(const std::map<int, double>& trv, const std::vector<int>& registered,
                                const RelevanceOptions& options);

// Task Relevance Value per block (eq. (1)) and registration by shaking.
// Deterministic: the same WorldStates and maps give the same output.
class RelevanceTracker {
 public:
  explicit RelevanceTracker(const RelevanceOptions& options = {});

  // One time step of eq. (1): TRV_t = TRV_{t-1} + alpha * I_m / S - gamma,
  // floored at 0, for every block; then shake detection on the tracked
  // positions. `saliency` holds one CV_32F map in [0, 1] per camera at image
  // size; an empty map means no saliency from that camera this frame.
  RelevanceFrame Update(const WorldState& world, const std::array<cv::Mat, 2>& saliency);
  // Same, with each camera's optical flow (CV_32FC2, px/frame, image size,
  // e.g. MotionSaliency::flow(); empty when not available) aiding the shake
  // detection.
  RelevanceFrame Update(const WorldState& world, const std::array<cv::Mat, 2>& saliency,
                        const std::array<cv::Mat, 2>& flow);

  // The registrations in force, in the order they happened.
  const std::vector<RegistrationEvent>& registrations() const { return registrations_; }

  // Undoes a registration (the teacher's correction). The block's TRV
  // decides its relevance again from the next frame. Error when the block is
  // not registered.
  Status Unregister(int block);

  // Measurement hook for the threshold: the highest TRV each block reached.
  const std::map<int, double>& peak_trv() const { return peak_trv_; }
  // Per block, the combined I_m / S of the last Update (for overlays, logs).
  const std::map<int, double>& last_mean_saliency() const { return last_mean_saliency_; }

  const RelevanceOptions& options() const { return options_; }

 private:
  bool IsRegistered(int block) const;

  RelevanceOptions options_;
  TrvIntegrator integrator_;
  std::map<int, double> peak_trv_;
  std::map<int, double> last_mean_saliency_;
  // Per block: the 3-D detector, one image detector per camera, the
  // integrated flow displacement per camera, and whether this block-level
  // episode (any detector in episode) already registered.
  struct BlockShake {
    ShakeDetector world;
    std::array<ShakeDetector, 2> image;
    std::array<Eigen::Vector3d, 2> image_displacement_px{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    bool recognised_in_episode = false;
    // The last position fed to `world`, for the one-camera rule below.
    std::optional<Eigen::Vector3d> last_world_sample{};
  };
  std::map<int, BlockShake> shake_;
  // The position the 3-D shake channel is fed for `block`.
  static Eigen::Vector3d ShakeSample(const TrackedBlock& block, const BlockShake& shake);
  // Recent observed positions per block, for the attribution rule.
  struct Observed {
    double t_s;
    Eigen::Vector3d position_in_world;
    int seen_by;
  };
  std::map<int, std::deque<Observed>> observed_;
  // Whether `block` was seen standing still this frame (updates history).
  bool SeenStill(const TrackedBlock& block, double t_s);
  std::vector<RegistrationEvent> registrations_;
};

}  // namespace heed
