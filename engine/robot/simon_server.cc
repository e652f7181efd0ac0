#include "engine/robot/simon_server.h"

#include <deque>
#include <map>
#include <memory>

#include <QHostAddress>
#include <QPointer>
#include <QTimer>
#include <QWebSocket>
#include <QWebSocketServer>
#include <nlohmann/json.hpp>

#include "engine/robot/rosbridge.h"
#include "engine/robot/rosbridge_json.h"

namespace heed {

namespace {

using Json = nlohmann::json;

int Ms(double s) { return static_cast<int>(s * 1000.0 + 0.5); }

bool ParseCount(const std::string& text, int* out) {
  if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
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
    if (!ParseCount(value, &f.step))
      return Status::Error("--fault " + text + ": expected " + kind + ":K with a step K >= 1");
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
  if (use_start_desk) {
    if (Status s = CheckSimonDesk(start_desk, world); !s.ok()) return fail("start_desk: " + s.message());
  }
  return true;
}

struct SimonServer::Impl {
  SimonServerOptions options;
  QWebSocketServer server{"heed simon-sim", QWebSocketServer::NonSecureMode};
  int goals_finished = 0;

  // One client and its reader (rosbridge's per-client incoming queue).
  struct Client {
    int serial = 0;
    QPointer<QWebSocket> socket;                    // a WebSocket client, or
    std::function<void(const std::string&)> local;  // an in-process one
    bool open = true;
    // A goal runs on this client's reader (BridgeThreads::kShared): what it
    // sends meanwhile waits here, read in order when the goal has ended.
    bool blocked = false;
    std::deque<std::string> waiting;
    std::string Name() const { return "client " + std::to_string(serial); }
  };
  std::map<int, std::shared_ptr<Client>> clients;
  int client_serial = 0;

  // The one goal Simon works on.
  struct Goal {
    bool active = false;
    int serial = 0;
    Json id;                // the goal's "id", echoed as the client sent it
    std::string id_text;    // for the log
    bool feedback = false;  // the goal's "feedback" flag (protocol default false)
    std::shared_ptr<Client> client;
    ApprovedTask task;
    std::unique_ptr<SimonWorld> world;
    size_t next = 0;
  } goal;

  void Log(const std::string& line) {
    if (options.log) options.log(line);
  }

  static void Deliver(const std::shared_ptr<Client>& c, const std::string& text) {
    if (!c->open) return;
    if (c->local) {
      c->local(text);
    } else if (c->socket) {
      c->socket->sendTextMessage(QString::fromStdString(text));
    }
  }

  void Reply(const std::shared_ptr<Client>& c, const std::string& text) {
    if (!c || !c->open) return;
    if (options.fault.kind == SimonFault::Kind::kSlow) {
      std::weak_ptr<Client> weak = c;
      QTimer::singleShot(Ms(options.fault.seconds), &server, [weak, text] {
        if (auto c = weak.lock()) Deliver(c, text);
      });
    } else {
      Deliver(c, text);
    }
  }
  void Reply(const std::shared_ptr<Client>& c, Json j) {
    // A message answers with the request's id when it had one (as rosbridge
    // does: absent, not null, otherwise).
    if (j.contains("id") && j["id"].is_null()) j.erase("id");
    Reply(c, WriteRosbridgeMessage(j));
  }

  // Where rosbridge only logs (protocol.py's log(): the node's logger, no
  // message to the client), simon-sim logs and, when lenient, answers with
  // a status message.
  void Silent(const std::shared_ptr<Client>& c, const Json& id, const char* level, const std::string& what) {
    Log(c->Name() + ": " + what +
        (options.lenient ? "" : " (logged only; a rosbridge server sends nothing)"));
    if (options.lenient) Reply(c, Json{{"op", "status"}, {"id", id}, {"level", level}, {"msg", what}});
  }

  // send_action_goal.py's _failure: the bridge could not run the goal.
  void GoalFailure(const std::shared_ptr<Client>& c, const Json& id, const std::string& action,
                   const std::string& reason) {
    Log(c->Name() + ": goal " + Excerpt(WriteRosbridgeMessage(id), 80) + " not run: " + reason);
    Reply(c, Json{{"op", "action_result"},
                  {"id", id},
                  {"action", action},
                  {"values", reason},
                  {"status", 0},
                  {"result", false}});
  }

