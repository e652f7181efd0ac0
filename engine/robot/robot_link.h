#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "engine/robot/bridge_reply.h"
#include "engine/task/task_script.h"

namespace heed {

// How a conversation with the robot ended. Each failure class has its own
// value (and `heed send` its own exit status, app/send_command.cc).
enum class LinkStatus {
  kOk,
  kBadRequest,          // not the robot's doing: a bad URL, a task that does not serialise
  kUnreachable,         // no connection could be made
  kConnectionLost,      // the connection dropped while waiting for the robot
  kRefused,             // the robot refused a step (or the dry run found one it cannot do)
  kMalformedReply,      // a reply that is not rosbridge JSON, or not what was asked for
  kTimeout,             // no reply within RobotLinkOptions::reply_timeout_s
  kCanceled,            // the goal was canceled (Cancel()): the robot confirmed it
  kFailed,              // the robot reported a failure that is none of the above
  kBridgeFailure,       // the robot's rosbridge server could not run the goal or the dry run, with its
                        // reason: no action server, the goal rejected (a busy robot), heed_interfaces
                        // not installed
  kCancelNotConfirmed,  // Cancel() was sent, and no result came within cancel_wait_s: the robot may
                        // still be moving
  kCancelTooLate,       // Cancel() was sent, but the robot carried out every step before it read it
};
// "ok", "bad request", "unreachable", ...
const char* LinkStatusName(LinkStatus status);

struct RobotLinkOptions {
  // The rosbridge server, "ws://HOST:PORT" (no default; must be ws://).
  std::string url;
  // Longest wait for a connection to open, per attempt (s, default 3).
  double connect_timeout_s = 3.0;
  // Connection attempts before the robot counts as unreachable (default 3);
  // every Check/Send reconnects when the link is down, so a link that was
  // lost works again on the next call.
  int connect_attempts = 3;
  // Pause between attempts (s, default 0.3).
  double retry_delay_s = 0.3;
  // Longest silence while waiting for the robot: for the service response,
  // for the first feedback of a goal and between any two messages of it
  // (s, default 10). It must exceed the robot's time per step.
  double reply_timeout_s = 10.0;
  // Longest wait, after a cancel_action_goal, for the goal's result (s,
  // default 5): after Cancel(), and after the reply timeout (the link cancels
  // the silent goal and waits this long before closing). A rosbridge server
  // with its default send_action_goals_in_new_thread:=false reads the cancel
  // only when the goal has ended.
  double cancel_wait_s = 5.0;

  bool Check(std::string* error) const;
};

struct SendResult {
  LinkStatus status = LinkStatus::kFailed;
  std::string message;  // a person can act on it; names the step for kRefused
  int failed_step = 0;  // 1-based, 0 when no step failed
  int steps_done = 0;   // steps the robot reported "done"
  bool has_desk = false;
  TaskDesk desk;              // the robot's final desk, when it sent one
  bool cancel_sent = false;   // a cancel_action_goal went out (Cancel(), or the reply timeout)
  int cancel_after_step = 0;  // steps reported done when it went out
  bool ok() const { return status == LinkStatus::kOk; }
};

struct CheckResult {
  LinkStatus status = LinkStatus::kFailed;  // kOk when the robot can do the task
  std::string message;
  int step = 0;        // the step it cannot do (1-based), 0 when none
  std::string reason;  // the robot's reason
  bool ok() const { return status == LinkStatus::kOk; }
};

// The rosbridge v2 client that sends a task script to Simon
// (engine/robot/rosbridge.h for the ops). Calls block while they run a local
// Qt event loop, so a QCoreApplication (or QApplication) must exist on the
// calling thread, and the GUI stays live during a Send; other sockets and
// servers on the thread keep being served. Cancel() may be called from any
// thread or from a callback.
class RobotLink {
 public:
  // Throws std::invalid_argument when the options do not Check.
  explicit RobotLink(RobotLinkOptions options);
  ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // Opens the connection (retrying); kOk or kUnreachable with the reason.
  LinkStatus Connect(std::string* message);
  bool connected() const;
  void Disconnect();

  // The robot's dry run of the task (service /simon/check_task).
  CheckResult Check(const ApprovedTask& task);
  // Sends the task as a goal of /simon/execute_task and waits for its
  // result, calling `on_step` for every feedback message.
  SendResult Send(const ApprovedTask& task, const std::function<void(const StepProgress&)>& on_step = {});
  // Asks the robot to cancel the running goal. Send then waits up to
  // cancel_wait_s for the result and returns what happened: kCanceled (the
  // robot stopped; the message says after which step), kCancelTooLate (it
  // had carried out every step), kCancelNotConfirmed (no result in time), or
  // the outcome it reported (a refused step) when that came first.
  void Cancel();

  const RobotLinkOptions& options() const { return options_; }

 private:
  struct Impl;
  RobotLinkOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
