#pragma once

// Approved task scripts for the tests that send a task to Simon's stand-in
// or show it in the robot panel; among them the paper's first task on the
// shared examples' desk (blocks 4, 2, 3, 1 in a row at y = 0.05 m).

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/task/task_script.h"

namespace heed::testing {

// An approved task named `name` of the given steps on a desk of 6 cm blocks
// at y = 0.05 m, each (id, x in metres).
inline ApprovedTask ApprovedTaskOf(const std::string& name, const std::vector<std::string>& steps,
                                   const std::vector<std::pair<int, double>>& blocks_at_x) {
  ApprovedTask t;
  t.name = name;
  for (const std::string& s : steps) {
    TaskAction a;
    EXPECT_TRUE(ParseAction(s, &a).ok()) << s;
    t.steps.push_back(a);
  }
  for (auto [id, x] : blocks_at_x) {
    DeskBlock b;
    b.id = id;
    b.size_m = 0.06;
    b.has_position = true;
    b.x_m = x;
    b.y_m = 0.05;
    t.desk.blocks.push_back(b);
  }
  return t;
}

inline ApprovedTask Task1Approved() {
  return ApprovedTaskOf("task1",
                        {"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)", "moveUp(4)",
                         "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"},
                        {{4, -0.3}, {2, -0.09}, {3, 0.08}, {1, 0.15}});
}

}  // namespace heed::testing