  // The desk a task starts on, or the reason there is none.
  Status StartDesk(const ApprovedTask& task, TaskDesk* desk) const {
    if (options.use_start_desk) {
      *desk = options.start_desk;
      return Status::Ok();
    }
    if (!task.desk.HasPositions()) {
      return Status::Error(
          "the task script's desk has no block positions, and simon-sim was started without "
          "--scenario: Simon does not know where the blocks stand");
    }
    if (Status s = CheckSimonDesk(task.desk, options.world); !s.ok()) {
      return Status::Error("the task script's desk is not one Simon can start from: " + s.message());
    }
    *desk = task.desk;
    return Status::Ok();
  }

  static Status ReadTask(const Json& m, const std::string& what, ApprovedTask* task) {
    const Json* args = ArgsObject(m);
    if (!args || !args->contains(rosbridge::kFieldTaskJson) ||
        !(*args)[rosbridge::kFieldTaskJson].is_string()) {
      return Status::Error(what + ": args: expected {\"task_json\": string}");
    }
    TaskScriptResult parsed =
        ParseTaskScriptJson((*args)[rosbridge::kFieldTaskJson].get<std::string>(), what + " task_json");
    if (!parsed.status.ok()) return parsed.status;
    *task = std::move(parsed.task);
    return Status::Ok();
  }

  Json ResultValues(bool success, const std::string& message, int failed_step) const {
    return {{rosbridge::kFieldSuccess, success},
            {rosbridge::kFieldMessage, message},
            {rosbridge::kFieldFailedStep, failed_step},
            {rosbridge::kFieldDeskJson, goal.world ? TaskDeskToJson(goal.world->Desk()) : std::string()}};
  }

  // A result of a goal the action server accepted: result true, whatever the
  // status (send_action_goal.py's _success), the reason in the values.
  void SendResult(const std::shared_ptr<Client>& c, const Json& id, int status, const Json& values) {
    Reply(c, Json{{"op", "action_result"},
                  {"id", id},
                  {"action", rosbridge::kExecuteTaskAction},
                  {"values", values},
                  {"status", status},
                  {"result", true}});
  }

  void EndGoal(int status, bool success, const std::string& message, int failed_step) {
    SendResult(goal.client, goal.id, status, ResultValues(success, message, failed_step));
    goal.active = false;
    ++goals_finished;
    Log("goal " + goal.id_text + ": " + message);
    Unblock(goal.client);
  }

  // The goal has ended: the client's reader reads what waited meanwhile.
  void Unblock(const std::shared_ptr<Client>& c) {
    if (!c || !c->blocked) return;
    c->blocked = false;
    if (!c->waiting.empty()) {
      std::weak_ptr<Client> weak = c;
      QTimer::singleShot(0, &server, [this, weak] {
        if (auto c = weak.lock()) Drain(c);
      });
    }
  }

  void Drain(const std::shared_ptr<Client>& c) {
    while (c->open && !c->blocked && !c->waiting.empty()) {
      std::string text = std::move(c->waiting.front());
      c->waiting.pop_front();
      Handle(c, text);
    }
  }

  void Feedback(size_t k, const char* state) {
    Log("step " + std::to_string(k + 1) + "/" + std::to_string(goal.task.steps.size()) + " " +
        goal.task.steps[k].ToString() + " " + state);
    if (!goal.feedback) return;
    Reply(goal.client, Json{{"op", "action_feedback"},
                            {"id", goal.id},
                            {"action", rosbridge::kExecuteTaskAction},
                            {"values",
                             {{rosbridge::kFieldStep, static_cast<int>(k) + 1},
                              {rosbridge::kFieldTotal, static_cast<int>(goal.task.steps.size())},
                              {rosbridge::kFieldAction, goal.task.steps[k].ToString()},
                              {rosbridge::kFieldState, state}}}});
  }

  // Whether `serial` is still the running goal. A goal goes on when its
  // client has left: rosbridge does not cancel a goal on a disconnect.
  bool Current(int serial) const { return goal.active && goal.serial == serial; }

