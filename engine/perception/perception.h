#pragma once

#include <array>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/core/worker_thread.h"
#include "engine/io/stereo_frame.h"
#include "engine/perception/block_estimator.h"
#include "engine/perception/block_tracker.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/ray_fusion.h"
#include "engine/perception/table_registration.h"
#include "engine/perception/tag_detector.h"
#include "engine/perception/world_state.h"

namespace heed {

struct PerceptionOptions {
  TagDetectorOptions detector;
  TableRegistrationOptions registration;
  BlockEstimatorOptions block;
  RayFusionOptions fusion;
  BlockTrackerOptions tracker;
  // Detect tags in the two images at once, one thread and one detector per
  // camera (architecture.md, Threads). Default true; false runs both on the
  // calling thread (the benchmark's one-core figure).
  bool parallel_cameras = true;
  // When the two cameras' lines pass farther apart than this (metres; twice
  // the fused point's distance to each), they disagree (one pose flipped or
  // a tag misread) and the estimate nearer the block's last position is
  // used alone. Default 0.015 m.
  double max_ray_gap_m = 0.015;
  // Windowed tag detection (issue 11): the cameras are static, so once a
  // camera's pose is held, its tags are searched only in windows around
  // each tracked block's image region (from the last frame, grown by
  // window_margin_fraction of its larger side plus window_margin_px to
  // cover the motion of one frame), and over the whole frame (table markers
  // and blocks not yet seen included) every full_frame_every frames, and
  // lost_recheck_frames after a block seen in its window was not found in
  // it (it may have moved out). false = the whole frame every frame.
  // Defaults false (on, it lost a moveDown(3) of the development set's
  // task2-fast-r3 that the whole-frame build recognises: docs/performance.md),
  // 10, 0.5, 12 px, 3.
  bool windowed_detection = false;
  int full_frame_every = 10;
  double window_margin_fraction = 0.5;
  int window_margin_px = 12;
  int lost_recheck_frames = 3;
  bool Check(std::string* error) const;
};

// What perception saw in one frame, for overlays, logs and tests.
struct PerceptionDiagnostics {
  std::array<std::vector<TagDetection>, 2> detections;
  // This frame's table-marker estimate; left ok on frames whose tags were
  // searched only in windows (no estimate made, the pose held).
  std::array<Status, 2> registration;
  std::array<std::vector<BlockObservation>, 2> observations;
  // Whether each camera's tags were searched over the whole frame this
  // frame (false: only in windows around the blocks).
  std::array<bool, 2> full_frame{true, true};
  // Blocks whose two camera lines disagreed this frame.
  std::vector<int> fusion_disagreements;
  // What the tracker was given this frame: one estimate per block seen.
  std::vector<BlockMeasurement> measurements;
  // CPU seconds of this frame's stages (`heed bench`): tag detection per
  // camera (each on the thread that ran it), the camera poses, block
  // estimates and ray fusion together, and the tracker.
  std::array<double, 2> detection_cpu_s{0, 0};
  double pose_fusion_cpu_s = 0;
  double tracking_cpu_s = 0;
};

// Section II-B of the paper with AprilTag: tags in both images, camera poses
// from the four table markers, each block's centre per camera from its
// tags and the cube geometry, the two cameras fused by the point closest to
// their two lines, and the blocks tracked through occlusion.
// Process() is a deterministic function of the frames seen so far.
class Perception {
 public:
  Perception(const DeskLayout& layout, PerceptionOptions options = {});
  ~Perception();

  WorldState Process(const StereoFrame& frame);

  const DeskLayout& layout() const { return layout_; }
  // The held pose of camera c, or nullopt before the first registration.
  std::optional<Rigid3d> camera_from_world(int camera) const;
  const PerceptionDiagnostics& diagnostics() const { return diagnostics_; }
  const BlockTracker& tracker() const { return tracker_; }

 private:
  DeskLayout layout_;
  PerceptionOptions options_;
  std::array<std::unique_ptr<TagDetector>, 2> detectors_;
  // With parallel_cameras: the right camera's long-lived detection thread.
  std::unique_ptr<WorkerThread> right_worker_;
  std::vector<TableRegistration> registrations_;
  BlockEstimator estimator_;
  BlockTracker tracker_;
  PerceptionDiagnostics diagnostics_;
  // Windowed detection's state per camera.
  std::array<int, 2> frames_since_full_{0, 0};
  std::array<bool, 2> lost_in_window_{false, false};
  std::array<std::vector<int>, 2> last_block_tags_;  // found last frame
  std::set<int> block_tag_ids_;

  // This frame's tags in camera c, by the whole frame or in windows.
  std::vector<TagDetection> DetectTags(int camera, const cv::Mat& image);
};

}  // namespace heed
