#include "engine/core/camera_model.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace heed {
namespace {

TEST(CameraModel, LookAtPutsTheTargetOnTheOpticalAxis) {
  const Eigen::Vector3d position(-0.35, -0.6, 0.95), look_at(0, -0.03, 0);
  const Rigid3d camera_from_world = CameraFromWorldLookAt(position, look_at, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d target_in_camera = camera_from_world * look_at;
  EXPECT_NEAR(target_in_camera.x(), 0, 1e-12);
  EXPECT_NEAR(target_in_camera.y(), 0, 1e-12);
  EXPECT_NEAR(target_in_camera.z(), (look_at - position).norm(), 1e-12);
  EXPECT_NEAR((camera_from_world * position).norm(), 0, 1e-12);
  // A point to the camera's right in the world lands at positive image x;
  // a point higher up lands at smaller image y (image y points down).
  const Eigen::Vector3d right = camera_from_world * (look_at + Eigen::Vector3d(0.1, 0, 0));
  const Eigen::Vector3d up = camera_from_world * (look_at + Eigen::Vector3d(0, 0, 0.1));
  EXPECT_GT(right.x(), 0);
  EXPECT_LT(up.y(), 0);
}

TEST(CameraModel, ProjectionMatchesOpenCvWithDistortion) {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx = 480;
  in.fy = 470;
  in.cx = 321;
  in.cy = 239;
  in.distortion = {-0.2, 0.05, 0.001, -0.002, 0.01};
  const std::vector<cv::Point3d> points = {{0.1, -0.05, 1.0}, {-0.3, 0.2, 0.9}, {0, 0, 2}};
  cv::Mat K, dist(1, 5, CV_64F);
  cv::eigen2cv(in.K(), K);
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = in.distortion[i];
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d px;
    ASSERT_TRUE(ProjectToPixel(in, Eigen::Vector3d(points[i].x, points[i].y, points[i].z), &px));
    EXPECT_NEAR(px.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(px.y(), expected[i].y, 1e-9);
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(ProjectToPixel(in, Eigen::Vector3d(0, 0, -1), &px));
}

}  // namespace
}  // namespace heed
