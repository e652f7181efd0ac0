#pragma once

#include <tuple>

namespace heed {

// Where an action stands in the task demo representation, which keeps the
// order in which the actions' models took the lead (eq. 3). Every model
// that takes the lead gets the next lead position (a led slot). A move its
// motion implies without a model leading it sits beside it: the lift or
// lowering that must have come before it (ImpliedBefore: a carry in the air
// was lifted first, a place after a carry was lowered onto the table), and
// the lowering that ends its manipulation after it (ImpliedAfter). Slots
// order by lead position, then before / led / after.
class ActionSlot {
 public:
  enum class Role { kImpliedBefore, kLed, kImpliedAfter };

  // The led slot of the `lead`-th model to take the lead.
  static ActionSlot Led(int lead) { return ActionSlot(lead, Role::kLed); }

  // The slots of the moves implied by this (led) slot's action.
  ActionSlot ImpliedBefore() const { return ActionSlot(lead_, Role::kImpliedBefore); }
  ActionSlot ImpliedAfter() const { return ActionSlot(lead_, Role::kImpliedAfter); }

  int lead() const { return lead_; }
  Role role() const { return role_; }

  bool operator<(const ActionSlot& other) const {
    return std::make_tuple(lead_, static_cast<int>(role_)) <
           std::make_tuple(other.lead_, static_cast<int>(other.role_));
  }
  bool operator==(const ActionSlot& other) const { return lead_ == other.lead_ && role_ == other.role_; }
  bool operator!=(const ActionSlot& other) const { return !(*this == other); }

 private:
  ActionSlot(int lead, Role role) : lead_(lead), role_(role) {}
  int lead_;
  Role role_;
};

// Hands out led slots in lead order.
class ActionSlotCounter {
 public:
  ActionSlot Next() { return ActionSlot::Led(++last_); }

 private:
  int last_ = 0;
};

}  // namespace heed
