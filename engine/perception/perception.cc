#include "engine/perception/perception.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/cpu_clock.h"
#include "engine/core/options_check.h"

namespace heed {

bool PerceptionOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  std::string inner;
  if (!detector.Check(&inner)) return *error = "detector." + inner, false;
  if (!registration.Check(&inner)) return *error = "registration." + inner, false;
  if (!block.Check(&inner)) return *error = "block." + inner, false;
  if (!fusion.Check(&inner)) return *error = "fusion." + inner, false;
  if (!tracker.Check(&inner)) return *error = "tracker." + inner, false;
  if (!(max_ray_gap_m > 0)) return *error = "max_ray_gap_m must be positive", false;
  if (full_frame_every < 1) return *error = "full_frame_every must be >= 1", false;
  if (!(full_frame_quad_decimate >= 1)) return *error = "full_frame_quad_decimate must be >= 1", false;
  if (!(window_margin_fraction >= 0)) return *error = "window_margin_fraction must be >= 0", false;
  if (window_margin_px < 0) return *error = "window_margin_px must be >= 0", false;
  if (!(window_max_speed_mps >= 0)) return *error = "window_max_speed_mps must be >= 0", false;
  if (!(window_rest_speed_mps >= 0)) return *error = "window_rest_speed_mps must be >= 0", false;
  if (!(still_window_max_change >= 0)) return *error = "still_window_max_change must be >= 0", false;
  if (!(window_max_area_fraction > 0 && window_max_area_fraction <= 1)) {
    return *error = "window_max_area_fraction must be in (0, 1]", false;
  }
  return true;
}

