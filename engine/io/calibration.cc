#include "engine/io/calibration.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

namespace heed {

namespace {

// Larger than any camera's image side; refuses nonsense before it is cast.
constexpr int kMaxImageSidePx = 100000;
// Rows or columns of a calibration matrix (3x3, or 1x4 to 1x14).
constexpr int kMaxMatrixSide = 16;

Status ReadInt(const cv::FileStorage& fs, const std::string& path, const char* key, int* value) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return Status::Error(path + ": missing field '" + key + "'");
  if (!node.isInt() && !node.isReal()) {
    return Status::Error(path + ": field '" + key + "' must be a number");
  }
  // Range first: converting a double outside int's range (1e30, inf, NaN)
  // is undefined behaviour (UBSan: float-cast-overflow).
  const double real = node.real();
  if (!(real > 0)) return Status::Error(path + ": field '" + key + "' must be positive");
  if (real > kMaxImageSidePx || real != std::floor(real)) {
    return Status::Error(path + ": field '" + key + "' must be a whole pixel count up to " +
                         std::to_string(kMaxImageSidePx));
  }
  *value = static_cast<int>(real);
  return Status::Ok();
}

Status ReadMat(const cv::FileStorage& fs, const std::string& path, const char* key, cv::Mat* m) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return Status::Error(path + ": missing field '" + key + "'");
  // OpenCV allocates rows x cols from the header before it reads the data:
  // a header of 3 x 2^30 asked for 48 GB (found by tests/fuzz/calibration_fuzzer).
  // A calibration matrix is at most 3x3 or 1x14, so the sides are bounded.
  if (!node.isMap() || !node["rows"].isInt() || !node["cols"].isInt() || node["rows"].real() < 1 ||
      node["rows"].real() > kMaxMatrixSide || node["cols"].real() < 1 || node["cols"].real() > kMaxMatrixSide) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix) of 1 to " +
                         std::to_string(kMaxMatrixSide) + " rows and columns");
  }
  try {
    node >> *m;
  } catch (const cv::Exception&) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix)");
  }
  if (m->empty()) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix)");
  }
  if (m->channels() != 1) {
    return Status::Error(path + ": field '" + key + "' must be a one-channel matrix, has " +
                         std::to_string(m->channels()) + " channels");
  }
  m->convertTo(*m, CV_64F);
  return Status::Ok();
}

}  // namespace

CalibrationLoadResult LoadCalibrationFile(const std::string& path) {
  CalibrationLoadResult result;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    result.status = Status::Error(path + ": calibration file not found");
    return result;
  }
  {
    // YAML, XML and JSON are text: a NUL byte is never valid, and Debian's
    // OpenCV 4.6 XML parser dereferences null on one in the prolog (SEGV,
    // found by tests/fuzz/calibration_fuzzer), so such files stop here.
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (const size_t nul = text.find('\0'); nul != std::string::npos) {
      result.status = Status::Error(path + ": not a text file (a NUL byte at offset " + std::to_string(nul) +
                                    "); expected OpenCV YAML/XML/JSON");
      return result;
    }
  }
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    result.status = Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file (" +
                                  std::string(e.err) + ")");
    return result;
  } catch (const std::exception& e) {
    // OpenCV's parsers also throw standard exceptions on some malformed
    // files (std::length_error; found by tests/fuzz/calibration_fuzzer).
    result.status = Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file (" + e.what() + ")");
    return result;
  }
  if (!fs.isOpened()) {
    result.status = Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file");
    return result;
  }
  // fs[key] asserts (throws cv::Exception) when the top level is a sequence
  // or a scalar (found by tests/fuzz/calibration_fuzzer).
  if (!fs.root().isMap()) {
    result.status = Status::Error(path + ": not a calibration file (the top level is not a map of fields)");
    return result;
  }
  CameraIntrinsics in;
  cv::Mat k, d;
  Status s = ReadInt(fs, path, "image_width", &in.width_px);
  if (s.ok()) s = ReadInt(fs, path, "image_height", &in.height_px);
  if (s.ok()) s = ReadMat(fs, path, "camera_matrix", &k);
  if (s.ok() && (k.rows != 3 || k.cols != 3)) {
    s = Status::Error(path + ": field 'camera_matrix' must be 3x3, is " + std::to_string(k.rows) +
                      "x" + std::to_string(k.cols));
  }
  if (s.ok()) s = ReadMat(fs, path, "distortion_coefficients", &d);
  if (!s.ok()) {
    result.status = s;
    return result;
  }
  in.fx = k.at<double>(0, 0);
  in.fy = k.at<double>(1, 1);
  in.cx = k.at<double>(0, 2);
  in.cy = k.at<double>(1, 2);
  // isfinite(fx): YAML's .Inf reads as a number and would pass "> 0".
  if (!(in.fx > 0) || !(in.fy > 0) || !std::isfinite(in.fx) || !std::isfinite(in.fy) || !std::isfinite(in.cx) ||
      !std::isfinite(in.cy)) {
    result.status = Status::Error(path + ": field 'camera_matrix' needs positive fx, fy and finite cx, cy");
    return result;
  }
  const int n = static_cast<int>(d.total());
  if (n < 4) {
    result.status = Status::Error(path + ": field 'distortion_coefficients' needs at least 4 values (k1 k2 p1 p2), has " +
                                  std::to_string(n));
    return result;
  }
  const cv::Mat flat = d.reshape(1, 1);
  for (int i = 0; i < n; ++i) {
    const double v = flat.at<double>(0, i);
    if (!std::isfinite(v)) {
      result.status = Status::Error(path + ": field 'distortion_coefficients' has a non-finite value");
      return result;
    }
    if (i < 5) {
      in.distortion[i] = v;
    } else if (v != 0.0) {
      result.status = Status::Error(path + ": field 'distortion_coefficients' uses terms beyond k3 (rational/thin-prism "
                                           "model), which Heed's camera model does not support");
      return result;
    }
  }
  result.intrinsics = in;
  result.status = Status::Ok();
  return result;
}

}  // namespace heed
