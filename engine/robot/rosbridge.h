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

// The largest WebSocket message either side accepts or sends (bytes): 10 MiB,
// what rosbridge_websocket accepts unless its `max_message_size` parameter
// says otherwise (tornado's default websocket_max_message_size). A task
// script of a real desk is a few kilobytes; a message beyond this is refused
// with the limit named (docs/robot-link.md, "Limits") before it is buffered
// or parsed.
inline constexpr long long kMaxMessageBytes = 10LL * 1024 * 1024;

// The field names of heed_interfaces (heed_interfaces/action/ExecuteTask.action,
// srv/CheckTask.srv); the test heed_robot_interface_test reads those files
// and checks these, and what the client and simon-sim send, against them.
inline constexpr char kFieldTaskJson[] = "task_json";      // goal, request: string
inline constexpr char kFieldSuccess[] = "success";         // result: bool
inline constexpr char kFieldMessage[] = "message";         // result: string
inline constexpr char kFieldFailedStep[] = "failed_step";  // result: int32
inline constexpr char kFieldDeskJson[] = "desk_json";      // result: string
inline constexpr char kFieldStep[] = "step";               // feedback, response: int32
inline constexpr char kFieldTotal[] = "total";             // feedback: int32
inline constexpr char kFieldAction[] = "action";           // feedback: string
inline constexpr char kFieldState[] = "state";             // feedback: string
inline constexpr char kFieldOk[] = "ok";                   // response: bool
inline constexpr char kFieldReason[] = "reason";           // response: string

}  // namespace rosbridge
}  // namespace heed
