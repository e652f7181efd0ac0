#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/perception/world_state.h"

namespace heed {

// Where perception saw a block stand: its centre in the table (world)
// frame as the tracker estimated it from the pixels, and the frame of that
// estimate.
struct PerceivedBlock {
  int id = -1;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  int frame = -1;
  bool operator==(const PerceivedBlock& o) const {
    return id == o.id && position_in_world == o.position_in_world && frame == o.frame;
  }
};

// The desk as perception saw it at one moment of a demonstration: the
// blocks it had seen, in layout order; a block it never saw is absent.
struct PerceivedDesk {
  std::vector<PerceivedBlock> blocks;
  bool empty() const { return blocks.empty(); }
  const PerceivedBlock* Find(int id) const;
  bool operator==(const PerceivedDesk& o) const { return blocks == o.blocks; }
};

// Follows a demonstration's world states, frame by frame, and keeps the
// desk it started from and the desk it ended on, as perceived: what a
// task's desk and the "end of demonstration" drawing are made of, so that
// neither comes from anything but the pixels.
class DeskWatch {
 public:
  void Observe(const WorldState& world);

  // Each block where a camera first saw it. Blocks stand still until the
  // teacher's hand reaches them, so this is the desk the demonstration
  // started from; a block hidden at first is taken where it first showed.
  const PerceivedDesk& start() const { return start_; }
  // Each block where the last world state has it: where it was last seen
  // (a block hidden at the end keeps its last known position,
  // TrackedBlock::stale).
  const PerceivedDesk& end() const { return end_; }

 private:
  PerceivedDesk start_;
  PerceivedDesk end_;
};

}  // namespace heed