  void RunStep(int serial) {
    if (!Current(serial)) return;
    const size_t k = goal.next;
    if (k == goal.task.steps.size()) {
      Status finished = goal.world->Finish();
      if (!finished.ok())
        return EndGoal(rosbridge::kStatusAborted, false, finished.message(), static_cast<int>(k));
      return EndGoal(rosbridge::kStatusSucceeded, true, "carried out " + std::to_string(k) + " step(s)", 0);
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
    // The reason alone: failed_step says which step.
    if (!s.ok()) return EndGoal(rosbridge::kStatusAborted, false, s.message(), step);
    Feedback(k, "done");
    ++goal.next;
    if (options.fault.kind == SimonFault::Kind::kDropAfter && options.fault.step == step) {
      Log("injected fault: dropping the connection after step " + std::to_string(step));
      goal.active = false;
      ++goals_finished;
      std::shared_ptr<Client> c = goal.client;
      c->blocked = false;
      // After the feedback so far has gone out (a slow fault delays it).
      const int delay = options.fault.kind == SimonFault::Kind::kSlow ? Ms(options.fault.seconds) : 0;
      QTimer::singleShot(delay, &server, [this, c] {
        if (c->socket) {
          c->socket->flush();  // the feedback so far reaches the client, then the link drops
          c->socket->abort();
        } else {
          Disconnected(c);
        }
      });
      return;
    }
    QTimer::singleShot(0, &server, [this, serial] { RunStep(serial); });
  }

  void StartGoal(const std::shared_ptr<Client>& c, const Json& m) {
    const Json id = m.contains("id") ? m["id"] : Json();
    const std::string id_text = Excerpt(WriteRosbridgeMessage(id), 80);
    // send_action_goal.py's basic_type_check: a message without them raises
    // before any goal exists, and the protocol only logs it.
    for (const char* field : {"action", "action_type"}) {
      if (!m.contains(field) || !m[field].is_string()) {
        return Silent(c, id, "error",
                      std::string("send_action_goal: expected a string for field \"") + field + "\"");
      }
    }
    const std::string action = m["action"].get<std::string>();
    const std::string type = m["action_type"].get<std::string>();
    if (action != rosbridge::kExecuteTaskAction) {
      return GoalFailure(c, id, action,
                         options.lenient ? "No action server available for " + Excerpt(action, 200) +
                                               "; Simon serves " + rosbridge::kExecuteTaskAction
                                         : "No action server available");
    }
    if (type != rosbridge::kExecuteTaskType) {
      const std::string package = type.substr(0, type.find('/'));
      return GoalFailure(c, id, action,
                         package != "heed_interfaces"
                             ? "No module named '" + Excerpt(package, 200) + "'"
                             : "Action type " + Excerpt(type, 200) + " does not exist; Simon serves " +
                                   rosbridge::kExecuteTaskType);
    }
    // One goal at a time: Simon's action server rejects another.
    if (goal.active) {
      return GoalFailure(c, id, action,
                         options.lenient ? "Action goal was rejected: Simon is busy with goal " + goal.id_text
                                         : "Action goal was rejected");
    }
    if (options.fault.kind == SimonFault::Kind::kMalformed) {
      Log("injected fault: answering goal " + id_text + " with a malformed message");
      Reply(c, "{\"op\": \"action_feedback\", \"id\": " + WriteRosbridgeMessage(id) +
                   ", \"values\": {\"step\": 1,");
      return;
    }
    ApprovedTask task;
    TaskDesk desk;
    Status s = ReadTask(m, "goal " + id_text, &task);
    if (s.ok()) s = StartDesk(task, &desk);
    if (!s.ok()) {
      // Accepted, then aborted with the reason (a failure the bridge's own
      // string shape would lose).
      ++goals_finished;
      Log("goal " + id_text + " aborted: " + s.message());
      SendResult(c, id, rosbridge::kStatusAborted,
                 Json{{rosbridge::kFieldSuccess, false},
                      {rosbridge::kFieldMessage, s.message()},
                      {rosbridge::kFieldFailedStep, 0},
                      {rosbridge::kFieldDeskJson, ""}});
      return;
    }
    goal.active = true;
    ++goal.serial;
    goal.id = id;
    goal.id_text = id_text;
    goal.feedback = m.contains("feedback") && m["feedback"].is_boolean() && m["feedback"].get<bool>();
    goal.client = c;
    goal.task = std::move(task);
    goal.world = std::make_unique<SimonWorld>(desk, options.world);
    goal.next = 0;
    if (options.bridge_threads == SimonServerOptions::BridgeThreads::kShared) c->blocked = true;
    Log("goal " + id_text + ": " + std::to_string(goal.task.steps.size()) + " step(s) of task \"" +
        Excerpt(goal.task.name, 200) + "\"");
    const int serial = goal.serial;
    QTimer::singleShot(0, &server, [this, serial] { RunStep(serial); });
  }

  void CancelGoal(const std::shared_ptr<Client>& c, const Json& m) {
    const Json id = m.contains("id") ? m["id"] : Json();
    if (!m.contains("action") || !m["action"].is_string()) {
      return Silent(c, id, "error", "cancel_action_goal: expected a string for field \"action\"");
    }
    // cancel_action_goal.py finds the goal by its id among the goals the
    // bridge runs; one that has ended is gone, and nothing is sent.
    if (!goal.active || goal.client != c || goal.id != id) {
      return Silent(
          c, id, "warning",
          "cancel_action_goal: no running goal " + Excerpt(WriteRosbridgeMessage(id), 80) + " to cancel");
    }
    EndGoal(rosbridge::kStatusCanceled, false,
            "canceled after " + std::to_string(goal.next) + " of " + std::to_string(goal.task.steps.size()) +
                " step(s)",
            0);
  }

  void CheckTask(const std::shared_ptr<Client>& c, const Json& m) {
    const Json id = m.contains("id") ? m["id"] : Json();
    const std::string id_text = Excerpt(WriteRosbridgeMessage(id), 80);
    if (!m.contains("service") || !m["service"].is_string()) {
      return Silent(c, id, "error", "call_service: expected a string for field \"service\"");
    }
    const std::string service = m["service"].get<std::string>();
    auto failure = [&](const std::string& reason) {
      Log(c->Name() + ": call " + id_text + " failed: " + reason);
      Reply(c, Json{{"op", "service_response"},
                    {"id", id},
                    {"service", service},
                    {"values", reason},
                    {"result", false}});
    };
    if (service != rosbridge::kCheckTaskService) {
      return failure("Service " + Excerpt(service, 200) + " does not exist" +
                     (options.lenient ? std::string("; Simon serves ") + rosbridge::kCheckTaskService : ""));
    }
    if (m.contains("type") &&
        !(m["type"].is_string() && m["type"].get<std::string>() == rosbridge::kCheckTaskType)) {
      const std::string type = m["type"].is_string() ? m["type"].get<std::string>() : std::string();
      return failure("No module named '" + Excerpt(type.substr(0, type.find('/')), 200) + "'");
    }
    if (options.fault.kind == SimonFault::Kind::kMalformed) {
      Reply(c, "{\"op\": \"service_response\", \"id\": " + WriteRosbridgeMessage(id) + ", \"values\": [");
      return;
    }
    ApprovedTask task;
    TaskDesk desk;
    Status s = ReadTask(m, "request " + id_text, &task);
    if (s.ok()) s = StartDesk(task, &desk);
    Json values;
    if (!s.ok()) {
      values = {
          {rosbridge::kFieldOk, false}, {rosbridge::kFieldStep, 0}, {rosbridge::kFieldReason, s.message()}};
    } else {
      DryRunResult r = DryRun(SimonWorld(desk, options.world), task.steps);
      values = {{rosbridge::kFieldOk, r.status.ok()},
                {rosbridge::kFieldStep, r.failed_step},
                {rosbridge::kFieldReason, r.status.message()}};
    }
    Log("dry run " + id_text + ": " +
        (values[rosbridge::kFieldOk].get<bool>()
             ? std::string("ok")
             : "step " + std::to_string(values[rosbridge::kFieldStep].get<int>()) + ": " +
                   values[rosbridge::kFieldReason].get<std::string>()));
    Reply(c, Json{{"op", "service_response"},
                  {"id", id},
                  {"service", service},
                  {"values", values},
                  {"result", true}});
  }

  // One message from a client, through its reader.
  void Receive(const std::shared_ptr<Client>& c, std::string text) {
    if (!c->open) return;
    if (c->blocked) {
      c->waiting.push_back(std::move(text));
      return;
    }
    Handle(c, text);
  }

  void Handle(const std::shared_ptr<Client>& c, const std::string& text) {
    Json m;
    std::string why;
    if (!ParseRosbridgeMessage(text, &m, &why)) return Silent(c, Json(), "error", why);
    const std::string op = m["op"].get<std::string>();
    if (op == "send_action_goal") return StartGoal(c, m);
    if (op == "cancel_action_goal") return CancelGoal(c, m);
    if (op == "call_service") return CheckTask(c, m);
    Silent(c, m.contains("id") ? m["id"] : Json(), "error",
           "unknown operation \"" + Excerpt(op, 80) +
               "\"; simon-sim serves send_action_goal, cancel_action_goal, call_service");
  }

  void Disconnected(const std::shared_ptr<Client>& c) {
    if (!c->open) return;
    c->open = false;
    c->waiting.clear();
    if (goal.active && goal.client == c) {
      Log("goal " + goal.id_text + ": " + c->Name() +
          " left mid-task; the goal goes on (a rosbridge server does not cancel a goal when its client "
          "leaves)");
    }
    clients.erase(c->serial);
  }

  std::shared_ptr<Client> NewClient() {
    auto c = std::make_shared<Client>();
    c->serial = ++client_serial;
    clients[c->serial] = c;
    return c;
  }

  void OnConnection() {
    while (server.hasPendingConnections()) {
      QWebSocket* socket = server.nextPendingConnection();
      // Bounded before a byte is read: Qt refuses a larger frame or message
      // from its header and closes the connection (close code 1009).
      socket->setMaxAllowedIncomingFrameSize(static_cast<quint64>(rosbridge::kMaxMessageBytes));
      socket->setMaxAllowedIncomingMessageSize(static_cast<quint64>(rosbridge::kMaxMessageBytes));
      std::shared_ptr<Client> c = NewClient();
      c->socket = socket;
      Log(c->Name() + " connected from " + socket->peerAddress().toString().toStdString());
      std::weak_ptr<Client> weak = c;
      QObject::connect(socket, &QWebSocket::textMessageReceived, &server, [this, weak](const QString& text) {
        if (auto c = weak.lock()) Receive(c, text.toStdString());
      });
      // rosbridge reads a binary message's bytes as JSON as well (json.loads
      // takes bytes); one that is not is logged like any other.
      QObject::connect(socket, &QWebSocket::binaryMessageReceived, &server,
                       [this, weak](const QByteArray& bytes) {
                         if (auto c = weak.lock()) Receive(c, bytes.toStdString());
                       });
      QObject::connect(socket, &QWebSocket::disconnected, &server, [this, weak, socket] {
        if (auto c = weak.lock()) {
          if (socket->closeCode() == QWebSocketProtocol::CloseCodeTooMuchData) {
            Log(c->Name() + ": closed: it sent a message over the limit of " +
                std::to_string(rosbridge::kMaxMessageBytes) + " bytes (" +
                socket->closeReason().toStdString() + ")");
          }
          Disconnected(c);
          Log(c->Name() + " disconnected");
        }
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
    return Status::Error("simon-sim cannot listen on 127.0.0.1:" + std::to_string(impl_->options.port) +
                         ": " + impl_->server.errorString().toStdString());
  }
  return Status::Ok();
}

int SimonServer::port() const { return impl_->server.serverPort(); }

std::string SimonServer::url() const { return "ws://127.0.0.1:" + std::to_string(port()); }

int SimonServer::goals_finished() const { return impl_->goals_finished; }

void SimonServer::Close() {
  impl_->goal.active = false;
  const auto clients = impl_->clients;
  for (const auto& [serial, c] : clients) {
    if (c->socket) c->socket->abort();
    impl_->Disconnected(c);
  }
  impl_->clients.clear();
  impl_->server.close();
}

int SimonServer::OpenLocalClient(std::function<void(const std::string&)> send) {
  std::shared_ptr<Impl::Client> c = impl_->NewClient();
  c->local = std::move(send);
  return c->serial;
}

void SimonServer::Receive(int client, const std::string& message) {
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return;
  std::shared_ptr<Impl::Client> c = it->second;
  impl_->Receive(c, message);
}

void SimonServer::CloseLocalClient(int client) {
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return;
  std::shared_ptr<Impl::Client> c = it->second;
  impl_->Disconnected(c);
}

bool SimonServer::idle() const {
  if (impl_->goal.active) return false;
  for (const auto& [serial, c] : impl_->clients) {
    if (!c->waiting.empty()) return false;
  }
  return true;
}

}  // namespace heed
