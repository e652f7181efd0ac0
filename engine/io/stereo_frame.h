#pragma once

#include <array>

#include <opencv2/core.hpp>

namespace heed {

// One synchronised pair of camera images, as every frame source delivers it.
struct StereoFrame {
  int index = 0;                        // frame number from the start of the stream
  std::array<double, 2> t_s{0.0, 0.0};  // capture time of each camera
  std::array<cv::Mat, 2> image;         // 8-bit BGR, camera 0 = left, 1 = right
  // Cameras that delivered no new image for this pair (a live camera that
  // stopped: unplugged, stalled; CameraSource). Its image[c] is then the
  // last one it did deliver, held, so every stage sees a still camera
  // rather than a half-empty pair, and its t_s[c] is when the grab was
  // tried, so the frame clock keeps running. A session stores such a frame
  // as a gap of that camera (docs/session-format.md).
  std::array<bool, 2> missing{false, false};
};

}  // namespace heed
