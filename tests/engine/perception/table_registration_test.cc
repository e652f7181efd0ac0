#include "engine/perception/table_registration.h"

#include <random>
#include <set>

#include <gtest/gtest.h>

#include "engine/perception/perception.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/sim/demonstrator.h"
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
  return {
      {0, {-0.45, -0.28}, 0.06}, {1, {0.45, -0.28}, 0.06}, {2, {0.45, 0.28}, 0.06}, {3, {-0.45, 0.28}, 0.06}};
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

// A camera knocked so that it turns about its own centre: the centre does
// not move, only the markers' reprojection tells.
Rigid3d Turned(const Rigid3d& camera_from_world, double degrees) {
  Rigid3d out = camera_from_world;
  out.linear() = Eigen::AngleAxisd(degrees * kPi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                 camera_from_world.linear();
  out.translation() = -out.linear() * camera_from_world.inverse().translation();
  return out;
}

TEST(TableRegistration, ATurnedCameraIsNoticedHeldAndReRegisteredOnceItSettles) {
  TableRegistration registration(Markers(), Intrinsics());
  ASSERT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.2, {0, 1, 2, 3})).ok());
  ASSERT_FALSE(registration.moving());
  const Rigid3d held = registration.camera_from_world();
  // While it shakes, each estimate disagrees with the last: held.
  for (double deg : {0.6, 1.6, 0.8, 1.4}) {
    EXPECT_FALSE(registration.Update(ProjectedMarkers(Turned(kTruth, deg), 0.2, {0, 1, 2, 3})).ok());
    EXPECT_TRUE(registration.moving()) << deg;
    EXPECT_FALSE(registration.relocated());
    EXPECT_LT(RotationErrorDeg(registration.camera_from_world(), held), 1e-9);
  }
  // Settled at 1 degree: five agreeing estimates, then the new pose.
  const Rigid3d moved = Turned(kTruth, 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1, 2, 3})).ok());
    EXPECT_TRUE(registration.moving());
  }
  EXPECT_TRUE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1, 2, 3})).ok());
  EXPECT_TRUE(registration.relocated());
  EXPECT_FALSE(registration.moving());
  EXPECT_LT(RotationErrorDeg(registration.camera_from_world(), moved), 0.1);
  // The next agreeing estimate is an ordinary refresh.
  EXPECT_TRUE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1, 2, 3})).ok());
  EXPECT_FALSE(registration.relocated());
}

// The body covers two markers as the camera is knocked: too few to
// estimate a pose, enough to see that the held one no longer fits.
TEST(TableRegistration, AKnockWhileTwoMarkersAreCoveredIsNoticedFromTheOtherTwo) {
  TableRegistration registration(Markers(), Intrinsics());
  ASSERT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.2, {0, 1, 2, 3})).ok());
  const Rigid3d held = registration.camera_from_world();
  // Still, with two markers covered: the held pose fits, nothing moved.
  EXPECT_FALSE(registration.Update(ProjectedMarkers(kTruth, 0.2, {0, 1})).ok());
  EXPECT_FALSE(registration.moving());
  const Rigid3d moved = Turned(kTruth, 1.0);
  // One marker is no proof; two are.
  EXPECT_FALSE(registration.Update(ProjectedMarkers(moved, 0.2, {1})).ok());
  EXPECT_FALSE(registration.moving());
  // One of two seen with bad corners (half covered by the hand): no move.
  std::vector<TagDetection> covered = ProjectedMarkers(kTruth, 0.2, {0, 1});
  covered[1].corners_px[2] += Eigen::Vector2d(9, -7);
  EXPECT_FALSE(registration.Update(covered).ok());
  EXPECT_FALSE(registration.moving());
  const Status s = registration.Update(ProjectedMarkers(moved, 0.2, {0, 1}));
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("moved against the held pose"), std::string::npos) << s.message();
  EXPECT_TRUE(registration.moving());
  EXPECT_LT(RotationErrorDeg(registration.camera_from_world(), held), 1e-9);
  // Still moving while the body covers them; re-registered once enough
  // markers agree for relocate_frames frames.
  EXPECT_FALSE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1})).ok());
  EXPECT_TRUE(registration.moving());
  for (int i = 0; i < 4; ++i)
    EXPECT_FALSE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1, 2, 3})).ok());
  EXPECT_TRUE(registration.Update(ProjectedMarkers(moved, 0.2, {0, 1, 2, 3})).ok());
  EXPECT_TRUE(registration.relocated());
  EXPECT_LT(RotationErrorDeg(registration.camera_from_world(), moved), 0.1);
}

TEST(TableRegistration, MarkerNoiseOfACompressedStreamIsNotAMove) {
  TableRegistration registration(Markers(), Intrinsics());
  ASSERT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.5, {0, 1, 2, 3})).ok());
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(registration.Update(ProjectedMarkers(kTruth, 0.8, {0, 1, 2, 3})).ok());
    EXPECT_FALSE(registration.moving());
  }
}

