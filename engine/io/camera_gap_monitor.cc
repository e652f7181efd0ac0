#include "engine/io/camera_gap_monitor.h"

#include <cmath>
#include <cstdio>

namespace heed {
namespace {

const char* CameraName(int c) { return c == 0 ? "left" : "right"; }

}  // namespace

std::vector<std::string> CameraGapMonitor::Update(const StereoFrame& frame) {
  std::vector<std::string> lines;
  if (frame.missing[0] || frame.missing[1]) ++gap_frames_;
  if (std::abs(frame.t_s[0] - frame.t_s[1]) > max_pair_skew_s_) ++unsynced_frames_;
  for (int c = 0; c < 2; ++c) {
    if (frame.missing[c] && gap_start_[c] < 0) {
      gap_start_[c] = frame.index;
      gap_start_t_[c] = frame.t_s[1 - c];
      lines.push_back(std::string(CameraName(c)) + " camera stopped delivering at frame " +
                      std::to_string(frame.index) + " (recording goes on with the " + CameraName(1 - c) +
                      " camera)");
    } else if (!frame.missing[c] && gap_start_[c] >= 0) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.2f", frame.t_s[1 - c] - gap_start_t_[c]);
      lines.push_back(std::string(CameraName(c)) + " camera delivers again at frame " +
                      std::to_string(frame.index) + " (a gap of " +
                      std::to_string(frame.index - gap_start_[c]) + " frames, " + seconds + " s)");
      gap_start_[c] = -1;
    }
  }
  return lines;
}

std::string CameraGapMonitor::Summary() const {
  std::string out;
  for (int c = 0; c < 2; ++c) {
    if (gap_start_[c] < 0) continue;
    if (!out.empty()) out += "; ";
    out += std::string(CameraName(c)) + " camera: no frames since frame " + std::to_string(gap_start_[c]);
  }
  return out;
}

}  // namespace heed