namespace {

// Adds to *found the tags of `more` whose id it does not hold yet (a tag
// found by two searches keeps *found's reading), sorted by id.
void AddNewTags(std::vector<TagDetection> more, std::vector<TagDetection>* found) {
  for (TagDetection& d : more) {
    if (std::none_of(found->begin(), found->end(), [&](const TagDetection& w) { return w.id == d.id; })) {
      found->push_back(std::move(d));
    }
  }
  std::sort(found->begin(), found->end(),
            [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
}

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
    for (const BlockTag& tag : block.tags) block_of_tag_[tag.tag] = block.id;
  }
  last_seen_t_s_.assign(layout_.blocks.size(), 0.0);
  if (options_.parallel_cameras) right_worker_ = std::make_unique<WorkerThread>();
}

Perception::~Perception() = default;

std::optional<Rigid3d> Perception::camera_from_world(int camera) const {
  if (!registrations_[camera].valid()) return std::nullopt;
  return registrations_[camera].camera_from_world();
}

const char* TagSearchName(TagSearch search) {
  switch (search) {
    case TagSearch::kWindows:
      return "windows";
    case TagSearch::kWindowsAndMarkers:
      return "windows_and_markers";
    case TagSearch::kWindowsAndCoarse:
      return "windows_and_coarse";
    case TagSearch::kWholeNoWindows:
      return "whole_no_windows";
    case TagSearch::kWholePeriodic:
      return "whole_periodic";
    case TagSearch::kWindowsAndLost:
      return "windows_and_lost";
    case TagSearch::kStillWindows:
      return "still_windows";
    case TagSearch::kWholeWideWindows:
      return "whole_wide_windows";
  }
  return "unknown";
}

bool SearchedWholeFrame(TagSearch search) {
  return search == TagSearch::kWholeNoWindows || search == TagSearch::kWholePeriodic ||
         search == TagSearch::kWholeWideWindows;
}

bool Perception::AtRest(const TrackedBlock& b) const {
  return !b.stale && b.velocity_mps.norm() < options_.window_rest_speed_mps;
}

int Perception::MovingMargin(const cv::Rect& box) const {
  return options_.window_margin_px +
         static_cast<int>(options_.window_margin_fraction * std::max(box.width, box.height));
}

bool Perception::BlockWindow(int c, size_t i, double t_s, double reach_m, int margin_px,
                             cv::Rect* window) const {
  const TrackedBlock& b = tracker_.blocks()[i];
  const cv::Rect& last_rect = b.image_rect[c];
  if (!b.ever_seen || last_rect.area() <= 0) return false;
  const double dt = std::max(0.0, t_s - last_t_s_);
  cv::Rect rect = last_rect;
  cv::Rect predicted;
  std::vector<cv::Point2f> hull;
  if (BlockImageRegion(layout_.intrinsics[c], registrations_[c].camera_from_world(),
                       b.position_in_world + b.velocity_mps * dt, b.size_m + 2 * reach_m, &hull,
                       &predicted)) {
    rect |= predicted;
  }
  *window = cv::Rect(rect.x - margin_px, rect.y - margin_px, rect.width + 2 * margin_px,
                     rect.height + 2 * margin_px);
  return true;
}

bool Perception::BlockWindows(int c, double t_s, std::vector<cv::Rect>* windows,
                              std::vector<size_t>* window_blocks, TagSearch* why) const {
  windows->clear();
  window_blocks->clear();
  *why = TagSearch::kWholeNoWindows;
  if (!options_.windowed_detection || !registrations_[c].valid() || !has_frame_) return false;
  const CameraIntrinsics& intrinsics = layout_.intrinsics[c];
  const double dt = std::max(0.0, t_s - last_t_s_);
  const std::vector<TrackedBlock>& blocks = tracker_.blocks();
  double area = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const TrackedBlock& b = blocks[i];
    // Where the block may be now: moved by its velocity for one frame (the
    // tracker zeroes the velocity of an unseen block), give or take half of
    // that (the hand speeds up and stops), or anywhere it could have been
    // carried since it was last seen.
    const double unseen_s = std::max(0.0, t_s - last_seen_t_s_[i]);
    const double reach_m =
        b.stale ? options_.window_max_speed_mps * unseen_s : 0.5 * b.velocity_mps.norm() * dt;
    const int margin = AtRest(b) ? options_.window_margin_px : MovingMargin(b.image_rect[c]);
    cv::Rect window;
    if (!BlockWindow(c, i, t_s, reach_m, margin, &window)) continue;
    windows->push_back(window);
    window_blocks->push_back(i);
    area += static_cast<double>(window.area());
  }
  if (windows->empty()) return false;
  // Windows that cover much of the image cost as much as the whole frame
  // (and the merged windows can miss nothing then).
  const double image_area = static_cast<double>(intrinsics.width_px) * intrinsics.height_px;
  if (area > options_.window_max_area_fraction * image_area) {
    *why = TagSearch::kWholeWideWindows;
    return false;
  }
  *why = TagSearch::kWindows;
  return true;
}

void Perception::AddMarkerWindows(int c, std::vector<cv::Rect>* windows) const {
  const Rigid3d& camera_from_world = registrations_[c].camera_from_world();
  std::vector<cv::Point2f> hull;
  for (const TableMarker& marker : layout_.markers) {
    // The box of a cube of the marker's edge centred on it holds the flat
    // square whatever the view; the margin is the blocks' (blur, corners).
    cv::Rect box;
    const Eigen::Vector3d center(marker.center_on_table.x(), marker.center_on_table.y(), 0.0);
    if (!BlockImageRegion(layout_.intrinsics[c], camera_from_world, center, marker.size_m, &hull, &box))
      continue;
    const int margin = MovingMargin(box);
    windows->emplace_back(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin);
  }
}

bool Perception::SawEveryBlock(int c) const {
  for (const BlockLayout& block : layout_.blocks) {
    if (std::find(seen_blocks_[c].begin(), seen_blocks_[c].end(), block.id) == seen_blocks_[c].end())
      return false;
  }
  return true;
}

