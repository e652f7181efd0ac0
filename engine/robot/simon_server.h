#pragma once

#include <functional>
#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/robot/simon_world.h"
#include "engine/task/task_script.h"

namespace heed {

// A fault Simon's stand-in injects, for tests of the robot link.
struct SimonFault {
  enum class Kind {
    kNone,
    kDropAfter,  // close the connection after step `step` is done
    kRefuse,     // refuse step `step` with an injected reason
    kSlow,       // delay every reply by `seconds`
    kMalformed,  // answer a goal or a dry run with a message that is not JSON
  };
  Kind kind = Kind::kNone;
  int step = 0;        // 1-based, for kDropAfter and kRefuse
  double seconds = 0;  // for kSlow
};

// Parses "drop-after:K", "refuse:K", "slow:S" or "malformed".
Status ParseSimonFault(const std::string& text, SimonFault* fault);

struct SimonServerOptions {
  // TCP port on 127.0.0.1 (default 9090, rosbridge's; 0 = any free port,
  // see SimonServer::port()).
  int port = 9090;
  // Time Simon takes per step, between its "started" and "done" feedback
  // (s, default 0.5).
  double step_time_s = 0.5;
  // Where every goal starts: this desk when `use_start_desk`, else the desk
  // in the goal's task script (which then needs block positions). Each goal
  // starts afresh from it, so a test's second send does not inherit the
  // first one's half-done desk.
  bool use_start_desk = false;
  TaskDesk start_desk;
  SimonWorldOptions world;
  SimonFault fault;
  // How the rosbridge server in front of Simon reads a client's messages,
  // its parameter send_action_goals_in_new_thread. kShared (rosbridge's
  // default, false): one reader per client, and a goal runs on it until its
  // result, so that client's next messages (a cancel among them) are read
  // only after the goal has ended. kNew (true): each goal runs on a thread of
  // its own and a cancel is read at once.
  enum class BridgeThreads { kShared, kNew };
  BridgeThreads bridge_threads = BridgeThreads::kShared;
  // Friendlier than a bridge (default false: as rosbridge 2.x is): answers
  // with a "status" message where rosbridge only logs and sends nothing (a
  // message that is not JSON, an unknown op, a missing field, a cancel of no
  // running goal), and names the running goal where a busy action server
  // only rejects ("Action goal was rejected: Simon is busy with goal ID").
  bool lenient = false;
  // Called with a line for every event (connection, goal, step, result), for
  // `heed simon-sim` to print; default none.
  std::function<void(const std::string&)> log;

  bool Check(std::string* error) const;
};

// Simon's stand-in: a rosbridge v2 server on loopback (Qt WebSockets) that
// serves the action /simon/execute_task and the service /simon/check_task
// (engine/robot/rosbridge.h, docs/robot-link.md) on its own model of the
// desk (SimonWorld), answering as rosbridge 2.x in front of a ROS 2 action
// server does: one goal at a time (a second is rejected), feedback per step,
// results with result true and the GoalStatus (4 succeeded, 5 canceled, 6
// aborted, the reason in the result's message), failures of the bridge
// itself as result false with the reason as a string, nothing sent for what
// a bridge only logs, a cancel read when the client's reader is free
// (bridge_threads), and no cancel when a client leaves. Runs on the event
// loop of the thread that created it.
class SimonServer {
 public:
  explicit SimonServer(SimonServerOptions options);
  ~SimonServer();
  SimonServer(const SimonServer&) = delete;
  SimonServer& operator=(const SimonServer&) = delete;

  // Starts listening; fails with the reason (port taken, bad options).
  Status Listen();
  int port() const;
  // "ws://127.0.0.1:PORT".
  std::string url() const;
  // Goals finished (succeeded, refused, canceled or dropped) so far.
  int goals_finished() const;
  // Closes every connection and stops listening.
  void Close();

  // An in-process client (the fuzz target simon_message_fuzzer, tests):
  // Receive() handles a message as one from a WebSocket client, through the
  // same reader; the replies go to `send`.
  int OpenLocalClient(std::function<void(const std::string&)> send);
  void Receive(int client, const std::string& message);
  // As a WebSocket client's disconnect (its running goal goes on).
  void CloseLocalClient(int client);
  // No goal running and no message waiting for a client's reader.
  bool idle() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace heed
