// Simon's desk model: the primitives' physical meaning, refusals with
// reasons, and what generalises to another layout of the same blocks.
#include "engine/robot/simon_world.h"

#include <cmath>

#include <gtest/gtest.h>

namespace heed {
namespace {

// Four 6 cm blocks in a row at y = 0.05, as in the first shared example.
TaskDesk Row(std::vector<std::pair<int, double>> x_by_id, double y = 0.05) {
  TaskDesk d;
  for (auto [id, x] : x_by_id) {
    DeskBlock b;
    b.id = id;
    b.size_m = 0.06;
    b.has_position = true;
    b.x_m = x;
    b.y_m = y;
    d.blocks.push_back(b);
  }
  return d;
}

std::vector<TaskAction> Parse(std::vector<std::string> texts) {
  std::vector<TaskAction> steps;
  for (const std::string& t : texts) {
    TaskAction a;
    EXPECT_TRUE(ParseAction(t, &a).ok()) << t;
    steps.push_back(a);
  }
  return steps;
}

const std::vector<std::string> kTask1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                         "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};

Status RunAll(SimonWorld* w, const std::vector<TaskAction>& steps) {
  for (size_t i = 0; i < steps.size(); ++i) {
    Status s = w->Step(steps, i);
    if (!s.ok()) return Status::Error("step " + std::to_string(i + 1) + ": " + s.message());
  }
  return w->Finish();
}

TEST(SimonWorld, MovesRaiseCarryAndLowerTheHeldBlock) {
  SimonWorld w(Row({{1, 0.15}, {4, -0.3}}));
  const auto steps = Parse({"moveUp(1)", "moveLeft(1)", "moveDown(1)"});
  ASSERT_TRUE(w.Step(steps, 0).ok());
  EXPECT_EQ(w.held_block(), 1);
  EXPECT_NEAR(w.FindBlock(1)->z_m, 0.03 + SimonWorldOptions().lift_height_m, 1e-12);
  ASSERT_TRUE(w.Step(steps, 1).ok());
  // No place ends this carry: it goes the nominal distance.
  EXPECT_NEAR(w.FindBlock(1)->x_m, 0.15 - SimonWorldOptions().carry_step_m, 1e-12);
  ASSERT_TRUE(w.Step(steps, 2).ok());
  EXPECT_NEAR(w.FindBlock(1)->z_m, 0.03, 1e-12);
  EXPECT_FALSE(w.raised());
}

TEST(SimonWorld, PlaceSetsTheBlockBesideItsReferenceAtTheGap) {
  SimonWorld w(Row({{4, -0.3}, {2, -0.09}, {3, 0.08}, {1, 0.15}}));
  ASSERT_TRUE(RunAll(&w, Parse(kTask1)).ok());
  // 1 right of 4, then 4 right of 1: each half a block plus the 2 cm gap.
  EXPECT_NEAR(w.FindBlock(1)->x_m, -0.3 + 0.08, 1e-12);
  EXPECT_NEAR(w.FindBlock(4)->x_m, -0.22 + 0.08, 1e-12);
  EXPECT_NEAR(w.FindBlock(4)->y_m, 0.05, 1e-12);
  EXPECT_EQ(w.held_block(), -1);
  EXPECT_NEAR(w.Desk().FindBlock(1)->x_m, -0.22, 1e-12);
}

TEST(SimonWorld, RefusalsSayWhyAndChangeNothing) {
  SimonWorld w(Row({{1, 0.15}, {4, -0.3}, {2, 0.0}}));
  auto refuse = [&](std::vector<std::string> texts, size_t at) {
    SimonWorld copy = w;
    const auto steps = Parse(texts);
    for (size_t i = 0; i < at; ++i) EXPECT_TRUE(copy.Step(steps, i).ok()) << texts[i];
    const double x = copy.FindBlock(1)->x_m;
    Status s = copy.Step(steps, at);
    EXPECT_FALSE(s.ok()) << texts[at];
    EXPECT_EQ(copy.FindBlock(1)->x_m, x);
    return s.message();
  };
  EXPECT_EQ(refuse({"moveUp(7)"}, 0), "unknown block 7 (the desk has blocks 1, 4, 2)");
  EXPECT_EQ(refuse({"moveLeft(1)"}, 0), "block 1 is not held (the hand is empty)");
  EXPECT_EQ(refuse({"moveUp(4)", "placeRightOf(1,2)"}, 1), "block 1 is not held (the hand holds block 4)");
  EXPECT_EQ(refuse({"moveUp(1)", "moveUp(4)"}, 1),
            "the hand holds block 1 in the air; it cannot grasp block 4");
  // 4 goes right of 2 (x = 0.08); the spot left of 4 is then 2's own.
  EXPECT_NE(refuse({"moveUp(4)", "placeRightOf(4,2)", "moveUp(1)", "placeLeftOf(1,4)"}, 3)
                .find("the spot left of block 4 at (0.000, 0.050) m is occupied by block 2"),
            std::string::npos);
  SimonWorld edge(Row({{1, 0.5}, {4, 0.5}}, -0.3));
  const auto off = Parse({"moveUp(1)", "placeRightOf(1,4)"});
  ASSERT_TRUE(edge.Step(off, 0).ok());
  Status s = edge.Step(off, 1);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("the spot right of block 4 is off the table"), std::string::npos) << s.message();
}

TEST(SimonWorld, CarryTowardsAPlaceMustGoItsWay) {
  SimonWorld w(Row({{1, 0.15}, {4, -0.3}}));
  const auto steps = Parse({"moveUp(1)", "moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"});
  ASSERT_TRUE(w.Step(steps, 0).ok());
  Status s = w.Step(steps, 1);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find("moveRight(1) carries block 1 away from where placeRightOf(1,4) (step 4) puts it"),
      std::string::npos)
      << s.message();
}

