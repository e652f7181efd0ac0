#pragma once

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/perception/world_state.h"
#include "engine/sim/scenario.h"

namespace heed {

// Perception against the simulator's truth, for the evaluation only (the
// recogniser never reads truth): the distance between each tracked block's
// estimated centre and its true centre in the same frame, in millimetres.
// A block counts in a frame when the tracker has a current estimate of it
// (seen by a camera or bridged across a short gap, not a stale last
// position). Three groups, because the effects of a webcam hit them
// differently: blocks nobody touches in the whole demonstration (a knocked
// camera, compression and optics move them when perception errs), blocks
// in the hand or sliding from a bump in that frame (unsynchronised cameras
// and a rolling shutter see a moving block at two times), and all of them.
struct PerceptionErrorGroup {
  int samples = 0;  // block-frames with a current estimate
  double median_mm = 0;
  double p95_mm = 0;
  double max_mm = 0;
};

// A camera knocked by the scenario (its events' camera_bump) and when
// perception saw it: the first frame it left the camera's observations out
// as moving, and the frame it re-registered the camera at its new pose
// (negative when it never did).
struct CameraKnockSeen {
  int camera = -1;
  double begin_s = 0;  // the knock, on the demonstration's clock
  double end_s = 0;
  double seen_moving_s = -1;
  double reregistered_s = -1;
};

struct PerceptionError {
  PerceptionErrorGroup untouched;
  // Untouched blocks outside each knock and the second after it: what a
  // knocked camera must leave where they were.
  PerceptionErrorGroup untouched_outside_knocks;
  PerceptionErrorGroup moving;
  PerceptionErrorGroup all;
  // Block-frames with a current estimate, over every block-frame after the
  // block was first seen.
  double current_fraction = 0;
  std::vector<CameraKnockSeen> knocks;
};

nlohmann::json PerceptionErrorToJson(const PerceptionError& error);

// Collects a demonstration's errors frame by frame (the scenario's truth is
// sampled from its demonstrator, as truth.json is).
class PerceptionErrorMeter {
 public:
  explicit PerceptionErrorMeter(const Scenario& scenario);
  ~PerceptionErrorMeter();
  PerceptionErrorMeter(const PerceptionErrorMeter&) = delete;
  PerceptionErrorMeter& operator=(const PerceptionErrorMeter&) = delete;

  // One frame of perception; a frame past the demonstration's end or a
  // block the scenario does not have is left out.
  void Add(const WorldState& world);
  PerceptionError Result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