namespace {

constexpr int kCellPx = 4;

// The cells (kCellPx squares) that cover `window`, clipped to the image.
cv::Rect CellsOf(const cv::Rect& window, const cv::Size& cells_size) {
  const int x0 = window.x / kCellPx, y0 = window.y / kCellPx;
  const int x1 = (window.br().x + kCellPx - 1) / kCellPx, y1 = (window.br().y + kCellPx - 1) / kCellPx;
  return cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, cells_size.width, cells_size.height);
}

bool Inside(const cv::Rect& window, const Eigen::Vector2d& p) {
  return p.x() >= window.x && p.y() >= window.y && p.x() < window.br().x && p.y() < window.br().y;
}

}  // namespace

std::vector<TagDetection> Perception::SearchWindows(int c, const cv::Mat& image,
                                                    const std::vector<cv::Rect>& windows,
                                                    const std::vector<size_t>& window_blocks,
                                                    const std::vector<cv::Rect>& extra) {
  std::vector<cv::Rect> search = extra;
  std::vector<TagDetection> reused;
  std::vector<size_t> searched_blocks;
  windows_reused_[c] = 0;
  std::vector<WindowMemory>& memory = window_memory_[c];
  if (memory.size() != layout_.blocks.size()) memory.assign(layout_.blocks.size(), WindowMemory{});
  if (options_.reuse_still_windows) {
    cv::resize(image, cells_[c], cv::Size(image.cols / kCellPx, image.rows / kCellPx), 0, 0, cv::INTER_AREA);
  }
  for (size_t k = 0; k < windows.size(); ++k) {
    const size_t i = window_blocks[k];
    const TrackedBlock& b = tracker_.blocks()[i];
    WindowMemory& m = memory[i];
    if (options_.reuse_still_windows && AtRest(b) && m.valid && m.window == windows[k]) {
      const cv::Mat now = cells_[c](CellsOf(windows[k], cells_[c].size()));
      if (now.size() == m.cells.size() &&
          cv::norm(now, m.cells, cv::NORM_INF) <= options_.still_window_max_change) {
        reused.insert(reused.end(), m.tags.begin(), m.tags.end());
        ++windows_reused_[c];
        continue;
      }
    }
    search.push_back(windows[k]);
    searched_blocks.push_back(k);
  }
  windows_searched_[c] = static_cast<int>(search.size());
  std::vector<TagDetection> found;
  if (!search.empty()) found = detectors_[c]->DetectInRegions(image, search);
  if (options_.reuse_still_windows) {
    // Remember each searched block window: its cells now and its tags.
    for (size_t k : searched_blocks) {
      WindowMemory& m = memory[window_blocks[k]];
      m.valid = true;
      m.window = windows[k];
      m.cells = cells_[c](CellsOf(windows[k], cells_[c].size())).clone();
      m.tags.clear();
      for (const TagDetection& d : found) {
        if (Inside(m.window, d.center_px)) m.tags.push_back(d);
      }
    }
  }
  // A tag both reused and found (overlapping windows) keeps the new reading.
  AddNewTags(std::move(reused), &found);
  return found;
}

