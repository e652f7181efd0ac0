#pragma once

#include <string>
#include <vector>

#include "engine/core/camera_model.h"
#include "engine/core/status.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/tag_detector.h"

namespace heed {

struct TableRegistrationOptions {
  // Table markers that must be visible for a new pose estimate; with fewer
  // (the arm covers them) the last pose is held. Default 3 of the 4.
  int min_markers = 3;
  // A new estimate whose root mean square reprojection error over all used
  // marker corners exceeds this (pixels) is refused and the pose held: a
  // marker half covered by the hand gives bad corners. Default 1.5 px.
  double max_reprojection_rms_px = 1.5;
  // Weight of a new accepted estimate in the running pose (0 < w <= 1): the
  // cameras are static, so averaging lowers noise. 1 = always the newest.
  // Default 0.2.
  double smoothing = 0.2;
  // A new estimate farther than this from the held pose (metres of camera
  // centre) counts as the camera having moved; after relocate_frames such
  // estimates in a row the pose jumps to the new one. Default 0.02 m.
  double jump_m = 0.02;
  // The held pose's reprojection error on this frame's marker corners
  // (rms, pixels) beyond which the camera has moved, whether or not its
  // centre did: a knocked webcam mostly turns, and a turn of 1 degree moves
  // the markers about 9 px at fx = 500 px, while the held pose of a still
  // camera reprojects them within a fraction of a pixel (under 1 px through
  // MJPEG and H.264 at the webcam levels of docs/webcam.md). Default 2.5 px.
  double moved_px = 2.5;
  // With fewer markers than min_markers in view (the demonstrator's body
  // covers the rest) no new pose can be estimated, but the held pose can
  // still be checked: when at least this many markers are seen and the held
  // pose reprojects each of them beyond moved_px (a knock moves them
  // all, while a marker half covered by the hand has bad corners of its
  // own and the others still fit), the camera has moved (and stays so
  // until enough markers re-register it). A knocked camera is then
  // noticed at the knock instead of when the body uncovers a third marker,
  // and nothing is measured meanwhile through the wrong pose. One marker
  // alone is never taken as proof: its four corners fit many small turns.
  // Default 2.
  int min_markers_moved = 2;
  // Consecutive jumped estimates that agree with one another (centres
  // within jump_m / 2, the later reprojecting within moved_px of the
  // earlier) before the pose is replaced: the camera has settled after
  // its knock. Default 5.
  int relocate_frames = 5;
  bool Check(std::string* error) const;
};

// The camera pose of one camera (camera_from_world) from the four table
// markers that define the world frame (paper, section II-B: "with the help of
// ARToolKitPlus we register the 6-DOF poses of cameras"). A PnP over every
// visible marker corner at once (IPPE for the planar start, then
// Levenberg-Marquardt refinement), refreshed while the markers are visible
// and held while the arm covers some.
class TableRegistration {
 public:
  TableRegistration(const std::vector<TableMarker>& markers, const CameraIntrinsics& intrinsics,
                    TableRegistrationOptions options = {});

  // Updates the pose from this frame's detections. Returns the status of this
  // frame's estimate (an error says why it was not used: too few markers,
  // reprojection error too large); the held pose stays valid either way.
  Status Update(const std::vector<TagDetection>& detections);

  bool valid() const { return valid_; }
  // True while the markers disagree with the held pose (the camera was
  // knocked and has not settled, or its new pose is not yet confirmed):
  // the held pose is then wrong, and whatever is measured through it too.
  bool moving() const { return moving_; }
  // True when the last Update replaced the held pose by a new one after the
  // camera moved (re-registration).
  bool relocated() const { return relocated_; }
  const Rigid3d& camera_from_world() const { return camera_from_world_; }
  Eigen::Vector3d camera_center_in_world() const { return camera_from_world_.inverse().translation(); }
  // Markers and reprojection error of the last accepted estimate.
  int markers_used() const { return markers_used_; }
  double reprojection_rms_px() const { return rms_px_; }

  // One-shot estimate from detections, without any held state. On success
  // fills *camera_from_world, the markers used and the rms error.
  Status Estimate(const std::vector<TagDetection>& detections, Rigid3d* camera_from_world, int* markers_used,
                  double* rms_px) const;

 private:
  std::vector<TableMarker> markers_;
  CameraIntrinsics intrinsics_;
  TableRegistrationOptions options_;
  bool valid_ = false;
  Rigid3d camera_from_world_ = Rigid3d::Identity();
  int markers_used_ = 0;
  double rms_px_ = 0;
  int jumped_in_a_row_ = 0;
  bool moving_ = false;
  bool relocated_ = false;
  Rigid3d candidate_ = Rigid3d::Identity();  // the latest jumped estimate
};

// Root mean square distance (pixels) between the table markers' corners
// projected through `camera_from_world` and where `detections` found them;
// -1 when no marker was detected.
double MarkerReprojectionRms(const std::vector<TableMarker>& markers, const CameraIntrinsics& intrinsics,
                             const Rigid3d& camera_from_world, const std::vector<TagDetection>& detections);

// Conversions between Rigid3d and OpenCV's rvec/tvec.
void RigidToRvecTvec(const Rigid3d& pose, cv::Mat* rvec, cv::Mat* tvec);
Rigid3d RvecTvecToRigid(const cv::Mat& rvec, const cv::Mat& tvec);
cv::Mat CameraMatrix(const CameraIntrinsics& intrinsics);
cv::Mat DistortionVector(const CameraIntrinsics& intrinsics);

}  // namespace heed
