#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "engine/perception/world_state.h"

namespace heed {

struct StaleGapBridgeOptions {
  // How many frames the bridge holds back. A block hidden for fewer frames
  // than this and seen again gets its hidden frames filled in. Default 60
  // (2 s at 30 fps): a fast lift or set-down under the hand, with motion
  // blur on the tags, hides a block for up to about a second.
  int lag_frames = 60;
  // A gap is filled only when the block moved at least this far across it
  // (metres, default 0.005); otherwise the frozen position is as good.
  double min_gap_motion_m = 0.005;
  bool Check(std::string* error) const;
};

// A fixed-lag smoother for the tracker's stale gaps. The hand hides a block
// while it grasps, lifts or sets it down quickly, and motion blur hides its
// tags; the tracker then holds the last position (stale) and the block
// reappears where the motion took it. Recognition judges motion from the
// track, so a lift that happened while the block was hidden would be lost.
// The bridge delays the world states by lag_frames and, when a block is
// seen again within that window, replaces its frozen positions in the gap
// with a straight line between the sightings on either side (marked
// interpolated). Deterministic; needs only the frames seen so far.
class StaleGapBridge {
 public:
  explicit StaleGapBridge(StaleGapBridgeOptions options = {});

  // Takes the newest world state; returns the one lag_frames older (with
  // its gaps bridged) once the window is full.
  std::optional<WorldState> Push(const WorldState& state);
  // Ends the stream: the states still held, oldest first.
  std::vector<WorldState> Flush();

 private:
  void BridgeGapsEndingAtNewest();

  StaleGapBridgeOptions options_;
  std::deque<WorldState> window_;
};

}  // namespace heed
