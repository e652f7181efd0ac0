#include "engine/robot/simon_server.h"

#include <QHostAddress>
#include <QPointer>
#include <QTimer>
#include <QWebSocket>
#include <QWebSocketServer>
#include <nlohmann/json.hpp>

#include "engine/robot/rosbridge.h"

namespace heed {

namespace {

using Json = nlohmann::json;

int Ms(double s) { return static_cast<int>(s * 1000.0 + 0.5); }

bool ParseCount(const std::string& text, int* out) {
  if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  *out = std::stoi(text);
  return *out >= 1;
}

// The goal's or request's "args": an object, or a list holding one (the
// protocol text allows both).
const Json* ArgsObject(const Json& m) {
  if (!m.contains("args")) return nullptr;
  const Json& a = m["args"];
  if (a.is_object()) return &a;
  if (a.is_array() && a.size() == 1 && a[0].is_object()) return &a[0];
  return nullptr;
}

}  // namespace

Status ParseSimonFault(const std::string& text, SimonFault* fault) {
  SimonFault f;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string value = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind == "drop-after" || kind == "refuse") {
    f.kind = kind == "refuse" ? SimonFault::Kind::kRefuse : SimonFault::Kind::kDropAfter;
    if (!ParseCount(value, &f.step)) return Status::Error("--fault " + text + ": expected " + kind + ":K with a step K >= 1");
  } else if (kind == "slow") {
    f.kind = SimonFault::Kind::kSlow;
    try {
      size_t used = 0;
      f.seconds = std::stod(value, &used);
      if (used != value.size() || !(f.seconds > 0)) throw std::invalid_argument(value);
    } catch (const std::exception&) {
      return Status::Error("--fault " + text + ": expected slow:S with seconds S > 0");
    }
  } else if (kind == "malformed" && value.empty()) {
    f.kind = SimonFault::Kind::kMalformed;
  } else {
    return Status::Error("--fault " + text + ": expected drop-after:K, refuse:K, slow:S or malformed");
  }
  *fault = f;
  return Status::Ok();
}

bool SimonServerOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (port < 0 || port > 65535) return fail("port must be 0..65535, got " + std::to_string(port));
  if (!(step_time_s >= 0)) return fail("step_time_s must be >= 0");
  if (use_start_desk && !start_desk.HasPositions()) return fail("start_desk: every block needs a position");
  std::string why;
  if (!world.Check(&why)) return fail("world: " + why);
  return true;
}

struct SimonServer::Impl {
  SimonServerOptions options;
  QWebSocketServer server{"heed simon-sim", QWebSocketServer::NonSecureMode};
  std::vector<QPointer<QWebSocket>> clients;
  int goals_finished = 0;

  // The one goal Simon works on.
  struct Goal {
    bool active = false;
    int serial = 0;
    std::string id;
    bool feedback = false;  // the goal's "feedback" flag (protocol default false)
    QPointer<QWebSocket> socket;
    ApprovedTask task;
    std::unique_ptr<SimonWorld> world;
    size_t next = 0;
  } goal;

  void Log(const std::string& line) {
    if (options.log) options.log(line);
  }

  void Reply(QPointer<QWebSocket> socket, const std::string& text) {
    if (!socket) return;
    if (options.fault.kind == SimonFault::Kind::kSlow) {
      QTimer::singleShot(Ms(options.fault.seconds), &server, [socket, text] {
        if (socket) socket->sendTextMessage(QString::fromStdString(text));
      });
    } else {
      socket->sendTextMessage(QString::fromStdString(text));
    }
  }
  void Reply(QPointer<QWebSocket> socket, const Json& j) { Reply(socket, j.dump()); }

  // The desk a task starts on, or the reason there is none.
  Status StartDesk(const ApprovedTask& task, TaskDesk* desk) const {
    if (options.use_start_desk) {
      *desk = options.start_desk;
      return Status::Ok();
    }
    if (!task.desk.HasPositions()) {
      return Status::Error("the task script's desk has no block positions, and simon-sim was started without "
                           "--scenario: Simon does not know where the blocks stand");
    }
    *desk = task.desk;
    return Status::Ok();
  }

  Status ReadTask(const Json& m, const std::string& what, ApprovedTask* task) const {
    const Json* args = ArgsObject(m);
    if (!args || !args->contains("task_json") || !(*args)["task_json"].is_string()) {
      return Status::Error(what + ": args: expected {\"task_json\": string}");
    }
    TaskScriptResult parsed = ParseTaskScriptJson((*args)["task_json"].get<std::string>(), what + " task_json");
    if (!parsed.status.ok()) return parsed.status;
    *task = std::move(parsed.task);
    return Status::Ok();
  }

  Json ResultValues(bool success, const std::string& message, int failed_step) const {
    return {{"success", success},
            {"message", message},
            {"failed_step", failed_step},
            {"desk_json", goal.world ? TaskDeskToJson(goal.world->Desk()) : std::string()}};
  }

