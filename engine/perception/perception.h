#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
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
  // where each tracked block is predicted this frame, and over the whole
  // frame (table markers and blocks not yet seen included) every
  // full_frame_every frames. A block's window is the image box of its cube
  // moved by its tracked velocity over one frame, grown by the distance it
  // may have gone since it was last seen (window_max_speed_mps times the
  // time unseen: a block carried under the hand moves while unseen), joined
  // with its box at the last position, plus window_margin_fraction of the
  // box's larger side and window_margin_px for motion blur and the tag's
  // corners. When a block this camera saw last frame is not found in its
  // window, the whole frame is searched again at once (in the same frame),
  // so a block that left its window is never reported late; when the
  // windows would cover more than window_max_area_fraction of the image,
  // the whole frame is searched instead. false = the whole frame every
  // frame. The windows start and end on the detector's threshold tile
  // grid (TagDetector::DetectInRegions), so they see the whole frame's
  // binary image. Defaults true, 10, 0.5, 12 px, 1.0 m/s, 0.5 (true since
  // the grid alignment: before it, windows found a half-covered face the
  // whole frame does not, and a sloppy teacher's demonstration lost its last
  // placeLeftOf(4,1); docs/performance.md).
  //
  // A block at rest (tracked, slower than window_rest_speed_mps) keeps
  // only window_margin_px: its box is where it is, and it cannot leave it
  // before the hand has started it moving, which the lost-block recheck
  // below catches. A block seen last frame and not found in its window is
  // searched for again in the same frame, in a window reaching as far as
  // window_max_speed_mps could have taken it in one frame: the whole frame
  // would find it nowhere else under that speed (and it is usually under
  // the hand). Default 0.05 m/s.
  bool windowed_detection = true;
  double window_rest_speed_mps = 0.05;
  int full_frame_every = 10;
  double window_margin_fraction = 0.5;
  int window_margin_px = 12;
  double window_max_speed_mps = 1.0;
  double window_max_area_fraction = 0.5;
  // Quad decimation of the periodic whole-frame passes once the camera's
  // pose is held (they look for the table markers and for blocks not yet
  // seen; a block lost in its window is searched for at the detector's own
  // decimation). Default 1 (as the detector).
  double full_frame_quad_decimate = 1.0;
  // When the periodic pass is due and this camera found every block of the
  // layout in its window last frame, the whole frame can hold nothing new
  // but the table markers: they are searched in windows around their known
  // image boxes (the camera pose is re-estimated from them as after a
  // whole-frame pass) and the whole frame is not searched. Windows on the
  // tile grid see what the whole frame sees, so the markers' corners are
  // the same. false = the whole frame on every periodic pass. Default true.
  bool marker_windows = true;
  // A still window is not searched again: when a block at rest has the same
  // window as when it was last searched and no pixel of the window, averaged
  // over 4x4-pixel cells, has changed by more than still_window_max_change
  // gray levels since (the hand is not in it, nothing moved), the tags found
  // in it then are this frame's. What is unchanged would give the same
  // detections; the cells' average keeps the sensor noise (a few gray
  // levels a pixel, under one level averaged) well below the threshold,
  // while a tag edge moving by half a pixel changes its cells by 10-20.
  // false = every window searched every frame. Defaults true, 6.
  bool reuse_still_windows = true;
  double still_window_max_change = 6.0;
  bool Check(std::string* error) const;
};

