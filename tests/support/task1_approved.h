#pragma once

// The paper's first task as an approved task script on the shared examples'
// desk (blocks 4, 2, 3, 1 in a row at y = 0.05 m), for the tests that send a
// task to Simon's stand-in or show it in the robot panel.

#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/task/task_script.h"

namespace heed::testing {

inline ApprovedTask Task1Approved() {
  ApprovedTask t;
  t.name = "task1";
  for (const char* s : {"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)", "moveUp(4)",
                        "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"}) {
    TaskAction a;
    EXPECT_TRUE(ParseAction(s, &a).ok()) << s;
    t.steps.push_back(a);
  }
  for (auto [id, x] : std::vector<std::pair<int, double>>{{4, -0.3}, {2, -0.09}, {3, 0.08}, {1, 0.15}}) {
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

}  // namespace heed::testing
