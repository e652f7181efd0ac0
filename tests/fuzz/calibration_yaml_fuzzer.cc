// libFuzzer target: the calibration reader (engine/io/calibration.cc) on
// YAML and JSON text, with nesting. OpenCV's YAML/JSON parsers recurse per
// level of nesting, so a deep enough file overflowed the stack; the reader
// bounds the depth before OpenCV sees the text. A mutation of a few bytes
// rarely builds 50,000 levels, so an input may ask for them:
//
//   PREFIX \0 UNIT \0 C E SUFFIX     the file PREFIX + UNIT x N + SUFFIX,
//                                      N = C << (E % 16) copies (bytes C, E),
//                                      at most 128 KiB of them
//
// (a calibration file has no NUL byte, so the separators cannot be part of
// one). Without two NULs the input is the file itself. Either way a file
// that does not start with '%' gets OpenCV's YAML header, so the YAML
// parser (not the XML one, calibration_fuzzer's) is the one exercised.
// The checks: no crash or hang, a refusal has a message, and what is
// accepted is usable (as calibration_fuzzer).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/io/calibration.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

std::string FileOf(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  std::string text = in;
  const size_t a = in.find('\0');
  const size_t b = a == std::string::npos ? std::string::npos : in.find('\0', a + 1);
  if (b != std::string::npos && b + 3 <= in.size()) {
    const std::string unit = in.substr(a + 1, b - a - 1);
    // A scale, not a count: most mutations keep a few copies, and a few
    // ask for tens of thousands. At most 128 KiB of repeats: deep enough to
    // overflow an unbounded parser (50,000 levels did), small enough for
    // many runs a second.
    const size_t count = static_cast<size_t>(static_cast<uint8_t>(in[b + 1]))
                         << (static_cast<uint8_t>(in[b + 2]) % 16);
    const size_t copies = unit.empty() ? 0 : std::min(count, (size_t{128} << 10) / unit.size());
    text = in.substr(0, a);
    text.reserve(text.size() + copies * unit.size() + in.size());
    for (size_t i = 0; i < copies; ++i) text += unit;
    text += in.substr(b + 3);
  }
  if (text.empty() || text[0] != '%') text = "%YAML:1.0\n---\n" + text;
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static heed::fuzz::ScratchDir dir;
  const std::string path = dir.path() + "/calibration";
  const std::string text = FileOf(data, size);
  heed::fuzz::WriteFileOrDie(path, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  const heed::CalibrationLoadResult r = heed::LoadCalibrationFile(path);
  heed::fuzz::RequireMessageOnError(r.status, "LoadCalibrationFile");
  if (r.status.ok()) {
    const heed::CameraIntrinsics& in = r.intrinsics;
    if (in.width_px <= 0 || in.height_px <= 0 || !(in.fx > 0) || !(in.fy > 0) || !std::isfinite(in.fx) ||
        !std::isfinite(in.fy)) {
      std::fprintf(stderr, "LoadCalibrationFile accepted unusable intrinsics\n");
      std::abort();
    }
  }
  return 0;
}
