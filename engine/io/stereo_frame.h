#pragma once

#include <array>

#include <opencv2/core.hpp>

namespace heed {

// One synchronised pair of camera images, as every frame source delivers it.
struct StereoFrame {
  int index = 0;  // frame number from the start of the stream
  std::array<double, 2> t_s{0.0, 0.0};  // capture time of each camera
  std::array<cv::Mat, 2> image;  // 8-bit BGR, camera 0 = left, 1 = right
};

}  // namespace heed
