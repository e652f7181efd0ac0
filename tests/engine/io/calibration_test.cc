#include "engine/io/calibration.h"

#include <fstream>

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

}  // namespace
}  // namespace heed