  void SendResult(QPointer<QWebSocket> socket, const std::string& id, int status, bool result, const Json& values) {
    Reply(socket, Json{{"op", "action_result"},
                       {"id", id},
                       {"action", rosbridge::kExecuteTaskAction},
                       {"values", values},
                       {"status", status},
                       {"result", result}});
  }

  void EndGoal(int status, bool result, bool success, const std::string& message, int failed_step) {
    SendResult(goal.socket, goal.id, status, result, ResultValues(success, message, failed_step));
    goal.active = false;
    ++goals_finished;
    Log("goal " + goal.id + ": " + message);
  }

  void Feedback(size_t k, const char* state) {
    Log("step " + std::to_string(k + 1) + "/" + std::to_string(goal.task.steps.size()) + " " +
        goal.task.steps[k].ToString() + " " + state);
    if (!goal.feedback) return;
    Reply(goal.socket, Json{{"op", "action_feedback"},
                            {"id", goal.id},
                            {"action", rosbridge::kExecuteTaskAction},
                            {"values",
                             {{"step", static_cast<int>(k) + 1},
                              {"total", static_cast<int>(goal.task.steps.size())},
                              {"action", goal.task.steps[k].ToString()},
                              {"state", state}}}});
  }

  bool Current(int serial) const { return goal.active && goal.serial == serial && goal.socket; }

  void RunStep(int serial) {
    if (!Current(serial)) return;
    const size_t k = goal.next;
    if (k == goal.task.steps.size()) {
      Status finished = goal.world->Finish();
      if (!finished.ok()) {
        const int n = static_cast<int>(k);
        return EndGoal(rosbridge::kStatusAborted, false, false, finished.message(), n);
      }
      return EndGoal(rosbridge::kStatusSucceeded, true, true,
                     "carried out " + std::to_string(k) + " step(s)", 0);
    }
    Feedback(k, "started");
    QTimer::singleShot(Ms(options.step_time_s), &server, [this, serial] { ExecuteStep(serial); });
  }

  void ExecuteStep(int serial) {
    if (!Current(serial)) return;
    const size_t k = goal.next;
    const int step = static_cast<int>(k) + 1;
    Status s = options.fault.kind == SimonFault::Kind::kRefuse && options.fault.step == step
                   ? Status::Error("injected fault: Simon refuses step " + std::to_string(step))
                   : goal.world->Step(goal.task.steps, k);
    if (!s.ok()) {
      // The reason alone: failed_step says which step.
      return EndGoal(rosbridge::kStatusAborted, false, false, s.message(), step);
    }
    Feedback(k, "done");
    ++goal.next;
    if (options.fault.kind == SimonFault::Kind::kDropAfter && options.fault.step == step) {
      Log("injected fault: dropping the connection after step " + std::to_string(step));
      goal.active = false;
      ++goals_finished;
      QPointer<QWebSocket> socket = goal.socket;
      // After the feedback so far has gone out (a slow fault delays it).
      const int delay = options.fault.kind == SimonFault::Kind::kSlow ? Ms(options.fault.seconds) : 0;
      QTimer::singleShot(delay, &server, [socket] {
        if (!socket) return;
        socket->flush();  // the feedback so far reaches the client, then the link drops
        socket->abort();
      });
      return;
    }
    QTimer::singleShot(0, &server, [this, serial] { RunStep(serial); });
  }

  void StartGoal(QWebSocket* socket, const Json& m) {
    const std::string id = m.contains("id") && m["id"].is_string() ? m["id"].get<std::string>() : "goal";
    auto refuse_goal = [&](const std::string& message) {
      SendResult(socket, id, rosbridge::kStatusAborted, false,
                 Json{{"success", false}, {"message", message}, {"failed_step", 0}, {"desk_json", ""}});
      ++goals_finished;
      Log("goal " + id + " refused: " + message);
    };
    if (m.value("action", std::string()) != rosbridge::kExecuteTaskAction) {
      return refuse_goal("unknown action \"" + m.value("action", std::string()) + "\"; Simon serves " +
                         rosbridge::kExecuteTaskAction);
    }
    if (goal.active) return refuse_goal("Simon is busy with goal " + goal.id);
    if (options.fault.kind == SimonFault::Kind::kMalformed) {
      Log("injected fault: answering goal " + id + " with a malformed message");
      Reply(socket, "{\"op\": \"action_feedback\", \"id\": \"" + id + "\", \"values\": {\"step\": 1,");
      return;
    }
    ApprovedTask task;
    TaskDesk desk;
    Status s = ReadTask(m, "goal " + id, &task);
    if (s.ok()) s = StartDesk(task, &desk);
    if (!s.ok()) return refuse_goal(s.message());
    goal.active = true;
    ++goal.serial;
    goal.id = id;
    goal.feedback = m.contains("feedback") && m["feedback"].is_boolean() && m["feedback"].get<bool>();
    goal.socket = socket;
    goal.task = std::move(task);
    goal.world = std::make_unique<SimonWorld>(desk, options.world);
    goal.next = 0;
    Log("goal " + id + ": " + std::to_string(goal.task.steps.size()) + " step(s) of task \"" + goal.task.name + "\"");
    const int serial = goal.serial;
    QTimer::singleShot(0, &server, [this, serial] { RunStep(serial); });
  }