std::vector<TagDetection> Perception::DetectTags(int c, const cv::Mat& image, double t_s) {
  // Runs on camera c's thread: touches only camera c's state (the tracker
  // and the layout are read, not written, until both cameras are done).
  std::vector<cv::Rect> windows, marker_windows;
  std::vector<size_t> window_blocks;
  std::vector<TagDetection> found;
  TagSearch search = TagSearch::kWindows;
  bool full = !BlockWindows(c, t_s, &windows, &window_blocks, &search);
  // The periodic pass, for the table markers (the pose re-estimated) and
  // blocks not yet seen. When this camera found every block last frame,
  // only the markers can be new: their windows are searched with the
  // blocks' (marker_windows). Otherwise the whole frame, or with
  // full_frame_quad_decimate above 1 the windows plus a decimated whole
  // frame (the block tags are too small for it).
  // A camera that was knocked is searched whole every frame until it is
  // re-registered: its markers and blocks are not where the held pose
  // puts their windows.
  if (!full && (registrations_[c].moving() || markers_missed_[c])) {
    full = true;
    search = TagSearch::kWholePeriodic;
  }
  const bool periodic = options_.windowed_detection && frames_since_full_[c] + 1 >= options_.full_frame_every;
  const bool marker_pass = periodic && !full && options_.marker_windows && SawEveryBlock(c);
  const bool decimated_pass = periodic && !full && !marker_pass &&
                              options_.full_frame_quad_decimate > detectors_[c]->options().quad_decimate;
  if (periodic && !marker_pass && !decimated_pass && !full) {
    full = true;
    search = TagSearch::kWholePeriodic;
  }
  if (marker_pass) {
    AddMarkerWindows(c, &marker_windows);
    search = TagSearch::kWindowsAndMarkers;
  }
  lost_recheck_[c] = false;
  windows_searched_[c] = windows_reused_[c] = 0;
  if (!full) {
    found = SearchWindows(c, image, windows, window_blocks, marker_windows);
    if (windows_searched_[c] == 0) search = TagSearch::kStillWindows;
    // A block this camera saw last frame and not now may have left its
    // window, or the hand covers it: it is searched for at once in a window
    // reaching as far as it could have gone in one frame, so that a fast
    // lowering is not seen only at the next whole-frame pass (a fast
    // lowering's moveDown was lost that way when nothing searched for it).
    const double dt = std::max(0.0, t_s - last_t_s_);
    std::vector<cv::Rect> lost_windows;
    for (int id : seen_blocks_[c]) {
      const bool still = std::any_of(found.begin(), found.end(), [&](const TagDetection& d) {
        const auto it = block_of_tag_.find(d.id);
        return it != block_of_tag_.end() && it->second == id;
      });
      if (still) continue;
      for (size_t i = 0; i < layout_.blocks.size(); ++i) {
        if (layout_.blocks[i].id != id) continue;
        const int margin = MovingMargin(tracker_.blocks()[i].image_rect[c]);
        cv::Rect window;
        if (BlockWindow(c, i, t_s, options_.window_max_speed_mps * dt, margin, &window))
          lost_windows.push_back(window);
      }
    }
    if (!lost_windows.empty()) {
      lost_recheck_[c] = true;
      search = TagSearch::kWindowsAndLost;
      // A tag found by both searches keeps the first window's reading.
      AddNewTags(detectors_[c]->DetectInRegions(image, lost_windows), &found);
    }
  }
  markers_searched_[c] = full || marker_pass;
  if (full) {
    frames_since_full_[c] = 0;
    found = detectors_[c]->Detect(image);
    // The windows' memory is of searches that may have missed what the
    // whole frame found: each window is searched afresh next time.
    for (WindowMemory& m : window_memory_[c]) m.valid = false;
  } else if (marker_pass) {
    frames_since_full_[c] = 0;
  } else if (decimated_pass) {
    frames_since_full_[c] = 0;
    markers_searched_[c] = true;
    search = TagSearch::kWindowsAndCoarse;
    // A tag found by both keeps the windows' full-resolution corners.
    AddNewTags(detectors_[c]->Detect(image, options_.full_frame_quad_decimate), &found);
  } else {
    ++frames_since_full_[c];
  }
  tag_search_[c] = search;
  seen_blocks_[c].clear();
  for (const TagDetection& d : found) {
    const auto it = block_of_tag_.find(d.id);
    if (it != block_of_tag_.end() &&
        std::find(seen_blocks_[c].begin(), seen_blocks_[c].end(), it->second) == seen_blocks_[c].end()) {
      seen_blocks_[c].push_back(it->second);
    }
  }
  return found;
}

