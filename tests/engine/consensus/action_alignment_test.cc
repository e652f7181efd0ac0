// The alignment's costs know the primitives, and the multiple alignment
// puts each demonstration's actions where the others read the same step.
#include "engine/consensus/action_alignment.h"

#include <gtest/gtest.h>

namespace heed {
namespace {

TaskAction A(const std::string& text) {
  TaskAction a;
  EXPECT_TRUE(ParseAction(text, &a).ok()) << text;
  return a;
}

std::vector<TaskAction> Seq(const std::vector<std::string>& texts) {
  std::vector<TaskAction> s;
  for (const std::string& t : texts) s.push_back(A(t));
  return s;
}

TEST(SubstitutionCost, KnowsThePrimitives) {
  const AlignmentCosts c;
  EXPECT_EQ(SubstitutionCost(A("moveUp(1)"), A("moveUp(1)"), c), 0);
  EXPECT_EQ(SubstitutionCost(A("moveUp(1)"), A("moveUp(3)"), c), c.other_block);
  EXPECT_EQ(SubstitutionCost(A("placeRightOf(1,4)"), A("placeRightOf(3,4)"), c), c.other_block);
  EXPECT_EQ(SubstitutionCost(A("placeRightOf(1,4)"), A("placeLeftOf(1,3)"), c), c.other_reference);
  EXPECT_EQ(SubstitutionCost(A("placeRightOf(1,4)"), A("placeRightOf(1,3)"), c), c.other_reference);
  EXPECT_EQ(SubstitutionCost(A("placeRightOf(1,4)"), A("placeLeftOf(1,4)"), c), c.other_side);
  EXPECT_EQ(SubstitutionCost(A("moveLeft(1)"), A("moveRight(1)"), c), c.opposite_direction);
  EXPECT_EQ(SubstitutionCost(A("moveUp(1)"), A("moveDown(1)"), c), c.opposite_direction);
  EXPECT_EQ(SubstitutionCost(A("moveUp(1)"), A("moveLeft(1)"), c), c.other_direction);
  EXPECT_EQ(SubstitutionCost(A("moveDown(1)"), A("placeRightOf(1,4)"), c), c.unrelated);
  EXPECT_EQ(SubstitutionCost(A("moveLeft(1)"), A("moveRight(4)"), c), c.unrelated);
  // Symmetric.
  EXPECT_EQ(SubstitutionCost(A("placeLeftOf(1,3)"), A("placeRightOf(1,4)"), c), c.other_reference);
  // Every related pair is cheaper than two gaps, an unrelated one is not.
  for (double cost :
       {c.other_block, c.other_reference, c.other_side, c.opposite_direction, c.other_direction}) {
    EXPECT_LT(cost, 2 * c.gap);
  }
  EXPECT_GT(c.unrelated, 2 * c.gap);
}

TEST(AlignmentDistance, CountsGapsAndSubstitutions) {
  const AlignmentCosts c;
  const auto task = Seq({"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)"});
  EXPECT_EQ(AlignmentDistance(task, task, c), 0);
  EXPECT_DOUBLE_EQ(AlignmentDistance(task, Seq({"moveUp(1)", "moveLeft(1)", "moveDown(1)"}), c), c.gap);
  EXPECT_DOUBLE_EQ(
      AlignmentDistance(task, Seq({"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeLeftOf(1,3)"}), c),
      c.other_reference);
  // An unrelated pair in one place costs two gaps, not a substitution.
  EXPECT_DOUBLE_EQ(AlignmentDistance(Seq({"moveDown(1)"}), Seq({"placeRightOf(3,4)"}), c), 2 * c.gap);
}

TEST(AlignSequences, PutsEveryActionWhereTheOthersReadTheSameStep) {
  const std::vector<std::vector<TaskAction>> seqs = {
      Seq({"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)"}),
      Seq({"moveUp(1)", "moveLeft(1)", "moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"}),
      Seq({"moveUp(1)", "moveLeft(1)", "moveDown(1)"}),
  };
  const MultipleAlignment m = AlignSequences(seqs);
  ASSERT_EQ(m.columns.size(), 5u);
  EXPECT_EQ(m.columns[0], (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(m.columns[1], (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(m.columns[2], (std::vector<int>{-1, 2, -1}));  // the extra move
  EXPECT_EQ(m.columns[3], (std::vector<int>{2, 3, 2}));
  EXPECT_EQ(m.columns[4], (std::vector<int>{3, 4, -1}));  // the lost place
  // Every action in exactly one column, in its own order.
  for (size_t s = 0; s < seqs.size(); ++s) {
    int next = 0;
    for (const auto& col : m.columns) {
      if (col[s] < 0) continue;
      EXPECT_EQ(col[s], next);
      ++next;
    }
    EXPECT_EQ(next, static_cast<int>(seqs[s].size()));
  }
}

TEST(AlignSequences, RefusesInvalidCosts) {
  AlignmentCosts c;
  c.gap = -1;
  std::string error;
  EXPECT_FALSE(c.Check(&error));
  EXPECT_NE(error.find("gap"), std::string::npos);
  EXPECT_THROW(AlignSequences({{A("moveUp(1)")}}, c), std::invalid_argument);
}

}  // namespace
}  // namespace heed
