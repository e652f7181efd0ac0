#pragma once

#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/status.h"
#include "engine/task/task_action.h"

namespace heed {

// The format tag of a JSON task script.
inline constexpr char kTaskScriptFormat[] = "heed-task/1";

// The task the teacher approved: what goes to the robot.
struct ApprovedTask {
  std::string name;
  std::vector<int> registered;  // blocks registered by shaking, sorted
  std::vector<TaskAction> steps;
};

// The JSON task script:
//   {"format":"heed-task/1","name":...,"registered":[4],
//    "steps":[{"action":"moveUp","args":[1]}, ...]}
std::string TaskScriptToJson(const ApprovedTask& task);

// The text task script: one action per line ("moveUp(1)"), after two
// comment lines giving the name and the registered blocks:
//   # task: task1
//   # registered: 4
std::string TaskScriptToText(const ApprovedTask& task);

struct TaskScriptResult {
  Status status;
  ApprovedTask task;
};

// Parse a task script. `source` names it in messages (a file path); an
// error reads "<source>: <JSON path or line>: <reason>", e.g.
// "task.json: steps[2].args: placeRightOf takes 2 block ids, got 1".
TaskScriptResult ParseTaskScriptJson(const std::string& text, const std::string& source);
TaskScriptResult ParseTaskScriptText(const std::string& text, const std::string& source);

// Reads a task script file: JSON when the path ends in ".json", text
// otherwise.
TaskScriptResult ReadTaskScriptFile(const std::string& path);

// Writes a task script file (JSON for ".json", text otherwise) atomically.
Status WriteTaskScriptFile(const std::string& path, const ApprovedTask& task);



}  // namespace heed
