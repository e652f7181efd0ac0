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
  bool bumped = false;  // sliding from a bump in this frame
};

// The bystander's arm in one frame, when it is in view.
struct TruthArm {
  Eigen::Vector3d palm_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_in_world = Eigen::Vector3d::Zero();
};

struct TruthFrame {
  int frame = 0;
  double t_s = 0.0;                                         // frame / fps
  std::vector<TruthBlock> blocks;                           // scenario order
  Eigen::Vector3d hand_in_world = Eigen::Vector3d::Zero();  // palm centre, m
  int bystander = -1;      // index into the scenario's bystanders while one is in view
  TruthArm bystander_arm;  // valid when bystander >= 0
};

// One bump of the script: block `block` slid from `from` to `to` (centres)
// between t = begin_s (the hand touched it) and end_s.
struct TruthBump {
  int step = -1;
  int block = -1;
  double begin_s = 0.0;
  double end_s = 0.0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
};

// One bystander: in view from enter_s to leave_s, its palm sweeping from
// `from` to `to` (at its height) between begin_s and end_s.
struct TruthBystander {
  int index = -1;
  double enter_s = 0.0;
  double begin_s = 0.0;
  double end_s = 0.0;
  double leave_s = 0.0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
};

struct Truth {
  double fps = 30.0;
  std::vector<TruthFrame> frames;
  std::vector<TruthBump> bumps;
  std::vector<TruthBystander> bystanders;
};

// Samples the demonstrator at every frame time (frame i at t = i / fps).
Truth MakeTruth(const Scenario& scenario, const Demonstrator& demonstrator);

// Writes truth.json:
//   {"fps": 30, "frames": [{"frame": 0, "t": 0.0,
//     "blocks": [{"id": 1, "position": [x, y, z], "held": false}, ...],
//     "hand": [x, y, z]}, ...],
//    "bumps": [{"step": 3, "block": 2, "begin": t, "end": t, "from": [x, y, z], "to": [x, y, z]}, ...],
//    "bystanders": [{"index": 0, "enter": t, "begin": t, "end": t, "leave": t,
//                    "from": [x, y, z], "to": [x, y, z]}, ...]}
// A block sliding from a bump has "bumped": true in that frame; a frame
// with a bystander in view has "bystander": {"index": i, "palm": [x, y, z],
// "wrist": [x, y, z], "elbow": [x, y, z]}. "bumps" and "bystanders" are
// written only when the scenario has some, and are optional when read.
// Positions are rounded to a micrometre. The file appears atomically: the
// text goes to path + ".tmp", which is then renamed over path; on failure
// the status names the file and the reason, and no partial file is left.
Status WriteTruthJson(const Scenario& scenario, const Demonstrator& demonstrator, const std::string& path);
Status WriteTruthJson(const Truth& truth, const std::string& path);

// Reads a file written by WriteTruthJson; the status names the file and
// what is wrong in it (e.g. "frames[3].blocks[0].position: expected ...").
Status ReadTruthJson(const std::string& path, Truth* truth);

}  // namespace heed