TEST(SimonWorld, PlacesGeneraliseToAnotherLayoutOfTheSameBlocks) {
  // The same task on blocks set out differently: every place relation still
  // holds at the end, at the new positions.
  SimonWorld w(Row({{4, 0.2}, {2, -0.4}, {3, 0.45}, {1, 0.0}}, -0.1));
  const auto steps = Parse(kTask1);
  // The carry of 1 to the right of 4 now goes right, not left as taught:
  // the absolute move does not generalise, so the taught moveLeft(1) is refused.
  DryRunResult taught = DryRun(w, steps);
  EXPECT_FALSE(taught.status.ok());
  EXPECT_EQ(taught.failed_step, 2);
  // Without the absolute carries the relational task carries over.
  const auto relational = Parse({"moveUp(1)", "placeRightOf(1,4)", "moveUp(4)", "placeRightOf(4,1)"});
  ASSERT_TRUE(DryRun(w, relational).status.ok());
  ASSERT_TRUE(RunAll(&w, relational).ok());
  EXPECT_NEAR(w.FindBlock(1)->x_m, 0.28, 1e-12);
  EXPECT_NEAR(w.FindBlock(4)->x_m, 0.36, 1e-12);
  EXPECT_NEAR(w.FindBlock(4)->y_m, -0.1, 1e-12);
}

TEST(SimonWorld, DryRunNamesTheStepAndMovesNothing) {
  SimonWorld w(Row({{1, 0.15}, {4, -0.3}}));
  const DryRunResult r = DryRun(w, Parse({"moveUp(1)", "placeRightOf(1,4)", "moveUp(9)"}));
  EXPECT_FALSE(r.status.ok());
  EXPECT_EQ(r.failed_step, 3);
  EXPECT_NE(r.status.message().find("unknown block 9"), std::string::npos);
  EXPECT_EQ(w.FindBlock(1)->x_m, 0.15);
  EXPECT_EQ(w.held_block(), -1);
}

TEST(SimonWorld, OptionsAndDeskAreChecked) {
  SimonWorldOptions bad;
  bad.carry_step_m = 0;
  std::string why;
  EXPECT_FALSE(bad.Check(&why));
  EXPECT_NE(why.find("carry_step_m"), std::string::npos);
  EXPECT_THROW(SimonWorld(Row({{1, 0}}), bad), std::invalid_argument);
  TaskDesk no_positions = Row({{1, 0}});
  no_positions.blocks[0].has_position = false;
  EXPECT_THROW(SimonWorld{no_positions}, std::invalid_argument);
}

// Issue 23: an impossible desk (two blocks in one place, a block off the
// table) was taken as Simon's start; CheckSimonDesk refuses it, naming the
// blocks (SimonServerOptions::Check and every goal's desk go through it).
TEST(SimonWorld, AnImpossibleDeskIsRefusedNamingTheBlocks) {
  const SimonWorldOptions o;
  EXPECT_TRUE(CheckSimonDesk(Row({{4, -0.3}, {2, -0.09}, {3, 0.08}, {1, 0.15}}), o).ok());
  // Set down a centimetre into a neighbour, as a teacher's hand does: allowed.
  EXPECT_TRUE(CheckSimonDesk(Row({{1, 0.0}, {2, 0.05}}), o).ok());
  EXPECT_EQ(CheckSimonDesk(Row({{1, 0.0}, {2, 0.02}}), o).message(),
            "block 2 at (0.020, 0.050) m overlaps block 1 at (0.000, 0.050) m: two blocks cannot stand in "
            "one place");
  EXPECT_EQ(CheckSimonDesk(Row({{1, 0.0}, {2, 0.59}}), o).message(),
            "block 2 at (0.590, 0.050) m stands off the table (1.200 x 0.800 m)");
  EXPECT_EQ(CheckSimonDesk(Row({{1, 0.0}, {1, 0.3}}), o).message(), "block 1 is on the desk twice");
  TaskDesk no_size = Row({{1, 0.0}});
  no_size.blocks[0].size_m = 0;
  EXPECT_EQ(CheckSimonDesk(no_size, o).message(), "block 1 has no finite positive size");
  TaskDesk nan = Row({{1, 0.0}});
  nan.blocks[0].x_m = std::nan("");
  EXPECT_FALSE(CheckSimonDesk(nan, o).ok());
}

}  // namespace
}  // namespace heed
