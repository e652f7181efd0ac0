#include "engine/relevance/relevance_tracker.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "engine/core/options_check.h"

namespace heed {

bool RelevanceOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(alpha >= 0)) {
    *error = "RelevanceOptions.alpha must be >= 0";
    return false;
  }
  if (!(gamma >= 0)) {
    *error = "RelevanceOptions.gamma must be >= 0";
    return false;
  }
  if (!(threshold >= 0)) {
    *error = "RelevanceOptions.threshold must be >= 0";
    return false;
  }
  if (!(min_region_area_px >= 1)) {
    *error = "RelevanceOptions.min_region_area_px must be >= 1";
    return false;
  }
  if (!(still_displacement_m > 0)) {
    *error = "RelevanceOptions.still_displacement_m must be > 0";
    return false;
  }
  if (!(still_displacement_one_camera_m >= still_displacement_m)) {
    *error = "RelevanceOptions.still_displacement_one_camera_m must be >= still_displacement_m";
    return false;
  }
  if (!(still_window_s > 0)) {
    *error = "RelevanceOptions.still_window_s must be > 0";
    return false;
  }
  if (!(deliberate_lift_m > 0 && deliberate_lift_one_camera_m >= deliberate_lift_m)) {
    *error = "RelevanceOptions.deliberate_lift_m must be > 0 and deliberate_lift_one_camera_m >= it";
    return false;
  }
  if (!(knock_reach_m > 0 && knock_reach_one_camera_m >= knock_reach_m)) {
    *error = "RelevanceOptions.knock_reach_m must be > 0 and knock_reach_one_camera_m >= it";
    return false;
  }
  if (!(anchor_settle_s >= 0)) {
    *error = "RelevanceOptions.anchor_settle_s must be >= 0";
    return false;
  }
  if (!(persist_s >= 0)) {
    *error = "RelevanceOptions.persist_s must be >= 0";
    return false;
  }
  if (!(run_gap_s >= 0)) {
    *error = "RelevanceOptions.run_gap_s must be >= 0";
    return false;
  }
  if (!(min_inside_fraction >= 0 && min_inside_fraction <= 1)) {
    *error = "RelevanceOptions.min_inside_fraction must be in [0, 1]";
    return false;
  }
  std::string sub;
  if (!shake.Check(&sub)) {
    *error = "RelevanceOptions.shake: " + sub;
    return false;
  }
  if (!image_shake.Check(&sub)) {
    *error = "RelevanceOptions.image_shake: " + sub;
    return false;
  }
  return true;
}

RegionSaliency MeasureRegion(const cv::Mat& saliency, const std::vector<cv::Point2f>& hull,
                             const RelevanceOptions& options) {
  RegionSaliency region;
  if (saliency.empty() || saliency.type() != CV_32FC1 || hull.size() < 3) return region;
  const double hull_area_px = cv::contourArea(hull);
  const cv::Rect image(0, 0, saliency.cols, saliency.rows);
  const cv::Rect box = cv::boundingRect(hull) & image;
  if (box.empty()) return region;
  // Rasterise in the box only; sub-pixel vertices via fixed point (4 bits).
  constexpr int kShift = 4;
  std::vector<cv::Point> vertices;
  vertices.reserve(hull.size());
  for (const auto& p : hull) {
    vertices.emplace_back(static_cast<int>(std::lround((p.x - box.x) * (1 << kShift))),
                          static_cast<int>(std::lround((p.y - box.y) * (1 << kShift))));
  }
  cv::Mat mask = cv::Mat::zeros(box.size(), CV_8U);
  cv::fillConvexPoly(mask, vertices, cv::Scalar(255), cv::LINE_8, kShift);
  region.area_px = cv::countNonZero(mask);
  if (region.area_px < options.min_region_area_px) return region;
  if (region.area_px < options.min_inside_fraction * hull_area_px) return region;
  region.sum = cv::mean(saliency(box), mask)[0] * region.area_px;
  region.valid = true;
  return region;
}

RelevanceTracker::RelevanceTracker(const RelevanceOptions& options)
    : options_(options), integrator_(options_) {
  CheckOptionsOrThrow(options_, "RelevanceTracker");
}

bool RelevanceTracker::IsRegistered(int block) const {
  return std::any_of(registrations_.begin(), registrations_.end(),
                     [block](const RegistrationEvent& e) { return e.block == block; });
}

