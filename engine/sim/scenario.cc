#include "engine/sim/scenario.h"

namespace heed {

const char* StepKindName(StepSpec::Kind kind) {
  switch (kind) {
    case StepSpec::Kind::kGrasp:
      return "grasp";
    case StepSpec::Kind::kLift:
      return "lift";
    case StepSpec::Kind::kCarry:
      return "carry";
    case StepSpec::Kind::kSlide:
      return "slide";
    case StepSpec::Kind::kLower:
      return "lower";
    case StepSpec::Kind::kRelease:
      return "release";
    case StepSpec::Kind::kShake:
      return "shake";
    case StepSpec::Kind::kPause:
      return "pause";
    case StepSpec::Kind::kNudge:
      return "nudge";
    case StepSpec::Kind::kBump:
      return "bump";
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
