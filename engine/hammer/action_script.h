#pragma once

#include <vector>

#include "engine/hammer/action_slot.h"
#include "engine/hammer/recognized_action.h"

namespace heed {

// The task demo representation (paper, section III-B.3) as it is recorded:
// the recorded actions in the order of their slots (the order their models
// took the lead), whatever order they were recorded in.
class ActionScript {
 public:
  // Records `action` at `slot`; returns its index in actions().
  int Insert(ActionSlot slot, const RecognizedAction& action);
  // Replaces the action recorded at `slot` (an action extended by a
  // hesitation's continuation); returns its index, or -1 (and changes
  // nothing) when no action is recorded there.
  int Replace(ActionSlot slot, const RecognizedAction& action);

  const std::vector<RecognizedAction>& actions() const { return actions_; }

 private:
  // The index of `slot`, or of the first later slot.
  int IndexOf(ActionSlot slot) const;

  std::vector<RecognizedAction> actions_;
  std::vector<ActionSlot> slots_;  // of each of actions_
};

}  // namespace heed