  void CancelGoal(QWebSocket* socket, const Json& m) {
    const std::string id = m.value("id", std::string());
    if (!goal.active || goal.id != id) {
      Reply(socket, Json{{"op", "status"}, {"id", id}, {"level", "warning"}, {"msg", "no running goal " + id + " to cancel"}});
      return;
    }
    EndGoal(rosbridge::kStatusCanceled, true, false,
            "canceled after " + std::to_string(goal.next) + " of " + std::to_string(goal.task.steps.size()) + " step(s)",
            0);
  }

  void CheckTask(QWebSocket* socket, const Json& m) {
    const std::string id = m.value("id", std::string());
    const std::string service = m.value("service", std::string());
    if (service != rosbridge::kCheckTaskService) {
      Reply(socket, Json{{"op", "service_response"}, {"id", id}, {"service", service}, {"result", false},
                         {"values", "unknown service \"" + service + "\"; Simon serves " + rosbridge::kCheckTaskService}});
      return;
    }
    if (options.fault.kind == SimonFault::Kind::kMalformed) {
      Reply(socket, std::string("{\"op\": \"service_response\", \"id\": \"") + id + "\", \"values\": [");
      return;
    }
    ApprovedTask task;
    TaskDesk desk;
    Status s = ReadTask(m, "request " + id, &task);
    if (s.ok()) s = StartDesk(task, &desk);
    Json values;
    if (!s.ok()) {
      values = {{"ok", false}, {"step", 0}, {"reason", s.message()}};
    } else {
      DryRunResult r = DryRun(SimonWorld(desk, options.world), task.steps);
      values = {{"ok", r.ok}, {"step", r.failed_step}, {"reason", r.reason}};
    }
    Log("dry run " + id + ": " + (values["ok"].get<bool>() ? std::string("ok")
                                                           : "step " + std::to_string(values["step"].get<int>()) + ": " +
                                                                 values["reason"].get<std::string>()));
    Reply(socket, Json{{"op", "service_response"}, {"id", id}, {"service", service}, {"values", values}, {"result", true}});
  }

  void OnText(QWebSocket* socket, const QString& text) {
    Json m;
    try {
      m = Json::parse(text.toStdString());
    } catch (const nlohmann::json::exception& e) {
      Reply(socket, Json{{"op", "status"}, {"level", "error"}, {"msg", std::string("not JSON: ") + e.what()}});
      return;
    }
    if (!m.is_object() || !m.contains("op") || !m["op"].is_string()) {
      Reply(socket, Json{{"op", "status"}, {"level", "error"}, {"msg", "not a rosbridge message: no \"op\""}});
      return;
    }
    const std::string op = m["op"].get<std::string>();
    if (op == "send_action_goal") return StartGoal(socket, m);
    if (op == "cancel_action_goal") return CancelGoal(socket, m);
    if (op == "call_service") return CheckTask(socket, m);
    Reply(socket, Json{{"op", "status"},
                       {"id", m.value("id", std::string())},
                       {"level", "warning"},
                       {"msg", "simon-sim does not serve op \"" + op + "\""}});
  }

  void OnConnection() {
    while (server.hasPendingConnections()) {
      QWebSocket* socket = server.nextPendingConnection();
      clients.push_back(socket);
      Log("client connected from " + socket->peerAddress().toString().toStdString());
      QObject::connect(socket, &QWebSocket::textMessageReceived, &server,
                       [this, socket](const QString& text) { OnText(socket, text); });
      QObject::connect(socket, &QWebSocket::disconnected, &server, [this, socket] {
        if (goal.active && goal.socket == socket) {
          goal.active = false;
          ++goals_finished;
          Log("goal " + goal.id + ": client left mid-task");
        }
        Log("client disconnected");
        socket->deleteLater();
      });
    }
  }
};

SimonServer::SimonServer(SimonServerOptions options) : impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument("SimonServerOptions: " + error);
  impl_->options = std::move(options);
  QObject::connect(&impl_->server, &QWebSocketServer::newConnection, &impl_->server,
                   [this] { impl_->OnConnection(); });
}

SimonServer::~SimonServer() { Close(); }

Status SimonServer::Listen() {
  if (!impl_->server.listen(QHostAddress::LocalHost, static_cast<quint16>(impl_->options.port))) {
    return Status::Error("simon-sim cannot listen on 127.0.0.1:" + std::to_string(impl_->options.port) + ": " +
                         impl_->server.errorString().toStdString());
  }
  return Status::Ok();
}

int SimonServer::port() const { return impl_->server.serverPort(); }

std::string SimonServer::url() const { return "ws://127.0.0.1:" + std::to_string(port()); }

int SimonServer::goals_finished() const { return impl_->goals_finished; }

void SimonServer::Close() {
  impl_->goal.active = false;
  for (QPointer<QWebSocket>& c : impl_->clients) {
    if (c) c->abort();
  }
  impl_->clients.clear();
  impl_->server.close();
}

}  // namespace heed