WorldState Perception::Process(const StereoFrame& frame) {
  PerceptionDiagnostics diag;
  // One detector per camera, each on its own thread.
  if (options_.parallel_cameras) {
    right_worker_->Post([&] {
      const double start_s = ThreadCpuSeconds();
      diag.detections[1] = DetectTags(1, frame.image[1], frame.t_s[0]);
      diag.detection_cpu_s[1] = ThreadCpuSeconds() - start_s;
    });
    std::exception_ptr failure;
    try {
      const double start_s = ThreadCpuSeconds();
      diag.detections[0] = DetectTags(0, frame.image[0], frame.t_s[0]);
      diag.detection_cpu_s[0] = ThreadCpuSeconds() - start_s;
    } catch (...) {
      failure = std::current_exception();
    }
    right_worker_->Wait();  // rethrows the right camera's failure
    if (failure) std::rethrow_exception(failure);
  } else {
    for (int c = 0; c < 2; ++c) {
      const double start_s = ThreadCpuSeconds();
      diag.detections[c] = DetectTags(c, frame.image[c], frame.t_s[0]);
      diag.detection_cpu_s[c] = ThreadCpuSeconds() - start_s;
    }
  }
  const double pose_start_s = ThreadCpuSeconds();

  std::array<std::optional<Rigid3d>, 2> poses;
  std::array<bool, 2> moving_now{false, false};
  std::array<bool, 2> reregistered{false, false};
  std::array<double, 2> moved_at_s{0, 0};
  for (int c = 0; c < 2; ++c) {
    diag.tag_search[c] = tag_search_[c];
    diag.full_frame[c] = SearchedWholeFrame(tag_search_[c]);
    diag.lost_recheck[c] = lost_recheck_[c];
    diag.markers_searched[c] = markers_searched_[c];
    diag.windows_searched[c] = windows_searched_[c];
    diag.windows_reused[c] = windows_reused_[c];
  }
  for (int c = 0; c < 2; ++c) {
    // The blocks' windows hold no table markers: the held pose stays (the
    // cameras are static) until the next pass that searched the markers
    // re-checks it.
    if (diag.markers_searched[c]) {
      diag.registration[c] = registrations_[c].Update(diag.detections[c]);
      int markers = 0;
      for (const TableMarker& m : layout_.markers) {
        for (const TagDetection& d : diag.detections[c]) markers += d.id == m.tag ? 1 : 0;
      }
      markers_missed_[c] = registrations_[c].valid() && markers < options_.registration.min_markers;
    }
    // A knocked camera (its markers disagree with its held pose) measures
    // nothing until it is re-registered: through the held pose every block
    // it sees would seem to have moved.
    const bool moving = registrations_[c].moving();
    if (moving && moving_since_s_[c] < 0) moving_since_s_[c] = frame.t_s[c];
    moving_now[c] = moving;
    if (registrations_[c].relocated() && diag.markers_searched[c]) {
      reregistered[c] = true;
      moved_at_s[c] = moving_since_s_[c] >= 0 ? moving_since_s_[c] : frame.t_s[c];
      moving_since_s_[c] = -1;
    }
    poses[c] = camera_from_world(c);
    // A camera that delivered no new image this frame (a dropped frame,
    // StereoFrame::missing) adds no observation: its held image is old.
    if (poses[c] && !moving && !frame.missing[c])
      diag.observations[c] = estimator_.Estimate(c, *poses[c], diag.detections[c], last_observations_[c]);
    last_observations_[c] = diag.observations[c];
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
  for (size_t i = 0; i < tracker_.blocks().size(); ++i) {
    if (!tracker_.blocks()[i].stale) last_seen_t_s_[i] = frame.t_s[0];
  }
  last_t_s_ = frame.t_s[0];
  has_frame_ = true;
  diag.tracking_cpu_s = ThreadCpuSeconds() - tracking_start_s;

  WorldState state;
  state.frame = frame.index;
  state.t_s = frame.t_s[0];
  for (int c = 0; c < 2; ++c) state.camera_pose_valid[c] = poses[c].has_value();
  state.camera_moving = moving_now;
  state.camera_reregistered = reregistered;
  state.camera_moved_at_s = moved_at_s;
  state.blocks = tracker_.blocks();
  diagnostics_ = std::move(diag);
  return state;
}

}  // namespace heed
