#include "engine/io/calibration.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace heed {
namespace {

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Calibration, ReadsTheFileOpenCvsCalibrationToolsWrite) {
  const CalibrationLoadResult r = LoadCalibrationFile(std::string(HEED_TEST_DATA_DIR) + "/perception/left_calibration.yaml");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.intrinsics.width_px, 640);
  EXPECT_EQ(r.intrinsics.height_px, 480);
  EXPECT_DOUBLE_EQ(r.intrinsics.fx, 482.5);
  EXPECT_DOUBLE_EQ(r.intrinsics.fy, 481.9);
  EXPECT_DOUBLE_EQ(r.intrinsics.cy, 241.7);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[0], -0.031);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[3], -0.0002);
}

TEST(Calibration, RoundTripsAFileWrittenWithFileStorage) {
  const std::string path = Temp("cam.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 1280 << "image_height" << 720;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 900, 0, 640, 0, 901, 360, 0, 0, 1);
    fs << "distortion_coefficients" << (cv::Mat_<double>(1, 4) << 0.1, -0.2, 0.0, 0.0);
  }
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.intrinsics.width_px, 1280);
  EXPECT_DOUBLE_EQ(r.intrinsics.fy, 901);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[1], -0.2);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[4], 0.0);
}

TEST(Calibration, UnreadableFileIsAClearError) {
  const std::string path = Temp("garbage.yaml");
  std::ofstream(path) << "this: is: not [ yaml {";
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find(path), std::string::npos) << r.status.message();
  const CalibrationLoadResult missing = LoadCalibrationFile(Temp("no-such-file.yaml"));
  ASSERT_FALSE(missing.status.ok());
  EXPECT_NE(missing.status.message().find("not found"), std::string::npos);
}

TEST(Calibration, MissingOrMalformedFieldsAreNamed) {
  const std::string path = Temp("partial.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 480, 0, 320, 0, 480, 240, 0, 0, 1);
  }
  CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("distortion_coefficients"), std::string::npos) << r.status.message();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << (cv::Mat_<double>(2, 2) << 480, 0, 0, 480);
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("3x3"), std::string::npos) << r.status.message();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_height" << 480;
  }
  r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("image_width"), std::string::npos) << r.status.message();
}

// Inputs found while writing tests/fuzz/calibration_fuzzer (docs/fuzzing.md): each must
// be refused with a message naming the field, not cast or accepted.
// The file is removed when the test ends.
struct TempYaml {
  TempYaml(const std::string& name, const std::string& text) : path(Temp(name)) { std::ofstream(path) << text; }
  ~TempYaml() { std::remove(path.c_str()); }
  operator const std::string&() const { return path; }
  std::string path;
};

const char kMatrices[] =
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
    "   data: [ 0., 0., 0., 0., 0. ]\n";

// Found by tests/fuzz/calibration_fuzzer: a file whose top level is not a map
// made OpenCV's FileStorage::operator[] throw out of the reader.
TEST(Calibration, AFileWhoseTopLevelIsNotAMapIsRefused) {
  for (const char* text : {"%YAML:1.0\n---\n- 640\n- 480\n", "%YAML:1.0\n---\n640\n", "[640, 480]\n"}) {
    const TempYaml path("notmap.yaml", text);
    CalibrationLoadResult r;
    ASSERT_NO_THROW(r = LoadCalibrationFile(path)) << text;
    ASSERT_FALSE(r.status.ok()) << text;
    EXPECT_NE(r.status.message().find(path.path + ": not a"), std::string::npos) << r.status.message();
  }
}

// Found by tests/fuzz/calibration_fuzzer: OpenCV allocates a matrix's
// rows x cols from its header before reading the data, so a header claiming
// 3 x 2^30 doubles asked for 24 GB and ran out of memory.
TEST(Calibration, AMatrixHeaderClaimingHugeSizeIsRefusedBeforeAllocating) {
  const TempYaml path("hugemat.yaml",
                      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 1073741824\n   dt: d\n"
                      "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
                      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                      "   data: [ 0., 0., 0., 0., 0. ]\n");
  CalibrationLoadResult r;
  ASSERT_NO_THROW(r = LoadCalibrationFile(path));
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("'camera_matrix' is not an OpenCV matrix (!!opencv-matrix) of 1 to 16 rows"),
            std::string::npos)
      << r.status.message();
}

// The fuzzer's crash inputs, kept in its corpus: each is refused with a
// message naming the file; none throws (before the fixes: std::length_error
// out of OpenCV's YAML parser, cv::Exception out of FileStorage::operator[],
// an allocation of tens of GB, a SEGV in OpenCV's XML parser on NUL bytes).
TEST(Calibration, TheFuzzersCrashInputsAreRefused) {
  const std::string dir = std::string(HEED_SOURCE_DIR) + "/tests/fuzz/corpus/calibration/";
  for (const char* name : {"crash-length-error.yaml", "crash-top-level-not-a-map.yaml", "crash-huge-matrix-header.xml",
                           "crash-nul-in-xml-prolog.xml"}) {
    // The reader tells the format by content; copy without the extension
    // the way the fuzzer wrote it.
    std::ifstream in(dir + name, std::ios::binary);
    ASSERT_TRUE(in) << dir + name;
    std::ostringstream text;
    text << in.rdbuf();
    const TempYaml path("fuzzcrash", text.str());
    CalibrationLoadResult r;
    ASSERT_NO_THROW(r = LoadCalibrationFile(path)) << name;
    ASSERT_FALSE(r.status.ok()) << name;
    EXPECT_EQ(r.status.message().rfind(path.path + ": ", 0), 0u) << name << ": " << r.status.message();
  }
}

TEST(Calibration, AnImageSizeBeyondAnIntIsRefusedNotCast) {
  const TempYaml path("huge.yaml", std::string("%YAML:1.0\n---\nimage_width: 1.0e+30\nimage_height: 480\n") + kMatrices);
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("'image_width' must be a whole pixel count"), std::string::npos)
      << r.status.message();
  const TempYaml frac("frac.yaml", std::string("%YAML:1.0\n---\nimage_width: 640\nimage_height: 479.5\n") + kMatrices);
  const CalibrationLoadResult f = LoadCalibrationFile(frac);
  ASSERT_FALSE(f.status.ok());
  EXPECT_NE(f.status.message().find("'image_height' must be a whole pixel count"), std::string::npos)
      << f.status.message();
}

TEST(Calibration, AnInfiniteFocalLengthIsRefused) {
  const TempYaml path(
      "inf.yaml",
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
      "   data: [ .Inf, 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n");
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok()) << "accepted fx = " << r.intrinsics.fx;
  EXPECT_NE(r.status.message().find("camera_matrix"), std::string::npos) << r.status.message();
}

TEST(Calibration, AThreeChannelCameraMatrixIsRefused) {
  const TempYaml path(
      "channels.yaml",
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: \"3d\"\n"
      "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1., 480., 0., 320., 0., 480., 240., 0., 0., 1.,\n"
      "           480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n");
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok()) << "accepted fx " << r.intrinsics.fx << " cx " << r.intrinsics.cx;
  EXPECT_NE(r.status.message().find("'camera_matrix' must be a one-channel matrix"), std::string::npos)
      << r.status.message();
}

}  // namespace
}  // namespace heed
