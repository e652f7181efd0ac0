#pragma once

#include <string>

namespace heed {

// Simon's ROS 2 interface as a driver for it would declare it, and the
// rosbridge v2 protocol ops Heed uses to reach it (ROSBRIDGE_PROTOCOL.md of
// the rosbridge suite, sections 3.2.8-3.2.15; docs/robot-link.md):
//   send_action_goal   {op, id, action, action_type, args, feedback}
//   action_feedback    {op, id, action, values}
//   action_result      {op, id, action, values, status, result}
//   cancel_action_goal {op, id, action}
//   call_service       {op, id, service, type, args}
//   service_response   {op, id, service, values, result}
//   status             {op, id, level, msg}   (protocol-level errors)
namespace rosbridge {

// Action: goal {task_json}, feedback {step, total, action, state},
// result {success, message, failed_step, desk_json}.
inline constexpr char kExecuteTaskAction[] = "/simon/execute_task";
inline constexpr char kExecuteTaskType[] = "heed_interfaces/action/ExecuteTask";
// Service: request {task_json}, response {ok, step, reason}; moves nothing.
inline constexpr char kCheckTaskService[] = "/simon/check_task";
inline constexpr char kCheckTaskType[] = "heed_interfaces/srv/CheckTask";

// action_msgs/msg/GoalStatus, as action_result's "status" carries it.
inline constexpr int kStatusUnknown = 0;
inline constexpr int kStatusAccepted = 1;
inline constexpr int kStatusExecuting = 2;
inline constexpr int kStatusCanceling = 3;
inline constexpr int kStatusSucceeded = 4;
inline constexpr int kStatusCanceled = 5;
inline constexpr int kStatusAborted = 6;

// The rosbridge server's default port.
inline constexpr int kDefaultPort = 9090;

}  // namespace rosbridge
}  // namespace heed
