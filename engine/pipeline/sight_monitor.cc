#include "engine/pipeline/sight_monitor.h"

#include <cmath>
#include <cstdio>

#include "engine/core/options_check.h"

namespace heed {

namespace {

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

}  // namespace

bool SightMonitorOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (!(std::isfinite(lost_s) && lost_s > 0)) {
    *error = "lost_s must be a positive number of seconds";
    return false;
  }
  return true;
}

SightMonitor::SightMonitor(const DeskLayout& layout, SightMonitorOptions options)
    : layout_(layout), options_(options) {
  CheckOptionsOrThrow(options_, "SightMonitor");
}

void SightMonitor::Warn(const std::string& line, std::vector<std::string>* out) {
  warnings_.push_back(line);
  out->push_back(line);
}

std::vector<std::string> SightMonitor::Update(const StereoFrame& frame, const WorldState& world) {
  std::vector<std::string> out;
  ++frames_;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& image = frame.image[c];
    if (size_checked_[c] || frame.missing[c] || image.empty()) continue;
    size_checked_[c] = true;
    const CameraIntrinsics& in = layout_.intrinsics[c];
    if (in.width_px > 0 && in.height_px > 0 && (image.cols != in.width_px || image.rows != in.height_px)) {
      Warn(layout_.camera_names[c] + " camera: its frames are " + std::to_string(image.cols) + "x" +
               std::to_string(image.rows) + " but its calibration is for " + std::to_string(in.width_px) +
               "x" + std::to_string(in.height_px) +
               " (image_width, image_height): the calibration of another camera or resolution does not fit, "
               "so every position from this camera is wrong",
           &out);
    }
  }
  const bool any_pose = world.camera_pose_valid[0] || world.camera_pose_valid[1];
  if (any_pose) ++frames_with_pose_;
  for (const TrackedBlock& b : world.blocks) any_block_seen_ = any_block_seen_ || b.seen_by > 0;
  // Slot 2 is "neither camera"; slots 0 and 1 are one camera lost while the
  // other sees the table (with neither, slot 2 says it once).
  const std::array<bool, 3> lost{!world.camera_pose_valid[0] && any_pose,
                                 !world.camera_pose_valid[1] && any_pose, !any_pose};
  for (int k = 0; k < 3; ++k) {
    const std::string who = k == 2 ? "neither camera" : layout_.camera_names[k] + " camera";
    if (!lost[k]) {
      if (lost_frame_[k] >= 0 && reported_[k]) {
        out.push_back(who + ": table pose again at frame " + std::to_string(world.frame) + " after " +
                      Seconds(world.t_s - lost_t_s_[k]));
      }
      lost_frame_[k] = -1;
      reported_[k] = false;
      continue;
    }
    if (lost_frame_[k] < 0) {
      lost_frame_[k] = world.frame;
      lost_t_s_[k] = world.t_s;
    }
    if (!reported_[k] && world.t_s - lost_t_s_[k] >= options_.lost_s - 1e-9) {
      reported_[k] = true;
      if (k == 2) {
        Warn("no table pose since frame " + std::to_string(lost_frame_[k]) + " (" +
                 Seconds(world.t_s - lost_t_s_[k]) +
                 "): neither camera sees the table markers, so no block is tracked",
             &out);
      } else {
        Warn(who + ": no table pose since frame " + std::to_string(lost_frame_[k]) + " (" +
                 Seconds(world.t_s - lost_t_s_[k]) +
                 "): it sees no table marker, so it is dropped from fusion and "
                 "blocks are tracked from the " +
                 layout_.camera_names[1 - k] + " camera alone",
             &out);
      }
    }
  }
  // A knocked camera: reported when it is re-registered at its new pose
  // (perception leaves its observations out meanwhile).
  char buf[200];
  for (int c = 0; c < 2; ++c) {
    if (world.camera_moving[c] && moving_since_s_[c] < 0) moving_since_s_[c] = world.t_s;
    if (!world.camera_reregistered[c]) continue;
    std::snprintf(buf, sizeof(buf), "%s camera moved at %.2f s, re-registered at %.2f s",
                  layout_.camera_names[c].c_str(), world.camera_moved_at_s[c], world.t_s);
    Warn(buf, &out);
    moving_since_s_[c] = -1;
  }
  return out;
}

std::vector<std::string> SightMonitor::Finish() {
  std::vector<std::string> out;
  for (int c = 0; c < 2; ++c) {
    if (moving_since_s_[c] < 0) continue;
    char buf[200];
    std::snprintf(
        buf, sizeof(buf),
        "%s camera moved at %.2f s and was not re-registered: its markers never settled at a new pose",
        layout_.camera_names[c].c_str(), moving_since_s_[c]);
    Warn(buf, &out);
  }
  nothing_tracked_ = frames_ == 0 || frames_with_pose_ == 0 || !any_block_seen_;
  if (frames_ == 0) {
    Warn("nothing could be tracked: the source gave no frames", &out);
  } else if (frames_with_pose_ == 0) {
    Warn("nothing could be tracked: neither camera saw the table markers in any of the " +
             std::to_string(frames_) +
             " frames (check the layout's marker ids and sizes, the calibration and the view)",
         &out);
  } else if (!any_block_seen_) {
    Warn("nothing could be tracked: no block's tag was seen in any of the " + std::to_string(frames_) +
             " frames (check the layout's block tag ids)",
         &out);
  }
  return out;
}

}  // namespace heed
