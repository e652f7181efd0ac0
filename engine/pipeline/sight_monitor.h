#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/io/stereo_frame.h"
#include "engine/perception/desk_layout.h"
#include "engine/perception/world_state.h"

namespace heed {

struct SightMonitorOptions {
  // A camera without a table pose (its view of the table markers) for this
  // long is reported: shorter losses are a hand passing over the markers,
  // which a demonstration has all the time (s, default 2.0).
  double lost_s = 2.0;

  bool Check(std::string* error) const;
};

// Watches what perception could see, so that `heed track`, `heed recognize`
// and the teaching station say so when it cannot see, instead of returning
// an empty result as if nothing happened:
//   - a calibration whose image size is not the frames' (the intrinsics of
//     another camera or resolution: every pose from it is wrong);
//   - neither camera with a table pose for lost_s (nothing is tracked);
//   - one camera without a table pose for lost_s while the other has one
//     (blocks are tracked from one camera: no fusion of two lines, paper
//     section II-B, and a single camera's depth);
//   - a camera knocked to a new pose ("left camera moved at 6.40 s,
//     re-registered at 6.93 s"), or one that never settled;
//   - at the end, nothing tracked at all (no table pose in any frame, or no
//     block's tag ever seen).
// Each warning is returned once, when it starts (and a line when a lost
// pose comes back), and kept for the recognition's JSON. Not thread-safe.
class SightMonitor {
 public:
  explicit SightMonitor(const DeskLayout& layout, SightMonitorOptions options = {});

  // Takes a frame and what perception made of it; returns the new lines.
  std::vector<std::string> Update(const StereoFrame& frame, const WorldState& world);
  // Ends the stream: returns the lines only the whole run shows ("nothing
  // could be tracked").
  std::vector<std::string> Finish();

  // Every warning so far (not the "comes back" lines), in order.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // True when the run tracked nothing: no frame, no table pose in any
  // frame, or no block ever seen. Valid after Finish().
  bool nothing_tracked() const { return nothing_tracked_; }

 private:
  void Warn(const std::string& line, std::vector<std::string>* out);

  DeskLayout layout_;
  SightMonitorOptions options_;
  int frames_ = 0;
  int frames_with_pose_ = 0;
  bool any_block_seen_ = false;
  std::array<bool, 2> size_checked_{false, false};
  // Since when camera c (index 2: both) has had no table pose (-1: it has
  // one), and whether that loss was reported.
  std::array<int, 3> lost_frame_{-1, -1, -1};
  std::array<double, 3> lost_t_s_{0, 0, 0};
  std::array<bool, 3> reported_{false, false, false};
  std::vector<std::string> warnings_;
  bool nothing_tracked_ = false;
  // Since when camera c has been moving without re-registration (-1: not).
  std::array<double, 2> moving_since_s_{-1, -1};
};

}  // namespace heed