// How one camera's tags were searched in one frame (`heed bench` counts them).
enum class TagSearch {
  kWindows,            // only in windows around the tracked blocks
  kWindowsAndMarkers,  // the periodic pass as windows: blocks and table markers
  kWindowsAndCoarse,   // windows plus a decimated whole-frame pass
  kWholeNoWindows,     // the whole frame: no pose held yet, no block seen yet, or windowing off
  kWholePeriodic,      // the whole frame: the periodic pass, some block not in view
  kWindowsAndLost,     // windows, then a wider window for a block seen last frame and not found
  kStillWindows,       // every window still: the tags found there before, no search
  kWholeWideWindows,   // the whole frame: the windows would have covered most of it
};
const char* TagSearchName(TagSearch search);
bool SearchedWholeFrame(TagSearch search);
inline constexpr int kTagSearchKinds = 8;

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
  // Whether a wider window was searched after the windows, because a
  // block seen last frame was not found in its window.
  std::array<bool, 2> lost_recheck{false, false};
  // How each camera's tags were searched this frame.
  std::array<TagSearch, 2> tag_search{TagSearch::kWholeNoWindows, TagSearch::kWholeNoWindows};
  // Whether each camera's table markers were searched this frame (the
  // whole frame or their windows): the camera pose was re-estimated.
  std::array<bool, 2> markers_searched{true, true};
  // Per camera: windows searched and windows whose earlier tags were reused
  // (reuse_still_windows).
  std::array<int, 2> windows_searched{0, 0};
  std::array<int, 2> windows_reused{0, 0};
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
  // Windowed detection's state. Per camera: frames since the last
  // whole-frame search, and the blocks whose tags it found last frame.
  std::array<int, 2> frames_since_full_{0, 0};
  std::array<std::vector<int>, 2> seen_blocks_;
  std::array<bool, 2> lost_recheck_{false, false};
  std::array<TagSearch, 2> tag_search_{TagSearch::kWholeNoWindows, TagSearch::kWholeNoWindows};
  std::array<bool, 2> markers_searched_{true, true};
  // The last marker search of camera c found fewer markers than a pose
  // needs while it had one (the camera may have been knocked and its
  // markers left their windows): the next frame is searched whole.
  std::array<bool, 2> markers_missed_{false, false};
  // When camera c's current move was first seen (-1: it is not moving).
  std::array<double, 2> moving_since_s_{-1, -1};
  std::array<int, 2> windows_searched_{0, 0};
  std::array<int, 2> windows_reused_{0, 0};
  // reuse_still_windows: per camera and block (layout order), the window
  // last searched for it, its 4x4-cell averaged pixels then and the tags
  // found in it; and this frame's averaged image.
  struct WindowMemory {
    bool valid = false;
    cv::Rect window;
    cv::Mat cells;
    std::vector<TagDetection> tags;
  };
  std::array<std::vector<WindowMemory>, 2> window_memory_;
  std::array<cv::Mat, 2> cells_;
  // Last frame's block observations per camera (warm starts of the block
  // estimator).
  std::array<std::vector<BlockObservation>, 2> last_observations_;
  // Block id of each block tag id.
  std::map<int, int> block_of_tag_;
  // Per block (layout order): when the tracker last had a measurement.
  std::vector<double> last_seen_t_s_;
  double last_t_s_ = 0;
  bool has_frame_ = false;

  // The windows to search in camera c at time t_s; false when the whole
  // frame is to be searched instead (see windowed_detection), with *why.
  // *blocks: the block index (layout order) of each window.
  bool BlockWindows(int camera, double t_s, std::vector<cv::Rect>* windows, std::vector<size_t>* blocks,
                    TagSearch* why) const;
  // Searches camera c's block windows, reusing the tags of those still
  // since they were last searched (reuse_still_windows), and the extra
  // windows (the markers'); fills the window counts.
  std::vector<TagDetection> SearchWindows(int camera, const cv::Mat& image,
                                          const std::vector<cv::Rect>& windows,
                                          const std::vector<size_t>& blocks,
                                          const std::vector<cv::Rect>& extra);
  // A tracked block slower than window_rest_speed_mps.
  bool AtRest(const TrackedBlock& b) const;
  // The margin of a window around `box` for something that may move:
  // window_margin_px plus window_margin_fraction of its larger side.
  int MovingMargin(const cv::Rect& box) const;
  // The window of block i in camera c at t_s: its box at its last
  // position joined with its box at the predicted one, the cube grown by
  // reach_m each way, plus margin_px. False when it projects nowhere.
  bool BlockWindow(int camera, size_t i, double t_s, double reach_m, int margin_px, cv::Rect* window) const;
  // Appends the image boxes of the table markers in camera c (the held
  // pose) to *windows.
  void AddMarkerWindows(int camera, std::vector<cv::Rect>* windows) const;
  // Whether camera c found every block of the layout last frame.
  bool SawEveryBlock(int camera) const;
  // This frame's tags in camera c, by the whole frame or in windows.
  std::vector<TagDetection> DetectTags(int camera, const cv::Mat& image, double t_s);
};

}  // namespace heed
