#include "engine/perception/table_registration.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "engine/core/options_check.h"

namespace heed {

bool TableRegistrationOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (min_markers < 1) return *error = "min_markers must be >= 1", false;
  if (!(max_reprojection_rms_px > 0)) return *error = "max_reprojection_rms_px must be positive", false;
  if (!(smoothing > 0 && smoothing <= 1)) return *error = "smoothing must be in (0, 1]", false;
  if (!(jump_m > 0)) return *error = "jump_m must be positive", false;
  if (relocate_frames < 1) return *error = "relocate_frames must be >= 1", false;
  if (min_markers_moved < 1) return *error = "min_markers_moved must be >= 1", false;
  if (!(moved_px > 0)) return *error = "moved_px must be positive", false;
  return true;
}

cv::Mat CameraMatrix(const CameraIntrinsics& in) {
  return (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
}

cv::Mat DistortionVector(const CameraIntrinsics& in) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = in.distortion[i];
  return d;
}

void RigidToRvecTvec(const Rigid3d& pose, cv::Mat* rvec, cv::Mat* tvec) {
  const Eigen::AngleAxisd aa(pose.linear());
  const Eigen::Vector3d r = aa.axis() * aa.angle();
  *rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
  const Eigen::Vector3d t = pose.translation();
  *tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
}

Rigid3d RvecTvecToRigid(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r64, t64;
  rvec.convertTo(r64, CV_64F);
  tvec.convertTo(t64, CV_64F);
  const Eigen::Vector3d r(r64.at<double>(0), r64.at<double>(1), r64.at<double>(2));
  Rigid3d pose = Rigid3d::Identity();
  const double angle = r.norm();
  if (angle > 1e-12) pose.linear() = Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t64.at<double>(0), t64.at<double>(1), t64.at<double>(2));
  return pose;
}

TableRegistration::TableRegistration(const std::vector<TableMarker>& markers,
                                     const CameraIntrinsics& intrinsics, TableRegistrationOptions options)
    : markers_(markers), intrinsics_(intrinsics), options_(options) {
  CheckOptionsOrThrow(options_, "TableRegistrationOptions");
}

Status TableRegistration::Estimate(const std::vector<TagDetection>& detections, Rigid3d* camera_from_world,
                                   int* markers_used, double* rms_px) const {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  int used = 0;
  for (const TableMarker& m : markers_) {
    for (const TagDetection& d : detections) {
      if (d.id != m.tag) continue;
      const auto corners = MarkerCornersInWorld(m);
      for (int k = 0; k < 4; ++k) {
        object.emplace_back(corners[k].x(), corners[k].y(), corners[k].z());
        image.emplace_back(d.corners_px[k].x(), d.corners_px[k].y());
      }
      ++used;
    }
  }
  if (used < options_.min_markers) {
    return Status::Error("table registration: " + std::to_string(used) + " table markers visible, needs " +
                         std::to_string(options_.min_markers));
  }
  const cv::Mat k = CameraMatrix(intrinsics_);
  const cv::Mat dist = DistortionVector(intrinsics_);
  cv::Mat rvec, tvec;
  // The markers are coplanar (z = 0): IPPE gives the planar solution, then
  // Levenberg-Marquardt refines over all corners.
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, k, dist, rvec, tvec, false,
                      object.size() >= 4 ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_ITERATIVE);
    if (ok) cv::solvePnPRefineLM(object, image, k, dist, rvec, tvec);
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("table registration: PnP failed: ") + e.what());
  }
  if (!ok) return Status::Error("table registration: PnP found no pose");
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, k, dist, projected);
  double sum_sq = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d e = projected[i] - image[i];
    sum_sq += e.dot(e);
  }
  const double rms = std::sqrt(sum_sq / image.size());
  const Rigid3d pose = RvecTvecToRigid(rvec, tvec);
  // The table must be in front of the camera, seen from above.
  const Eigen::Vector3d center = pose.inverse().translation();
  if (!(center.z() > 0)) {
    return Status::Error("table registration: pose puts the camera under the table (mirrored solution)");
  }
  if (!(rms <= options_.max_reprojection_rms_px)) {
    return Status::Error("table registration: reprojection error " + std::to_string(rms) + " px over " +
                         std::to_string(used) + " markers exceeds " +
                         std::to_string(options_.max_reprojection_rms_px) + " px");
  }
  *camera_from_world = pose;
  *markers_used = used;
  *rms_px = rms;
  return Status::Ok();
}

