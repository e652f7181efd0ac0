// libFuzzer target: the desk layout reader (engine/perception/desk_layout.cc).

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/perception/desk_layout.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Intrinsics come from calibration files, not the layout; any valid pair.
  std::array<heed::CameraIntrinsics, 2> intrinsics;
  for (heed::CameraIntrinsics& in : intrinsics) {
    in.width_px = 640;
    in.height_px = 480;
    in.fx = in.fy = 500;
    in.cx = 320;
    in.cy = 240;
  }
  const std::string text(reinterpret_cast<const char*>(data), size);
  const heed::DeskLayoutLoadResult r = heed::ParseDeskLayout(text, "fuzz.json", intrinsics);
  heed::fuzz::RequireMessageOnError(r.status, "ParseDeskLayout");
  if (r.status.ok()) {
    // What the reader accepts must pass its own validation.
    const heed::Status v = r.layout.Validate();
    if (!v.ok()) {
      std::fprintf(stderr, "ParseDeskLayout accepted a layout Validate refuses: %s\n", v.message().c_str());
      std::abort();
    }
  }
  return 0;
}
