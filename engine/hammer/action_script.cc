#include "engine/hammer/action_script.h"

#include <algorithm>

namespace heed {

int ActionScript::IndexOf(ActionSlot slot) const {
  auto it = std::lower_bound(slots_.begin(), slots_.end(), slot);
  return static_cast<int>(it - slots_.begin());
}

int ActionScript::Insert(ActionSlot slot, const RecognizedAction& action) {
  const int index = IndexOf(slot);
  actions_.insert(actions_.begin() + index, action);
  slots_.insert(slots_.begin() + index, slot);
  return index;
}

int ActionScript::Replace(ActionSlot slot, const RecognizedAction& action) {
  const int index = IndexOf(slot);
  if (index >= static_cast<int>(slots_.size()) || slots_[index] != slot) return -1;
  actions_[index] = action;
  return index;
}

}  // namespace heed
