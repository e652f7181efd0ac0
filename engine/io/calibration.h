#pragma once

#include <string>

#include "engine/core/camera_model.h"
#include "engine/core/status.h"

namespace heed {

struct CalibrationLoadResult {
  Status status;
  CameraIntrinsics intrinsics;  // valid only when status.ok()
};

// Reads one camera's intrinsics from the YAML (or XML/JSON) file that
// OpenCV's calibration tools write (opencv_interactive-calibration, the
// calibration.cpp sample): `camera_matrix` (3x3), `distortion_coefficients`
// (1x4, 1x5 or more; only k1, k2, p1, p2, k3 are used, and a model with
// further non-zero terms is refused), `image_width`, `image_height`.
// Every failure names the file and the field.
CalibrationLoadResult LoadCalibrationFile(const std::string& path);

}  // namespace heed
