#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace heed {

// The simulated desk at one instant: what the demonstrator's motion produces
// and what the renderer draws. This is simulator ground truth: only the
// renderer, truth.json and tests read it; the recognizer never does.
struct BlockState {
  int id = -1;
  Eigen::Vector3d center_in_world = Eigen::Vector3d::Zero();
  // Rotation of the block about its centre (identity = faces axis-aligned).
  Eigen::Quaterniond world_from_block_rotation = Eigen::Quaterniond::Identity();
  bool held = false;
};

// The demonstrator's hand and forearm, drawn as simple solids. The forearm
// runs from the elbow to the wrist; the hand is a box around the palm
// centre whose fingers close around a held block.
struct ArmState {
  bool present = false;  // false while the arm is out of the cameras' view
  Eigen::Vector3d palm_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_in_world = Eigen::Vector3d::Zero();
  double grip = 0.0;           // 0 open .. 1 closed on a block
  double hand_width_m = 0.09;  // palm width
  // Where the upper arm goes from the elbow: off the teacher's (-y) edge
  // for the demonstrator, off the far (+y) edge for a bystander.
  Eigen::Vector3d shoulder_from_elbow_m{0.04, -0.30, 0.12};
};

struct DeskState {
  double t_s = 0.0;
  std::vector<BlockState> blocks;  // same order as Scenario::blocks
  ArmState arm;
  int held_block = -1;  // id, or -1
  // A bystander's forearm and hand (shared/spec/scenario.md): drawn like the
  // demonstrator's arm, holds nothing, touches nothing.
  ArmState bystander;
  int bystander_index = -1;  // into Scenario::bystanders while present, else -1
  int bumped_block = -1;     // id of a block sliding from a bump right now, or -1
};

}  // namespace heed