bool RelevanceTracker::SeenStill(const TrackedBlock& block, double t_s) {
  std::deque<Observed>& history = observed_[block.id];
  const bool seen = !block.stale && block.seen_by > 0;
  if (seen) history.push_back({t_s, block.position_in_world, block.seen_by});
  // Keep one sample at or before the window start, to span the window.
  while (history.size() > 1 && history[1].t_s <= t_s - options_.still_window_s) {
    history.pop_front();
  }
  if (!seen || history.empty() || history.front().t_s > t_s - options_.still_window_s + 1e-9) {
    return false;  // hidden, or not seen long enough to say it stands still
  }
  for (const Observed& o : history) {
    const double tolerance_m = (o.seen_by < 2 || block.seen_by < 2) ? options_.still_displacement_one_camera_m
                                                                    : options_.still_displacement_m;
    if ((o.position_in_world - block.position_in_world).norm() > tolerance_m) return false;
  }
  return true;
}

Status RelevanceTracker::Unregister(int block) {
  const auto it = std::find_if(registrations_.begin(), registrations_.end(),
                               [block](const RegistrationEvent& e) { return e.block == block; });
  if (it == registrations_.end()) {
    return Status::Error("RelevanceTracker::Unregister: block " + std::to_string(block) +
                         " is not registered");
  }
  registrations_.erase(it);
  return Status::Ok();
}

namespace {

// Mean flow vector (px/frame) over a block's hull in one camera; false when
// the region is not usable (same rules as the saliency region).
bool MeanFlowInRegion(const cv::Mat& flow, const std::vector<cv::Point2f>& hull,
                      const RelevanceOptions& options, Eigen::Vector3d* mean_px) {
  if (flow.empty() || flow.type() != CV_32FC2 || hull.size() < 3) return false;
  const cv::Rect image(0, 0, flow.cols, flow.rows);
  const cv::Rect box = cv::boundingRect(hull) & image;
  if (box.empty()) return false;
  std::vector<cv::Point> vertices;
  for (const auto& p : hull) {
    vertices.emplace_back(static_cast<int>(std::lround(p.x)) - box.x,
                          static_cast<int>(std::lround(p.y)) - box.y);
  }
  cv::Mat mask = cv::Mat::zeros(box.size(), CV_8U);
  cv::fillConvexPoly(mask, vertices, cv::Scalar(255));
  const int area_px = cv::countNonZero(mask);
  if (area_px < options.min_region_area_px) return false;
  if (area_px < options.min_inside_fraction * cv::contourArea(hull)) return false;
  const cv::Scalar mean = cv::mean(flow(box), mask);
  *mean_px = Eigen::Vector3d(mean[0], mean[1], 0.0);
  return true;
}

}  // namespace

RelevanceFrame RelevanceTracker::Update(const WorldState& world, const std::array<cv::Mat, 2>& saliency) {
  return Update(world, saliency, {cv::Mat(), cv::Mat()});
}

