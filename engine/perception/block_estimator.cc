#include "engine/perception/block_estimator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "engine/core/options_check.h"
#include "engine/perception/table_registration.h"

namespace heed {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Two starting poses closer than this are one start (see EstimateBlock).
constexpr double kDuplicateStartRad = 3.0 * kPi / 180;
constexpr double kDuplicateStartM = 0.003;
// A fit from last frame's pose that tilts the block more than this is
// searched again from every start (blocks rest and are carried upright: a
// tilted fit may be the flipped pose of a small tag).
constexpr double kWarmStartMaxTiltDeg = 15.0;

// The frame IPPE_SQUARE expects for a square of edge s: corners
// (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2) at z = 0, which is the
// detector's corner order when x = the tag's right and y = the tag's down.
// Returns block_from_tag for a tag on `face` of a block with edge size_m.
Rigid3d BlockFromSquareFrame(const BlockTag& tag, double size_m) {
  const auto corners = TagCornersInBlock(tag, size_m);
  const Eigen::Vector3d center = (corners[0] + corners[2]) / 2;
  const Eigen::Vector3d right = (corners[1] - corners[0]).normalized();
  const Eigen::Vector3d down = (corners[0] - corners[3]).normalized();
  Rigid3d pose = Rigid3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = right.cross(down);
  pose.translation() = center;
  return pose;
}

double RmsReprojection(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
                       const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& k, const cv::Mat& dist) {
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, k, dist, projected);
  double sum_sq = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d e = projected[i] - image[i];
    sum_sq += e.dot(e);
  }
  return std::sqrt(sum_sq / image.size());
}

}  // namespace

bool BlockEstimatorOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(max_reprojection_rms_px > 0)) return *error = "max_reprojection_rms_px must be positive", false;
  if (!(ambiguity_ratio >= 1)) return *error = "ambiguity_ratio must be >= 1", false;
  if (!(warm_start_max_rms_px >= 0)) return *error = "warm_start_max_rms_px must be >= 0", false;
  return true;
}

BlockEstimator::BlockEstimator(const DeskLayout& layout, BlockEstimatorOptions options)
    : layout_(layout), options_(options) {
  CheckOptionsOrThrow(options_, "BlockEstimatorOptions");
}

std::vector<BlockObservation> BlockEstimator::Estimate(int camera, const Rigid3d& camera_from_world,
                                                       const std::vector<TagDetection>& detections) const {
  return Estimate(camera, camera_from_world, detections, {});
}

std::vector<BlockObservation> BlockEstimator::Estimate(int camera, const Rigid3d& camera_from_world,
                                                       const std::vector<TagDetection>& detections,
                                                       const std::vector<BlockObservation>& previous) const {
  std::vector<BlockObservation> out;
  std::vector<const TagDetection*> tags;
  std::vector<const BlockTag*> layout_tags;
  for (const BlockLayout& block : layout_.blocks) {
    tags.clear();
    layout_tags.clear();
    unsigned mask = 0;
    for (size_t i = 0; i < block.tags.size(); ++i) {
      const BlockTag& t = block.tags[i];
      const auto it = std::find_if(detections.begin(), detections.end(),
                                   [&](const TagDetection& d) { return d.id == t.tag; });
      if (it == detections.end()) continue;
      tags.push_back(&*it);
      layout_tags.push_back(&t);
      mask |= 1u << i;
    }
    if (tags.empty()) continue;
    const BlockObservation* last = nullptr;
    for (const BlockObservation& p : previous) {
      if (p.block_id == block.id && p.camera == camera && p.tag_mask == mask) last = &p;
    }
    BlockObservation obs;
    if (EstimateBlock(camera, block, camera_from_world, tags, layout_tags, last, &obs)) {
      obs.tag_mask = mask;
      out.push_back(obs);
    }
  }
  return out;
}

