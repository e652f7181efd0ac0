#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/core/camera_model.h"
#include "engine/sim/scenario.h"

namespace heed {

// The scenario's events (shared/spec/scenario.md, "events") as functions of
// time: where each camera is (a camera_bump turns and moves it over its
// duration, shaking as it goes, and it stays at its new pose) and what the
// lighting is (a light event goes to its new values over its duration).
// Simulator truth: the renderer draws with it and truth.json records it;
// the recognizer never reads it. Times are the demonstration's (s from its
// first frame); the events' "at" counts from the script's start, which the
// constructor is given.
class SceneEvents {
 public:
  SceneEvents(const Scenario& scenario, double script_begin_s);

  // camera_from_world of camera 0 or 1 at t_s.
  Rigid3d CameraFromWorldAt(int camera, double t_s) const;
  // The lighting at t_s.
  double AmbientAt(double t_s) const;
  Eigen::Vector3d LightDirAt(double t_s) const;  // unit, towards the light
  // True when camera `camera` is being knocked at some time in [t0, t1].
  bool CameraMovesWithin(int camera, double t0_s, double t1_s) const;
  // True when the lighting changes at some time in [t0, t1].
  bool LightChangesWithin(double t0_s, double t1_s) const;

  // Each event's window on the demonstration's clock, in file order.
  struct Window {
    EventSpec::Kind kind = EventSpec::Kind::kCameraBump;
    int camera = -1;  // camera_bump only
    double begin_s = 0;
    double end_s = 0;
  };
  const std::vector<Window>& windows() const { return windows_; }

 private:
  struct Bump {
    double begin_s = 0, end_s = 0;
    Eigen::Vector3d rotate_rad = Eigen::Vector3d::Zero();
    Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();
  };
  struct Light {
    double begin_s = 0, end_s = 0;
    bool has_ambient = false, has_dir = false;
    double ambient = 0;
    Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();
  };
  std::array<Rigid3d, 2> initial_camera_from_world_;
  std::array<std::vector<Bump>, 2> bumps_;  // per camera, in time order
  std::vector<Light> lights_;               // in time order
  double ambient_ = 0;
  Eigen::Vector3d light_dir_ = Eigen::Vector3d::UnitZ();
  std::vector<Window> windows_;
};

}  // namespace heed
