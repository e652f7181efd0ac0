#pragma once

#include <string>

#include "engine/task/task_script.h"

namespace heed {

// One feedback message of a running goal.
struct StepProgress {
  int step = 0;  // 1-based
  int total = 0;
  std::string action;  // "moveUp(1)"
  std::string state;   // "started" or "done"
};

// What one message from the robot's rosbridge server means to the goal
// RobotLink waits on (docs/robot-link.md, "What a bridge sends"). The reader
// is the whole of RobotLink's trust boundary: it never throws, whatever the
// text (the fuzz target robot_reply_fuzzer feeds it).
struct GoalReply {
  enum class Kind {
    kOther,          // not about this goal: another goal's or request's late message, a status below
                     // "error"; ignored (`text` says what it was)
    kFeedback,       // `progress`
    kResult,         // the action ended: `status` (GoalStatus) and the result fields
    kBridgeFailure,  // action_result with result false and `values` a string: the bridge could not
                     // run the goal (no action server, goal rejected, interface package missing); `text`
    kBridgeError,    // a status message of level "error": `text`
    kMalformed,      // not rosbridge JSON, or not the shape asked for: `text`
  };
  Kind kind = Kind::kOther;
  std::string text;
  StepProgress progress;
  int status = 0;
  bool success = false;
  std::string message;
  int failed_step = 0;
  bool has_desk = false;
  TaskDesk desk;
};
GoalReply ReadGoalReply(const std::string& text, const std::string& goal_id);

// The same for the dry run's service call.
struct ServiceReply {
  enum class Kind { kOther, kVerdict, kBridgeFailure, kBridgeError, kMalformed };
  Kind kind = Kind::kOther;
  std::string text;
  bool ok = false;  // for kVerdict: CheckTask's response
  int step = 0;
  std::string reason;
};
ServiceReply ReadServiceReply(const std::string& text, const std::string& request_id);

}  // namespace heed