bool BlockEstimator::EstimateBlock(int camera, const BlockLayout& block, const Rigid3d& camera_from_world,
                                   const std::vector<const TagDetection*>& tags,
                                   const std::vector<const BlockTag*>& layout_tags,
                                   const BlockObservation* previous, BlockObservation* observation) const {
  const CameraIntrinsics& intrinsics = layout_.intrinsics[camera];
  const cv::Mat k = CameraMatrix(intrinsics);
  const cv::Mat dist = DistortionVector(intrinsics);
  // All visible corners of the block in the block frame, with their pixels.
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  Eigen::Vector3d centroid_in_block = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < tags.size(); ++i) {
    const auto corners = TagCornersInBlock(*layout_tags[i], block.size_m);
    for (int c = 0; c < 4; ++c) {
      object.emplace_back(corners[c].x(), corners[c].y(), corners[c].z());
      image.emplace_back(tags[i]->corners_px[c].x(), tags[i]->corners_px[c].y());
      centroid_in_block += corners[c];
    }
  }
  centroid_in_block /= static_cast<double>(object.size());

  const Rigid3d world_from_camera = camera_from_world.inverse();
  struct Fit {
    Rigid3d camera_from_block;
    double rms_px;
    double tilt_deg;
  };
  // Levenberg-Marquardt from one start; false when it fails or ends behind
  // the camera.
  auto refine = [&](const Rigid3d& start, Fit* fit) {
    cv::Mat rvec, tvec;
    RigidToRvecTvec(start, &rvec, &tvec);
    try {
      cv::solvePnPRefineLM(object, image, k, dist, rvec, tvec);
    } catch (const cv::Exception&) {
      return false;
    }
    fit->camera_from_block = RvecTvecToRigid(rvec, tvec);
    if (!(fit->camera_from_block.translation().z() > 0)) return false;
    const Eigen::Vector3d up_in_world = (world_from_camera * fit->camera_from_block).linear().col(2);
    fit->tilt_deg = std::acos(std::clamp(up_in_world.z(), -1.0, 1.0)) * 180 / kPi;
    fit->rms_px = RmsReprojection(object, image, rvec, tvec, k, dist);
    return true;
  };

  std::vector<Fit> fits;
  const Fit* chosen = nullptr;
  // Seen by the same tags last frame: last frame's pose is the start, and
  // if it fits well the search over every start below would end there too
  // (it chose that basin last frame).
  Fit warm;
  if (previous && options_.warm_start_max_rms_px > 0 &&
      refine(camera_from_world * previous->world_from_block, &warm) &&
      warm.rms_px <= options_.warm_start_max_rms_px && warm.tilt_deg <= kWarmStartMaxTiltDeg) {
    chosen = &warm;
  }
  if (!chosen) {
    // Candidate starting poses (camera_from_block): both IPPE_SQUARE solutions
    // of every tag, and the block upright (axes along the world's) at the
    // first candidate's position.
    std::vector<Rigid3d> candidates;
    for (size_t i = 0; i < tags.size(); ++i) {
      const double h = layout_tags[i]->size_m / 2;
      const std::vector<cv::Point3d> square = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
      std::vector<cv::Point2d> pixels;
      for (int c = 0; c < 4; ++c) pixels.emplace_back(tags[i]->corners_px[c].x(), tags[i]->corners_px[c].y());
      std::vector<cv::Mat> rvecs, tvecs;
      try {
        cv::solvePnPGeneric(square, pixels, k, dist, rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
      } catch (const cv::Exception&) {
        continue;
      }
      const Rigid3d block_from_square = BlockFromSquareFrame(*layout_tags[i], block.size_m);
      for (size_t s = 0; s < rvecs.size(); ++s) {
        candidates.push_back(RvecTvecToRigid(rvecs[s], tvecs[s]) * block_from_square.inverse());
      }
    }
    if (candidates.empty()) return false;
    {
      Rigid3d upright = Rigid3d::Identity();
      upright.linear() = camera_from_world.linear();
      upright.translation() = candidates.front().translation();
      candidates.push_back(upright);
    }

    std::vector<Rigid3d> refined_starts;
    for (const Rigid3d& start : candidates) {
      // Starts that agree (the same solution from two tags of one block, or
      // the upright guess on top of one) end in the same minimum: refine one
      // of them only (Levenberg-Marquardt is most of this stage's time).
      const bool duplicate = std::any_of(refined_starts.begin(), refined_starts.end(), [&](const Rigid3d& r) {
        const Eigen::AngleAxisd delta(r.linear().transpose() * start.linear());
        return std::abs(delta.angle()) < kDuplicateStartRad &&
               (r.translation() - start.translation()).norm() < kDuplicateStartM;
      });
      if (duplicate) continue;
      refined_starts.push_back(start);
      Fit fit;
      if (refine(start, &fit)) fits.push_back(fit);
    }
    if (fits.empty()) return false;
    double best_rms = fits.front().rms_px;
    for (const Fit& f : fits) best_rms = std::min(best_rms, f.rms_px);
    for (const Fit& f : fits) {
      if (f.rms_px > best_rms * options_.ambiguity_ratio + 0.3) continue;
      if (!chosen || f.tilt_deg < chosen->tilt_deg) chosen = &f;
    }
  }
  if (chosen->rms_px > options_.max_reprojection_rms_px) return false;

  const Rigid3d world_from_block = world_from_camera * chosen->camera_from_block;
  observation->block_id = block.id;
  observation->camera = camera;
  observation->tags_used = static_cast<int>(tags.size());
  observation->center_in_world = world_from_block.translation();
  observation->world_from_block = world_from_block;
  observation->reprojection_rms_px = chosen->rms_px;
  observation->tilt_deg = chosen->tilt_deg;
  const Eigen::Vector3d camera_center = world_from_camera.translation();
  if (options_.ray_along_tag_view) {
    const Eigen::Vector3d centroid_in_world = world_from_block * centroid_in_block;
    observation->ray_in_world.origin = observation->center_in_world;
    observation->ray_in_world.direction = (centroid_in_world - camera_center).normalized();
  } else {
    observation->ray_in_world.origin = camera_center;
    observation->ray_in_world.direction = (observation->center_in_world - camera_center).normalized();
  }
  return true;
}

}  // namespace heed
