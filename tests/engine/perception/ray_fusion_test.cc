#include "engine/perception/ray_fusion.h"

#include <random>

#include <gtest/gtest.h>

namespace heed {
namespace {

TEST(RayFusion, TwoSkewRaysMeetAtTheMidpointOfTheirCommonPerpendicular) {
  // Line a runs along x at y = 2, z = 0; line b along y at x = 1, z = 0.2.
  // Their common perpendicular joins (1, 2, 0) and (1, 2, 0.2).
  Ray3d a{{-3, 2, 0}, {1, 0, 0}};
  Ray3d b{{1, -5, 0.2}, {0, 2, 0}};
  const RayFusionResult r = ClosestPointOfTwoRays(a, b);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_NEAR(r.point.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.point.y(), 2.0, 1e-12);
  EXPECT_NEAR(r.point.z(), 0.1, 1e-12);
  EXPECT_NEAR(r.rms_distance_m, 0.1, 1e-12);  // half the 0.2 m gap
  EXPECT_NEAR(r.min_angle_deg, 90.0, 1e-9);
}

TEST(RayFusion, IntersectingRaysFromTwoCamerasGiveTheCommonPoint) {
  const Eigen::Vector3d target(0.12, 0.05, 0.03);
  const Eigen::Vector3d left(-0.35, -0.6, 0.95), right(0.35, -0.6, 0.95);
  const RayFusionResult r = ClosestPointOfTwoRays({left, target - left}, {right, (target - right) * 3.0});
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT((r.point - target).norm(), 1e-12);
  EXPECT_LT(r.rms_distance_m, 1e-12);
}

TEST(RayFusion, NearlyParallelRaysAreRefusedWithAReason) {
  const double tiny = std::tan(0.5 * 3.14159265358979 / 180);  // 0.5 degree
  const RayFusionResult r = ClosestPointOfTwoRays({{0, 0, 0}, {0, 0, 1}}, {{0.1, 0, 0}, {tiny, 0, 1}});
  EXPECT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("parallel"), std::string::npos) << r.status.message();
  const RayFusionResult exact = ClosestPointOfTwoRays({{0, 0, 0}, {1, 0, 0}}, {{0, 1, 0}, {-2, 0, 0}});
  EXPECT_FALSE(exact.status.ok());
}

TEST(RayFusion, AZeroDirectionOrASingleRayIsRefused) {
  EXPECT_FALSE(ClosestPointOfTwoRays({{0, 0, 0}, {0, 0, 0}}, {{1, 0, 0}, {0, 1, 0}}).status.ok());
  const RayFusionResult one = LeastSquaresPointOfRays({{{0, 0, 0}, {0, 0, 1}}});
  EXPECT_FALSE(one.status.ok());
  EXPECT_NE(one.status.message().find("at least 2"), std::string::npos);
}

TEST(RayFusion, LeastSquaresPointOfNNoisyRaysIsNearTheirCommonPoint) {
  const Eigen::Vector3d target(0.3, -0.2, 0.5);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<Ray3d> rays;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d origin(std::cos(i) * 2, std::sin(i) * 2, 1.0 + 0.1 * i);
    const Eigen::Vector3d jitter(noise(rng), noise(rng), noise(rng));
    rays.push_back({origin, target + jitter - origin});
  }
  const RayFusionResult r = LeastSquaresPointOfRays(rays);
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT((r.point - target).norm(), 0.003);
  // The least-squares point beats the target itself on the summed squared
  // distance (it is the minimiser).
  auto cost = [&](const Eigen::Vector3d& p) {
    double s = 0;
    for (const auto& ray : rays) {
      const Eigen::Vector3d d = ray.direction.normalized();
      const Eigen::Vector3d v = p - ray.origin;
      s += (v - d * d.dot(v)).squaredNorm();
    }
    return s;
  };
  EXPECT_LE(cost(r.point), cost(target));
  EXPECT_LE(cost(r.point), cost(r.point + Eigen::Vector3d(1e-4, 0, 0)));
}

TEST(RayFusion, OptionsOutOfRangeAreRefusedNamingTheField) {
  RayFusionOptions options;
  options.min_angle_deg = 0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("min_angle_deg"), std::string::npos);
  EXPECT_THROW(LeastSquaresPointOfRays({}, options), std::invalid_argument);
}

}  // namespace
}  // namespace heed
