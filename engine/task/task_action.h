#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace heed {

// One step of a task as the robot executes it: a primitive action name
// (paper, section III-B.1) and its block ids.
struct TaskAction {
  std::string name;       // "moveUp", ..., "placeRightOf"
  std::vector<int> args;  // {b} for moves, {a, b} for places

  // "moveUp(1)", "placeRightOf(1,4)".
  std::string ToString() const;
  bool operator==(const TaskAction& other) const { return name == other.name && args == other.args; }
  bool operator!=(const TaskAction& other) const { return !(*this == other); }
};

// Checks that the name is one of the six primitives and the arguments fit
// it (one block id for moves, two different ids for places, ids >= 0).
// The message says what is wrong, e.g. "placeRightOf takes 2 block ids, got 1".
Status ValidateAction(const TaskAction& action);

// Parses "moveUp(1)" or "placeRightOf(1, 4)" (spaces allowed) and validates
// the result.
Status ParseAction(const std::string& text, TaskAction* action);

}  // namespace heed
