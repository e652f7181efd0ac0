#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/io/stereo_frame.h"

namespace heed {

// Watches the frames of a live source for a camera that stops delivering
// and starts again (StereoFrame::missing), and for pairs whose two capture
// times are too far apart, so `heed record` and the teaching station report
// them in their log and status bar as they happen. Not thread-safe.
class CameraGapMonitor {
 public:
  // Pairs whose cameras' times differ by more than `max_pair_skew_s` are
  // counted as unsynced (the session's `unsynced` flag uses the same bound,
  // SessionWriterOptions::max_pair_skew_s).
  explicit CameraGapMonitor(double max_pair_skew_s = 0.02) : max_pair_skew_s_(max_pair_skew_s) {}

  // Takes the next frame; returns one line per change, e.g.
  // "right camera stopped delivering at frame 41 (recording goes on with
  // the left camera)" or "right camera delivers again at frame 60 (a gap
  // of 19 frames, 0.63 s)".
  std::vector<std::string> Update(const StereoFrame& frame);

  // True while camera c delivers nothing.
  bool stopped(int c) const { return gap_start_[c] >= 0; }
  // The frame camera c's current gap began at (-1 when it delivers).
  int gap_start(int c) const { return gap_start_[c]; }
  // Frames seen with a camera missing / unsynced, so far.
  int gap_frames() const { return gap_frames_; }
  int unsynced_frames() const { return unsynced_frames_; }
  // One line for a status bar: "" while both cameras deliver, else
  // "right camera: no frames since frame 41".
  std::string Summary() const;

 private:
  double max_pair_skew_s_;
  std::array<int, 2> gap_start_{-1, -1};
  std::array<double, 2> gap_start_t_{0, 0};
  int gap_frames_ = 0;
  int unsynced_frames_ = 0;
};

}  // namespace heed
