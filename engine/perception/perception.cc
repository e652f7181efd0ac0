#include "engine/perception/perception.h"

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
}

Perception::~Perception() = default;

std::optional<Rigid3d> Perception::camera_from_world(int camera) const {
  if (!registrations_[camera].valid()) return std::nullopt;
  return registrations_[camera].camera_from_world();
}

WorldState Perception::Process(const StereoFrame& frame) {
  PerceptionDiagnostics diag;
  // One detector per camera, each on its own thread.
  if (options_.parallel_cameras) {
    std::exception_ptr failure;
    std::thread right([&] {
      try {
        const double start_s = ThreadCpuSeconds();
        diag.detections[1] = detectors_[1]->Detect(frame.image[1]);
        diag.detection_cpu_s[1] = ThreadCpuSeconds() - start_s;
      } catch (...) {
        failure = std::current_exception();
      }
    });
    const double start_s = ThreadCpuSeconds();
    diag.detections[0] = detectors_[0]->Detect(frame.image[0]);
    diag.detection_cpu_s[0] = ThreadCpuSeconds() - start_s;
    right.join();
    if (failure) std::rethrow_exception(failure);
  } else {
    for (int c = 0; c < 2; ++c) {
      const double start_s = ThreadCpuSeconds();
      diag.detections[c] = detectors_[c]->Detect(frame.image[c]);
      diag.detection_cpu_s[c] = ThreadCpuSeconds() - start_s;
    }
  }
  const double pose_start_s = ThreadCpuSeconds();

  std::array<std::optional<Rigid3d>, 2> poses;
  for (int c = 0; c < 2; ++c) {
    diag.registration[c] = registrations_[c].Update(diag.detections[c]);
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