RelevanceFrame RelevanceTracker::Update(const WorldState& world, const std::array<cv::Mat, 2>& saliency,
                                        const std::array<cv::Mat, 2>& flow) {
  RelevanceFrame out;
  out.frame = world.frame;
  out.t_s = world.t_s;
  last_mean_saliency_.clear();

  std::set<int> present;
  for (const TrackedBlock& block : world.blocks) {
    present.insert(block.id);
    // I_m / S of eq. (1), per camera, then combined.
    double combined = 0;
    int valid = 0;
    for (int c = 0; c < 2; ++c) {
      const RegionSaliency region = MeasureRegion(saliency[c], block.image_hull[c], options_);
      if (!region.valid) continue;
      const double mean = region.sum / region.area_px;
      if (options_.camera_combination == CameraCombination::kMax) {
        combined = std::max(combined, mean);
      } else {
        combined += mean;
      }
      ++valid;
    }
    if (valid > 0 && options_.camera_combination == CameraCombination::kMean) combined /= valid;
    const bool seen_still = SeenStill(block, world.t_s);
    if (options_.attribute_to_moving_blocks && seen_still) combined = 0;
    last_mean_saliency_[block.id] = combined;
    out.stimulus[block.id] = combined;

    // Eq. (1), floored at zero, with Heed's form of the increase.
    const double trv = integrator_.Update(block, combined, world.t_s);
    double& peak = peak_trv_[block.id];
    peak = std::max(peak, trv);

    // Shake detection (section III-C) on the tracked 3-D position and, where
    // the flow is given, on the image motion inside the block's hull in each
    // camera; the block is shaking while any of them is in an episode.
    auto found = shake_.find(block.id);
    if (found == shake_.end()) {
      found =
          shake_
              .emplace(block.id,
                       BlockShake{ShakeDetector(options_.shake),
                                  {ShakeDetector(options_.image_shake), ShakeDetector(options_.image_shake)}})
              .first;
    }
    BlockShake& shake = found->second;
    const bool observed = !block.stale && block.seen_by > 0;
    std::array<ShakeUpdate, 3> updates;
    const Eigen::Vector3d sample = ShakeSample(block, shake);
    if (observed) shake.last_world_sample = sample;
    updates[0] = shake.world.Update(world.frame, world.t_s, sample, observed);
    // Image motion over a block that is seen standing still belongs to
    // something else (the forearm swinging over it while the hand shakes
    // another block), as for the saliency.
    const bool image_attributable = !(options_.attribute_to_moving_blocks && seen_still);
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector3d mean_flow_px;
      const bool valid =
          image_attributable && MeanFlowInRegion(flow[c], block.image_hull[c], options_, &mean_flow_px);
      if (valid) shake.image_displacement_px[c] += mean_flow_px;
      updates[1 + c] = shake.image[c].Update(world.frame, world.t_s, shake.image_displacement_px[c], valid);
    }
    bool shaking = false, recognised = false;
    int start_frame = world.frame;
    for (const ShakeUpdate& u : updates) {
      if (u.shaking) {
        shaking = true;
        start_frame = std::min(start_frame, u.episode_start_frame);
      }
      recognised = recognised || u.recognised_now;
    }
    if (shaking) {
      out.shaking.push_back(block.id);
      out.shake_start_frame[block.id] = start_frame;
    }
    if (recognised && !shake.recognised_in_episode) {
      shake.recognised_in_episode = true;
      out.shakes_recognised.push_back(block.id);
      if (options_.use_registration && !IsRegistered(block.id)) {
        const RegistrationEvent event{block.id, world.frame, world.t_s};
        registrations_.push_back(event);
        out.new_registrations.push_back(event);
      }
    }
    if (!shaking) shake.recognised_in_episode = false;
  }
  // Blocks perception no longer lists keep decaying (eq. (1) with I_m = 0).
  std::vector<int> absent;
  for (const auto& [id, trv] : integrator_.trv()) {
    if (present.count(id) == 0) absent.push_back(id);
  }
  for (int id : absent) integrator_.Decay(id);

  out.trv = integrator_.trv();
  for (const RegistrationEvent& e : registrations_) out.registered.push_back(e.block);
  std::sort(out.registered.begin(), out.registered.end());
  out.relevant = RelevantBlocks(out.trv, out.registered, options_);
  std::sort(out.shaking.begin(), out.shaking.end());
  return out;
}

Eigen::Vector3d RelevanceTracker::ShakeSample(const TrackedBlock& block, const BlockShake& shake) {
  // A block seen by one camera has its depth along that camera's line from
  // the tag pose, which flips between two solutions by 1-5 cm from frame to
  // frame (and jumps when the second camera sees it again); read as motion,
  // that is a shake. A shake moves the block across the line of sight, so
  // the one-camera sample keeps the previous sample's depth along the line
  // and only its motion across the line counts. On the development set the
  // depth flips registered an untouched block, a block being lifted and a
  // block being carried (three demonstrations by hesitant and slow
  // teachers); with this
  // rule none, and every 3-D recognition of the shaken block 4 stays.
  const Eigen::Vector3d& p = block.position_in_world;
  if (block.seen_by != 1 || block.single_camera_line.isZero() || !shake.last_world_sample) return p;
  const Eigen::Vector3d line = block.single_camera_line.normalized();
  return p - line * line.dot(p - *shake.last_world_sample);
}

std::vector<int> RelevantBlocks(const std::map<int, double>& trv, const std::vector<int>& registered,
                                const RelevanceOptions& options) {
  std::set<int> relevant(registered.begin(), registered.end());
  for (const auto& [id, value] : trv) {
    if (!options.use_trv || value > options.threshold) relevant.insert(id);
  }
  return {relevant.begin(), relevant.end()};
}

}  // namespace heed
