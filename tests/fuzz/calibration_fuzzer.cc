// libFuzzer target: the calibration reader (engine/io/calibration.cc), which
// reads OpenCV FileStorage files (YAML, XML or JSON; OpenCV tells them apart
// by their first bytes, so the scratch file has no extension).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/io/calibration.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static heed::fuzz::ScratchDir dir;
  const std::string path = dir.path() + "/calibration";
  heed::fuzz::WriteFileOrDie(path, data, size);
  const heed::CalibrationLoadResult r = heed::LoadCalibrationFile(path);
  heed::fuzz::RequireMessageOnError(r.status, "LoadCalibrationFile");
  if (r.status.ok()) {
    // What it accepts is usable: a positive image size and focal lengths.
    const heed::CameraIntrinsics& in = r.intrinsics;
    if (in.width_px <= 0 || in.height_px <= 0 || !(in.fx > 0) || !(in.fy > 0) || !std::isfinite(in.fx) ||
        !std::isfinite(in.fy)) {
      std::fprintf(stderr, "LoadCalibrationFile accepted unusable intrinsics\n");
      std::abort();
    }
  }
  return 0;
}