// A knocked camera in a rendered demonstration: noticed from the markers,
// re-registered within 1 s of the knock's end, reported with its time, and
// the blocks nobody touches, where both cameras see them, stay within 10 mm
// of where they are outside that second (the truth is read here only to
// score).
TEST(TableRegistration, AKnockedCameraInARenderedDemonstrationIsReRegistered) {
  ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json");
  ASSERT_TRUE(loaded.status.ok()) << loaded.status.message();
  Scenario scenario = loaded.scenario;
  EventSpec bump;
  bump.kind = EventSpec::Kind::kCameraBump;
  bump.camera = 0;
  bump.at_s = 1.0;
  bump.duration_s = 0.3;
  bump.rotate_deg = Eigen::Vector3d(0.8, -1.5, 0.4);
  bump.shift_m = Eigen::Vector3d(0.006, 0.0, -0.004);
  scenario.events = {bump};
  const Demonstrator demonstrator(scenario);
  const double bump_begin_s = demonstrator.step_timings().front().begin_s + bump.at_s;
  const double bump_end_s = bump_begin_s + bump.duration_s;
  SimulatorSource source(scenario);
  Perception perception(DeskLayoutFromScenario(scenario));
  StereoFrame frame;
  double reregistered_s = -1, moved_at_s = -1;
  // The blocks nobody touches in the frames looked at (the hand's approach
  // to a block, which occludes it, counts as touching).
  std::set<int> touched;
  const int frames_seen = static_cast<int>((bump_end_s + 2.0) * scenario.fps);
  const DeskState first = demonstrator.StateAt(0);
  for (int i = 0; i < frames_seen + 30; ++i) {
    const DeskState s = demonstrator.StateAt(i / scenario.fps);
    for (size_t k = 0; k < s.blocks.size(); ++k) {
      if (s.held_block == s.blocks[k].id ||
          (s.blocks[k].center_in_world - first.blocks[k].center_in_world).norm() > 1e-9) {
        touched.insert(s.blocks[k].id);
      }
    }
  }
  ASSERT_LT(touched.size(), first.blocks.size());
  double worst_outside_m = 0, worst_at_s = 0;
  int worst_block = -1;
  const int frames = static_cast<int>((bump_end_s + 2.0) * scenario.fps);
  for (int i = 0; i < frames && source.Next(&frame); ++i) {
    const WorldState state = perception.Process(frame);
    if (state.camera_reregistered[0]) {
      EXPECT_LT(reregistered_s, 0) << "re-registered twice";
      reregistered_s = state.t_s;
      moved_at_s = state.camera_moved_at_s[0];
    }
    EXPECT_FALSE(state.camera_reregistered[1]);
    const bool in_that_second = state.t_s >= bump_begin_s && state.t_s <= bump_end_s + 1.0;
    const DeskState truth = demonstrator.StateAt(state.t_s);
    for (const TrackedBlock& b : state.blocks) {
      // Fused from both cameras: a single camera's depth along its line is
      // unsure whether or not a camera was knocked (a block half hidden by
      // the hand is off by up to 3 cm that way without any knock).
      if (b.seen_by < 2) continue;
      for (size_t k = 0; k < truth.blocks.size(); ++k) {
        const BlockState& t = truth.blocks[k];
        if (t.id != b.id || touched.count(t.id)) continue;
        const double error_m = (b.position_in_world - t.center_in_world).norm();
        if (!in_that_second && error_m > worst_outside_m) {
          worst_outside_m = error_m;
          worst_at_s = state.t_s;
          worst_block = b.id;
        }
      }
    }
  }
  ASSERT_GT(reregistered_s, 0) << "the knocked camera was never re-registered";
  EXPECT_GE(moved_at_s, bump_begin_s - 1e-9);
  EXPECT_LE(moved_at_s, bump_end_s + 0.4);
  EXPECT_LE(reregistered_s, bump_end_s + 1.0);
  EXPECT_LT(worst_outside_m, 0.010);
  std::printf(
      "[ knocked left camera ] bump %.2f-%.2f s, moved seen at %.2f s, re-registered at %.2f s, "
      "untouched blocks worst %.1f mm outside that second (block %d at %.2f s)\n",
      bump_begin_s, bump_end_s, moved_at_s, reregistered_s, worst_outside_m * 1e3, worst_block, worst_at_s);
}

// On the rendered example scenarios the pose from the table markers of the
// first frame is within 5 mm and 0.5 degree of the scenario's camera (the
// scenario's pose is read here only to score it).
void CheckPoseOnExample(const std::string& name) {
  ScenarioLoadResult loaded =
      LoadScenarioFile(std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name + ".json");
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
