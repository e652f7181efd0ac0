#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/status.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"

namespace heed {

// Simulator ground truth of a demonstration, one entry per frame at the
// scenario's fps: where every block's centre is, whether the hand holds it,
// and where the palm centre is. Only tests and the evaluation read it; the
// recognizer never does.
struct TruthBlock {
  int id = -1;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();  // block centre, m
  bool held = false;
};

struct TruthFrame {
  int frame = 0;
  double t_s = 0.0;  // frame / fps
  std::vector<TruthBlock> blocks;  // scenario order
  Eigen::Vector3d hand_in_world = Eigen::Vector3d::Zero();  // palm centre, m
};

struct Truth {
  double fps = 30.0;
  std::vector<TruthFrame> frames;
};

// Samples the demonstrator at every frame time (frame i at t = i / fps).
Truth MakeTruth(const Scenario& scenario, const Demonstrator& demonstrator);

// Writes truth.json:
//   {"fps": 30, "frames": [{"frame": 0, "t": 0.0,
//     "blocks": [{"id": 1, "position": [x, y, z], "held": false}, ...],
//     "hand": [x, y, z]}, ...]}
// Positions are rounded to a micrometre. The file appears atomically: the
// text goes to path + ".tmp", which is then renamed over path; on failure
// the status names the file and the reason, and no partial file is left.
Status WriteTruthJson(const Scenario& scenario, const Demonstrator& demonstrator,
                      const std::string& path);
Status WriteTruthJson(const Truth& truth, const std::string& path);

// Reads a file written by WriteTruthJson; the status names the file and
// what is wrong in it (e.g. "frames[3].blocks[0].position: expected ...").
Status ReadTruthJson(const std::string& path, Truth* truth);

}  // namespace heed
