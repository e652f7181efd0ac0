#include "engine/hammer/action_script.h"

#include <gtest/gtest.h>

#include "engine/hammer/action_slot.h"

namespace heed {
namespace {

// An implied move sits next to the action that implies it: the lift before
// a carry, the lowering at the end of its manipulation after it, both
// before the next model's lead.
TEST(ActionSlot, ImpliedMovesSitBesideTheirAction) {
  ActionSlotCounter counter;
  const ActionSlot carry = counter.Next();
  const ActionSlot place = counter.Next();
  EXPECT_EQ(carry, ActionSlot::Led(1));
  EXPECT_EQ(place, ActionSlot::Led(2));
  EXPECT_LT(carry.ImpliedBefore(), carry);
  EXPECT_LT(carry, carry.ImpliedAfter());
  EXPECT_LT(carry.ImpliedAfter(), place.ImpliedBefore());
  EXPECT_LT(place.ImpliedBefore(), place);
  EXPECT_NE(carry.ImpliedBefore(), carry);
  EXPECT_EQ(carry.ImpliedAfter().lead(), 1);
  EXPECT_EQ(carry.ImpliedAfter().role(), ActionSlot::Role::kImpliedAfter);
}

RecognizedAction Action(const char* name, int block) {
  RecognizedAction a;
  a.name = name;
  a.args = {block};
  return a;
}

// Actions are recorded when their relevance is settled, which need not be
// the order they took the lead; the script keeps lead order.
TEST(ActionScript, KeepsLeadOrderWhateverTheRecordingOrder) {
  ActionScript script;
  EXPECT_EQ(script.Insert(ActionSlot::Led(2), Action("moveRight", 1)), 0);
  EXPECT_EQ(script.Insert(ActionSlot::Led(5), Action("moveUp", 4)), 1);
  EXPECT_EQ(script.Insert(ActionSlot::Led(2).ImpliedBefore(), Action("moveUp", 1)), 0);
  EXPECT_EQ(script.Insert(ActionSlot::Led(2).ImpliedAfter(), Action("moveDown", 1)), 2);
  ASSERT_EQ(script.actions().size(), 4u);
  EXPECT_EQ(script.actions()[0].ToString(), "moveUp(1)");
  EXPECT_EQ(script.actions()[1].ToString(), "moveRight(1)");
  EXPECT_EQ(script.actions()[2].ToString(), "moveDown(1)");
  EXPECT_EQ(script.actions()[3].ToString(), "moveUp(4)");
  RecognizedAction longer = Action("moveRight", 1);
  longer.end_frame = 90;
  EXPECT_EQ(script.Replace(ActionSlot::Led(2), longer), 1);
  EXPECT_EQ(script.actions()[1].end_frame, 90);
  EXPECT_EQ(script.Replace(ActionSlot::Led(3), longer), -1);  // nothing there
  EXPECT_EQ(script.actions().size(), 4u);
}

}  // namespace
}  // namespace heed
