#include "engine/perception/table_registration.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/perception/perception.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraIntrinsics Intrinsics() {
  CameraIntrinsics in;
  in.width_px = 640;
  in.height_px = 480;
  in.fx = in.fy = 480;
  in.cx = 320;
  in.cy = 240;
  in.distortion = {-0.05, 0.01, 0, 0, 0};
  return in;
}

std::vector<TableMarker> Markers() {
  return {{0, {-0.45, -0.28}, 0.06}, {1, {0.45, -0.28}, 0.06}, {2, {0.45, 0.28}, 0.06}, {3, {-0.45, 0.28}, 0.06}};
}

// Detections made by projecting the markers' corners with a known pose, with
// Gaussian pixel noise (fixed seed).
std::vector<TagDetection> ProjectedMarkers(const Rigid3d& camera_from_world, double noise_px,
                                           const std::vector<int>& tags) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<TagDetection> out;
  for (const TableMarker& m : Markers()) {
    if (std::find(tags.begin(), tags.end(), m.tag) == tags.end()) continue;
    TagDetection d;
    d.id = m.tag;
    const auto corners = MarkerCornersInWorld(m);
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector2d pixel;
      EXPECT_TRUE(ProjectToPixel(Intrinsics(), camera_from_world * corners[k], &pixel));
      d.corners_px[k] = pixel + Eigen::Vector2d(noise(rng), noise(rng));
    }
    out.push_back(d);
  }
  return out;
}

double RotationErrorDeg(const Rigid3d& a, const Rigid3d& b) {
  return std::abs(Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle()) * 180 / kPi;
}

const Rigid3d kTruth = CameraFromWorldLookAt({-0.35, -0.6, 0.95}, {0, -0.03, 0}, {0, 0, 1});

TEST(TableRegistration, RecoversTheCameraPoseFromFourMarkers) {
  TableRegistration registration(Markers(), Intrinsics());
  const Status s = registration.Update(ProjectedMarkers(kTruth, 0.2, {0, 1, 2, 3}));
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(registration.valid());
  EXPECT_LT((registration.camera_center_in_world() - kTruth.inverse().translation()).norm(), 0.005);
  EXPECT_LT(RotationErrorDeg(registration.camera_from_world(), kTruth), 0.5);
  EXPECT_EQ(registration.markers_used(), 4);
}

TEST(TableRegistration, HoldsThePoseWhenTheArmCoversMarkers) {
  TableRegistration registration(Markers(), Intrinsics());
  ASSERT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.0, {0, 1, 2, 3})).ok());
  const Rigid3d held = registration.camera_from_world();
  const Status s = registration.Update(ProjectedMarkers(kTruth, 0.0, {1, 2}));
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("2 table markers visible"), std::string::npos) << s.message();
  EXPECT_TRUE(registration.valid());
  EXPECT_TRUE(registration.camera_from_world().isApprox(held));
  // Three markers are still enough.
  EXPECT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.0, {0, 1, 2})).ok());
}

TEST(TableRegistration, RefusesAMarkerWithBadCornersInsteadOfAWrongPose) {
  TableRegistration registration(Markers(), Intrinsics());
  ASSERT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.0, {0, 1, 2, 3})).ok());
  const Rigid3d held = registration.camera_from_world();
  std::vector<TagDetection> bad = ProjectedMarkers(kTruth, 0.0, {0, 1, 2, 3});
  bad[1].corners_px[2] += Eigen::Vector2d(9, -7);  // a half-covered marker
  const Status s = registration.Update(bad);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("reprojection error"), std::string::npos) << s.message();
  EXPECT_TRUE(registration.camera_from_world().isApprox(held));
}

TEST(TableRegistration, NoMarkersMeansNoPose) {
  TableRegistration registration(Markers(), Intrinsics());
  EXPECT_FALSE(registration.Update({}).ok());
  EXPECT_FALSE(registration.valid());
}

// On the rendered example scenarios the pose from the table markers of the
// first frame is within 5 mm and 0.5 degree of the scenario's camera (the
// scenario's pose is read here only to score it).
void CheckPoseOnExample(const std::string& name) {
  ScenarioLoadResult loaded = LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name + ".json");
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  const Scenario& scenario = loaded.scenario;
  SimulatorSource source(scenario);
  StereoFrame frame;
  ASSERT_TRUE(source.Next(&frame)) << source.status().message;
  Perception perception(DeskLayoutFromScenario(scenario));
  const WorldState state = perception.Process(frame);
  for (int c = 0; c < 2; ++c) {
    ASSERT_TRUE(state.camera_pose_valid[c]) << perception.diagnostics().registration[c].message();
    const Rigid3d estimated = *perception.camera_from_world(c);
    const Rigid3d truth = scenario.cameras[c].CameraFromWorld();
    const double position_error = (estimated.inverse().translation() - truth.inverse().translation()).norm();
    const double rotation_error = RotationErrorDeg(estimated, truth);
    std::printf("[ %s camera %d ] pose error %.2f mm, %.3f deg\n", name.c_str(), c, position_error * 1e3,
                rotation_error);
    EXPECT_LT(position_error, 0.005) << name << " camera " << c;
    EXPECT_LT(rotation_error, 0.5) << name << " camera " << c;
  }
}

TEST(TableRegistration, PoseFromRenderedTask1MarkersMatchesTheScenarioCameras) {
  CheckPoseOnExample("task1-example");
}

TEST(TableRegistration, PoseFromRenderedTask2MarkersMatchesTheScenarioCameras) {
  CheckPoseOnExample("task2-example");
}

}  // namespace
}  // namespace heed