double MarkerReprojectionRms(const std::vector<TableMarker>& markers, const CameraIntrinsics& intrinsics,
                             const Rigid3d& camera_from_world, const std::vector<TagDetection>& detections) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const TableMarker& m : markers) {
    for (const TagDetection& d : detections) {
      if (d.id != m.tag) continue;
      const auto corners = MarkerCornersInWorld(m);
      for (int k = 0; k < 4; ++k) {
        object.emplace_back(corners[k].x(), corners[k].y(), corners[k].z());
        image.emplace_back(d.corners_px[k].x(), d.corners_px[k].y());
      }
    }
  }
  if (object.empty()) return -1;
  cv::Mat rvec, tvec;
  RigidToRvecTvec(camera_from_world, &rvec, &tvec);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, CameraMatrix(intrinsics), DistortionVector(intrinsics), projected);
  double sum_sq = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d e = projected[i] - image[i];
    sum_sq += e.dot(e);
  }
  return std::sqrt(sum_sq / image.size());
}

Status TableRegistration::Update(const std::vector<TagDetection>& detections) {
  relocated_ = false;
  Rigid3d pose;
  int used = 0;
  double rms = 0;
  Status s = Estimate(detections, &pose, &used, &rms);
  if (!s.ok()) {
    if (valid_) {
      // Every marker in view must disagree: a knock moves them all, while
      // a marker half covered by the hand has its own bad corners. (Then
      // their rms together is beyond moved_px too.)
      int in_view = 0;
      bool every_marker_moved = true;
      for (const TagDetection& d : detections) {
        const double marker_rms = MarkerReprojectionRms(markers_, intrinsics_, camera_from_world_, {d});
        if (marker_rms < 0) continue;  // not a table marker
        ++in_view;
        every_marker_moved = every_marker_moved && marker_rms > options_.moved_px;
      }
      if (in_view >= options_.min_markers_moved && every_marker_moved) {
        const double held_rms = MarkerReprojectionRms(markers_, intrinsics_, camera_from_world_, detections);
        moving_ = true;
        jumped_in_a_row_ = 0;
        char buf[200];
        std::snprintf(buf, sizeof(buf),
                      "table registration: the markers in view moved against the held pose (%.1f px rms); "
                      "held until enough markers re-register it (%s)",
                      held_rms, s.message().c_str());
        return Status::Error(buf);
      }
    }
    return s;
  }
  if (!valid_) {
    camera_from_world_ = pose;
    valid_ = true;
  } else {
    const Eigen::Vector3d held_center = camera_from_world_.inverse().translation();
    const Eigen::Vector3d new_center = pose.inverse().translation();
    const double held_rms = MarkerReprojectionRms(markers_, intrinsics_, camera_from_world_, detections);
    if ((new_center - held_center).norm() > options_.jump_m || held_rms > options_.moved_px) {
      // The camera moved: held until consecutive estimates agree (it has
      // settled), then replaced.
      const bool agrees =
          moving_ && (new_center - candidate_.inverse().translation()).norm() <= options_.jump_m / 2 &&
          MarkerReprojectionRms(markers_, intrinsics_, candidate_, detections) <= options_.moved_px;
      jumped_in_a_row_ = agrees ? jumped_in_a_row_ + 1 : 1;
      moving_ = true;
      candidate_ = pose;
      if (jumped_in_a_row_ < options_.relocate_frames) {
        char buf[160];
        std::snprintf(
            buf, sizeof(buf),
            "table registration: the markers moved against the held pose (%.3f m, %.1f px rms); held",
            (new_center - held_center).norm(), held_rms);
        return Status::Error(buf);
      }
      camera_from_world_ = pose;
      relocated_ = true;
    } else {
      // Running average: slerp the rotation, lerp the translation.
      const double w = options_.smoothing;
      const Eigen::Quaterniond q_held(camera_from_world_.linear());
      const Eigen::Quaterniond q_new(pose.linear());
      Rigid3d blended = Rigid3d::Identity();
      blended.linear() = q_held.slerp(w, q_new).toRotationMatrix();
      blended.translation() = (1 - w) * camera_from_world_.translation() + w * pose.translation();
      camera_from_world_ = blended;
    }
  }
  moving_ = false;
  jumped_in_a_row_ = 0;
  markers_used_ = used;
  rms_px_ = rms;
  return Status::Ok();
}

}  // namespace heed
