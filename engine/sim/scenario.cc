#include "engine/sim/scenario.h"

namespace heed {

const char* BlockFaceName(BlockFace face) {
  switch (face) {
    case BlockFace::kTop: return "top";
    case BlockFace::kFront: return "front";
    case BlockFace::kRight: return "right";
    case BlockFace::kBack: return "back";
    case BlockFace::kLeft: return "left";
  }
  return "?";
}

Eigen::Vector3d BlockFaceNormal(BlockFace face) {
  switch (face) {
    case BlockFace::kTop: return Eigen::Vector3d::UnitZ();
    case BlockFace::kFront: return -Eigen::Vector3d::UnitY();
    case BlockFace::kRight: return Eigen::Vector3d::UnitX();
    case BlockFace::kBack: return Eigen::Vector3d::UnitY();
    case BlockFace::kLeft: return -Eigen::Vector3d::UnitX();
  }
  return Eigen::Vector3d::UnitZ();
}

const char* StepKindName(StepSpec::Kind kind) {
  switch (kind) {
    case StepSpec::Kind::kGrasp: return "grasp";
    case StepSpec::Kind::kLift: return "lift";
    case StepSpec::Kind::kCarry: return "carry";
    case StepSpec::Kind::kSlide: return "slide";
    case StepSpec::Kind::kLower: return "lower";
    case StepSpec::Kind::kRelease: return "release";
    case StepSpec::Kind::kShake: return "shake";
    case StepSpec::Kind::kPause: return "pause";
    case StepSpec::Kind::kNudge: return "nudge";
    case StepSpec::Kind::kBump: return "bump";
  }
  return "?";
}

const BlockSpec* Scenario::FindBlock(int id) const {
  for (const auto& b : blocks) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

}  // namespace heed
