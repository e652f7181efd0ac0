#include "engine/perception/perception.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <thread>

#include "engine/core/cpu_clock.h"
#include "engine/core/options_check.h"

namespace heed {

bool PerceptionOptions::Check(std::string* error) const {
  std::string inner;
  if (!detector.Check(&inner)) return *error = "detector." + inner, false;
  if (!registration.Check(&inner)) return *error = "registration." + inner, false;
  if (!block.Check(&inner)) return *error = "block." + inner, false;
  if (!fusion.Check(&inner)) return *error = "fusion." + inner, false;
  if (!tracker.Check(&inner)) return *error = "tracker." + inner, false;
  if (!(max_ray_gap_m > 0)) return *error = "max_ray_gap_m must be positive", false;
  if (full_frame_every < 1) return *error = "full_frame_every must be >= 1", false;
  if (!(window_margin_fraction >= 0)) return *error = "window_margin_fraction must be >= 0", false;
  if (window_margin_px < 0) return *error = "window_margin_px must be >= 0", false;
  if (lost_recheck_frames < 1) return *error = "lost_recheck_frames must be >= 1", false;
  return true;
}

namespace {

const DeskLayout& ValidatedOrThrow(const DeskLayout& layout) {
  if (Status s = layout.Validate(); !s.ok()) {
    throw std::invalid_argument("Perception: " + s.message());
  }
  return layout;
}

}  // namespace

Perception::Perception(const DeskLayout& layout, PerceptionOptions options)
    : layout_(ValidatedOrThrow(layout)),
      options_((CheckOptionsOrThrow(options, "PerceptionOptions"), options)),
      estimator_(layout_, options_.block),
      tracker_(layout_, options_.tracker) {
  for (int c = 0; c < 2; ++c) {
    detectors_[c] = std::make_unique<TagDetector>(options_.detector);
    registrations_.emplace_back(layout_.markers, layout_.intrinsics[c], options_.registration);
  }
  for (const BlockLayout& block : layout_.blocks) {
    for (const BlockTag& tag : block.tags) block_tag_ids_.insert(tag.tag);
  }
  if (options_.parallel_cameras) right_worker_ = std::make_unique<WorkerThread>();
}

Perception::~Perception() = default;

std::optional<Rigid3d> Perception::camera_from_world(int camera) const {
  if (!registrations_[camera].valid()) return std::nullopt;
  return registrations_[camera].camera_from_world();
}

std::vector<TagDetection> Perception::DetectTags(int c, const cv::Mat& image) {
  // Runs on camera c's thread: touches only camera c's state (the tracker
  // and the layout are read, not written, until both cameras are done).
  std::vector<cv::Rect> windows;
  bool full = !options_.windowed_detection || !registrations_[c].valid() ||
              frames_since_full_[c] + 1 >= options_.full_frame_every ||
              (lost_in_window_[c] && frames_since_full_[c] + 1 >= options_.lost_recheck_frames);
  if (!full) {
    for (const TrackedBlock& b : tracker_.blocks()) {
      const cv::Rect& r = b.image_rect[c];
      if (!b.ever_seen || r.area() <= 0) continue;
      const int margin = options_.window_margin_px +
                         static_cast<int>(options_.window_margin_fraction * std::max(r.width, r.height));
      windows.emplace_back(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin);
    }
    full = windows.empty();
  }
  std::vector<TagDetection> found;
  if (full) {
    frames_since_full_[c] = 0;
    lost_in_window_[c] = false;
    found = detectors_[c]->Detect(image);
  } else {
    ++frames_since_full_[c];
    found = detectors_[c]->DetectInRegions(image, windows);
    // A block tag this camera saw last frame and not now may have left its
    // window (or be covered): a whole-frame pass soon.
    for (int id : last_block_tags_[c]) {
      const bool still = std::any_of(found.begin(), found.end(), [id](const TagDetection& d) { return d.id == id; });
      if (!still) lost_in_window_[c] = true;
    }
  }
  last_block_tags_[c].clear();
  for (const TagDetection& d : found) {
    if (block_tag_ids_.count(d.id)) last_block_tags_[c].push_back(d.id);
  }
  return found;
}

WorldState Perception::Process(const StereoFrame& frame) {
  PerceptionDiagnostics diag;
  // One detector per camera, each on its own thread.
  if (options_.parallel_cameras) {
    right_worker_->Post([&] {
      const double start_s = ThreadCpuSeconds();
      diag.detections[1] = DetectTags(1, frame.image[1]);
      diag.detection_cpu_s[1] = ThreadCpuSeconds() - start_s;
    });
    std::exception_ptr failure;
    try {
      const double start_s = ThreadCpuSeconds();
      diag.detections[0] = DetectTags(0, frame.image[0]);
      diag.detection_cpu_s[0] = ThreadCpuSeconds() - start_s;
    } catch (...) {
      failure = std::current_exception();
    }
    right_worker_->Wait();  // rethrows the right camera's failure
    if (failure) std::rethrow_exception(failure);
  } else {
    for (int c = 0; c < 2; ++c) {
      const double start_s = ThreadCpuSeconds();
      diag.detections[c] = DetectTags(c, frame.image[c]);
      diag.detection_cpu_s[c] = ThreadCpuSeconds() - start_s;
    }
  }
  const double pose_start_s = ThreadCpuSeconds();

  std::array<std::optional<Rigid3d>, 2> poses;
  for (int c = 0; c < 2; ++c) diag.full_frame[c] = frames_since_full_[c] == 0;
  for (int c = 0; c < 2; ++c) {
    // Windows hold no table markers: the held pose stays (the cameras are
    // static) until the next whole-frame pass re-checks it.
    if (diag.full_frame[c]) diag.registration[c] = registrations_[c].Update(diag.detections[c]);
    poses[c] = camera_from_world(c);
    if (poses[c]) diag.observations[c] = estimator_.Estimate(c, *poses[c], diag.detections[c]);
  }

  std::vector<BlockMeasurement> measurements;
  for (const BlockLayout& block : layout_.blocks) {
    std::array<const BlockObservation*, 2> obs{nullptr, nullptr};
    for (int c = 0; c < 2; ++c) {
      for (const auto& o : diag.observations[c]) {
        if (o.block_id == block.id) obs[c] = &o;
      }
    }
    if (!obs[0] && !obs[1]) continue;
    BlockMeasurement m;
    m.id = block.id;
    if (obs[0] && obs[1]) {
      // Paper, section II-B: the point closest to the two cameras' lines.
      const RayFusionResult fused =
          ClosestPointOfTwoRays(obs[0]->ray_in_world, obs[1]->ray_in_world, options_.fusion);
      if (fused.status.ok() && 2 * fused.rms_distance_m <= options_.max_ray_gap_m) {
        m.position_in_world = fused.point;
        m.seen_by = 2;
        measurements.push_back(m);
        continue;
      }
      diag.fusion_disagreements.push_back(block.id);
      // Keep the camera whose estimate agrees with the track; with no track
      // yet, the one with more tags, then the lower reprojection error.
      int keep = 0;
      if (const auto last = tracker_.LastPosition(block.id)) {
        keep = (obs[1]->center_in_world - *last).norm() < (obs[0]->center_in_world - *last).norm();
      } else if (obs[1]->tags_used != obs[0]->tags_used) {
        keep = obs[1]->tags_used > obs[0]->tags_used;
      } else {
        keep = obs[1]->reprojection_rms_px < obs[0]->reprojection_rms_px;
      }
      obs[1 - keep] = nullptr;
    }
    const BlockObservation* single = obs[0] ? obs[0] : obs[1];
    m.position_in_world = single->center_in_world;
    m.ray_in_world = single->ray_in_world;
    m.seen_by = 1;
    measurements.push_back(m);
  }
  const double tracking_start_s = ThreadCpuSeconds();
  diag.pose_fusion_cpu_s = tracking_start_s - pose_start_s;
  tracker_.Update(frame.t_s[0], measurements);
  diag.measurements = std::move(measurements);
  tracker_.UpdateRegions(layout_.intrinsics, poses);
  diag.tracking_cpu_s = ThreadCpuSeconds() - tracking_start_s;

  WorldState state;
  state.frame = frame.index;
  state.t_s = frame.t_s[0];
  for (int c = 0; c < 2; ++c) state.camera_pose_valid[c] = poses[c].has_value();
  state.blocks = tracker_.blocks();
  diagnostics_ = std::move(diag);
  return state;
}

}  // namespace heed
