#include "engine/sim/scene_events.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace heed {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A knocked camera on a clamp or tripod rings at a few hertz while it
// settles; the shake's amplitude is this share of the bump's own turn and
// move, fading to nothing at the end of the bump's duration.
constexpr double kBumpShakeHz = 9.0;
constexpr double kBumpShakeShare = 0.35;

// 0 before, 1 after, smooth (C1) in between.
double Progress(double t, double begin, double end) {
  if (t <= begin) return 0;
  if (t >= end || end <= begin) return 1;
  const double x = (t - begin) / (end - begin);
  return x * x * (3 - 2 * x);
}

}  // namespace

SceneEvents::SceneEvents(const Scenario& scenario, double script_begin_s)
    : ambient_(scenario.imaging.ambient), light_dir_(scenario.imaging.light_dir.normalized()) {
  for (int c = 0; c < 2; ++c) initial_camera_from_world_[c] = scenario.cameras[c].CameraFromWorld();
  for (const EventSpec& e : scenario.events) {
    const double begin = script_begin_s + e.at_s;
    const double end = begin + e.duration_s;
    Window w;
    w.kind = e.kind;
    w.begin_s = begin;
    w.end_s = end;
    if (e.kind == EventSpec::Kind::kCameraBump) {
      w.camera = e.camera;
      Bump b;
      b.begin_s = begin;
      b.end_s = end;
      b.rotate_rad = e.rotate_deg * (kPi / 180.0);
      b.shift_m = e.shift_m;
      bumps_[e.camera].push_back(b);
    } else {
      Light l;
      l.begin_s = begin;
      l.end_s = end;
      l.has_ambient = e.has_ambient;
      l.ambient = e.ambient;
      l.has_dir = e.has_light_dir;
      l.dir = e.light_dir.normalized();
      lights_.push_back(l);
    }
    windows_.push_back(w);
  }
  for (auto& list : bumps_) {
    std::stable_sort(list.begin(), list.end(),
                     [](const Bump& a, const Bump& b) { return a.begin_s < b.begin_s; });
  }
  std::stable_sort(lights_.begin(), lights_.end(),
                   [](const Light& a, const Light& b) { return a.begin_s < b.begin_s; });
}

Rigid3d SceneEvents::CameraFromWorldAt(int camera, double t_s) const {
  const Rigid3d& start = initial_camera_from_world_[static_cast<size_t>(camera)];
  if (bumps_[static_cast<size_t>(camera)].empty()) return start;
  // world_from_camera: the turn is about the camera's own axes (x right,
  // y down, z along the optical axis), so it multiplies on the right; the
  // move is in the world frame.
  Eigen::Matrix3d rotation = start.linear().transpose();
  Eigen::Vector3d center = -rotation * start.translation();
  for (const Bump& b : bumps_[static_cast<size_t>(camera)]) {
    if (t_s <= b.begin_s) break;
    double share = Progress(t_s, b.begin_s, b.end_s);
    if (t_s < b.end_s) {
      const double x = (t_s - b.begin_s) / (b.end_s - b.begin_s);
      share += kBumpShakeShare * std::sin(2 * kPi * kBumpShakeHz * (t_s - b.begin_s)) * std::sin(kPi * x);
    }
    const Eigen::Vector3d angles = share * b.rotate_rad;
    const Eigen::Matrix3d turn = (Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    rotation = rotation * turn;
    center += share * b.shift_m;
  }
  Rigid3d camera_from_world = Rigid3d::Identity();
  camera_from_world.linear() = rotation.transpose();
  camera_from_world.translation() = -rotation.transpose() * center;
  return camera_from_world;
}

double SceneEvents::AmbientAt(double t_s) const {
  double ambient = ambient_;
  for (const Light& l : lights_) {
    if (t_s <= l.begin_s) break;
    if (l.has_ambient) ambient += Progress(t_s, l.begin_s, l.end_s) * (l.ambient - ambient);
  }
  return ambient;
}

Eigen::Vector3d SceneEvents::LightDirAt(double t_s) const {
  Eigen::Vector3d dir = light_dir_;
  for (const Light& l : lights_) {
    if (t_s <= l.begin_s) break;
    if (!l.has_dir) continue;
    const Eigen::Vector3d mixed = dir + Progress(t_s, l.begin_s, l.end_s) * (l.dir - dir);
    // Opposite directions pass through zero half way: keep the old one until then.
    if (mixed.norm() > 1e-6) dir = mixed.normalized();
  }
  return dir;
}

bool SceneEvents::CameraMovesWithin(int camera, double t0_s, double t1_s) const {
  for (const Bump& b : bumps_[static_cast<size_t>(camera)]) {
    if (b.begin_s < t1_s && b.end_s > t0_s) return true;
  }
  return false;
}

bool SceneEvents::LightChangesWithin(double t0_s, double t1_s) const {
  for (const Light& l : lights_) {
    if (l.begin_s < t1_s && l.end_s > t0_s) return true;
  }
  return false;
}

}  // namespace heed
