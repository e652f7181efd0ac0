#include "engine/robot/robot_link.h"

#include <stdexcept>

#include <QAbstractSocket>
#include <QCoreApplication>
#include <QEventLoop>
#include <QTimer>
#include <QUrl>
#include <QWebSocket>
#include <nlohmann/json.hpp>

#include "engine/robot/rosbridge.h"

namespace heed {

namespace {

using Json = nlohmann::json;

int Ms(double s) { return static_cast<int>(s * 1000.0 + 0.5); }

// Waits on the event loop without blocking it.
void Pause(double seconds) {
  QEventLoop loop;
  QTimer::singleShot(Ms(seconds), &loop, &QEventLoop::quit);
  loop.exec();
}

// Parses one incoming text frame; false with the reason when it is not a
// rosbridge message (a JSON object with a string "op").
bool ParseMessage(const QString& text, Json* out, std::string* why) {
  try {
    *out = Json::parse(text.toStdString());
  } catch (const nlohmann::json::exception& e) {
    *why = std::string("not JSON (") + e.what() + "): " + text.left(80).toStdString();
    return false;
  }
  if (!out->is_object() || !out->contains("op") || !(*out)["op"].is_string()) {
    *why = "not a rosbridge message (no \"op\"): " + text.left(80).toStdString();
    return false;
  }
  return true;
}

std::string Str(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

// One wait for the robot's answer on the event loop: it ends when the reply
// handler calls Done(), when the connection drops (lost) or when the robot
// stays silent for the reply timeout (timed_out). The reply handlers connect
// to context() so they are gone with the wait.
class ReplyWait {
 public:
  explicit ReplyWait(QWebSocket* socket) {
    silence_.setSingleShot(true);
    QObject::connect(&silence_, &QTimer::timeout, &loop_, [this] {
      timed_out = true;
      loop_.quit();
    });
    QObject::connect(socket, &QWebSocket::disconnected, &loop_, [this] {
      lost = true;
      loop_.quit();
    });
  }
  QObject* context() { return &loop_; }
  // Runs the loop until an end; the silence clock starts at timeout_ms.
  void Run(int timeout_ms) {
    silence_.start(timeout_ms);
    loop_.exec();
    silence_.stop();
  }
  // A message arrived: the robot is not silent.
  void Heard() { silence_.start(); }
  void Done() {
    done = true;
    loop_.quit();
  }
  bool done = false, lost = false, timed_out = false;

 private:
  QEventLoop loop_;
  QTimer silence_;
};

}  // namespace

const char* LinkStatusName(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk:
      return "ok";
    case LinkStatus::kBadRequest:
      return "bad request";
    case LinkStatus::kUnreachable:
      return "unreachable";
    case LinkStatus::kConnectionLost:
      return "connection lost";
    case LinkStatus::kRefused:
      return "refused";
    case LinkStatus::kMalformedReply:
      return "malformed reply";
    case LinkStatus::kTimeout:
      return "timeout";
    case LinkStatus::kCanceled:
      return "canceled";
    case LinkStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

bool RobotLinkOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const QUrl u(QString::fromStdString(url));
  if (url.empty()) return fail("url: the robot's address is not given (ws://HOST:PORT)");
  if (!u.isValid() || u.scheme() != "ws" || u.host().isEmpty() || u.port() <= 0) {
    return fail("url: expected ws://HOST:PORT, got \"" + url + "\"");
  }
  if (!(connect_timeout_s > 0)) return fail("connect_timeout_s must be > 0");
  if (connect_attempts < 1) return fail("connect_attempts must be >= 1");
  if (!(retry_delay_s >= 0)) return fail("retry_delay_s must be >= 0");
  if (!(reply_timeout_s > 0)) return fail("reply_timeout_s must be > 0");
  return true;
}

struct RobotLink::Impl {
  QWebSocket socket;
  std::atomic<bool> cancel{false};
  int serial = 0;

  std::string NextId(const std::string& what) {
    return what + ":heed:" + std::to_string(QCoreApplication::applicationPid()) + ":" + std::to_string(++serial);
  }
  void SendJson(const Json& j) { socket.sendTextMessage(QString::fromStdString(j.dump())); }
};

RobotLink::RobotLink(RobotLinkOptions options) : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument("RobotLinkOptions: " + error);
}

RobotLink::~RobotLink() { impl_->socket.abort(); }

bool RobotLink::connected() const { return impl_->socket.state() == QAbstractSocket::ConnectedState; }

void RobotLink::Disconnect() { impl_->socket.abort(); }

void RobotLink::Cancel() { impl_->cancel = true; }

LinkStatus RobotLink::Connect(std::string* message) {
  if (connected()) return LinkStatus::kOk;
  std::string last_error;
  for (int attempt = 0; attempt < options_.connect_attempts; ++attempt) {
    if (attempt > 0) Pause(options_.retry_delay_s);
    impl_->socket.abort();
    QEventLoop loop;
    bool opened = false;
    QString error;
    QObject::connect(&impl_->socket, &QWebSocket::connected, &loop, [&] {
      opened = true;
      loop.quit();
    });
    QObject::connect(&impl_->socket, QOverload<QAbstractSocket::SocketError>::of(&QWebSocket::error), &loop,
                     [&](QAbstractSocket::SocketError) {
                       error = impl_->socket.errorString();
                       loop.quit();
                     });
    QTimer::singleShot(Ms(options_.connect_timeout_s), &loop, [&] {
      error = "no answer within " + QString::number(options_.connect_timeout_s) + " s";
      loop.quit();
    });
    impl_->socket.open(QUrl(QString::fromStdString(options_.url)));
    if (!opened && error.isEmpty()) loop.exec();
    if (opened && connected()) return LinkStatus::kOk;
    last_error = error.isEmpty() ? "the connection closed at once" : error.toStdString();
  }
  impl_->socket.abort();
  if (message) {
    *message = "robot unreachable at " + options_.url + " after " + std::to_string(options_.connect_attempts) +
               " attempt(s): " + last_error + " (is the robot's rosbridge server, or `heed simon-sim`, running?)";
  }
  return LinkStatus::kUnreachable;
}

CheckResult RobotLink::Check(const ApprovedTask& task) {
  CheckResult result;
  if (Connect(&result.message) != LinkStatus::kOk) {
    result.status = LinkStatus::kUnreachable;
    return result;
  }
  const std::string id = impl_->NextId(std::string("call_service:") + rosbridge::kCheckTaskService);
  impl_->SendJson({{"op", "call_service"},
                   {"id", id},
                   {"service", rosbridge::kCheckTaskService},
                   {"type", rosbridge::kCheckTaskType},
                   {"args", {{"task_json", TaskScriptToJson(task)}}}});
  ReplyWait wait(&impl_->socket);
  auto finish = [&](LinkStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    wait.Done();
  };
  QObject::connect(&impl_->socket, &QWebSocket::textMessageReceived, wait.context(), [&](const QString& text) {
    if (wait.done) return;
    Json m;
    std::string why;
    if (!ParseMessage(text, &m, &why)) return finish(LinkStatus::kMalformedReply, "malformed reply from the robot: " + why);
    const std::string op = m["op"].get<std::string>();
    if (op == "status" && Str(m, "level") == "error") {
      return finish(LinkStatus::kFailed, "the robot's rosbridge server reported an error: " + Str(m, "msg"));
    }
    if (op != "service_response") {
      if (op == "status") return;
      return finish(LinkStatus::kMalformedReply, "unexpected reply from the robot to a dry run: op \"" + op + "\"");
    }
    if (Str(m, "id") != id) return;
    if (!m.contains("result") || !m["result"].is_boolean()) {
      return finish(LinkStatus::kMalformedReply, "malformed service_response: no boolean \"result\"");
    }
    const Json values = m.value("values", Json());
    if (!m["result"].get<bool>()) {
      return finish(LinkStatus::kFailed, "the robot could not run the dry run: " +
                                             (values.is_string() ? values.get<std::string>() : values.dump()));
    }
    if (!values.is_object() || !values.contains("ok") || !values["ok"].is_boolean() ||
        (values.contains("step") && !values["step"].is_number_integer()) ||
        (values.contains("reason") && !values["reason"].is_string())) {
      return finish(LinkStatus::kMalformedReply,
                    "malformed CheckTask response: expected {ok: bool, step: int, reason: string}, got " + values.dump());
    }
    result.step = values.value("step", 0);
    result.reason = values.value("reason", std::string());
    if (values["ok"].get<bool>()) return finish(LinkStatus::kOk, "the robot can carry out the task");
    finish(LinkStatus::kRefused, "dry run: the robot cannot do step " + std::to_string(result.step) +
                                     (result.step >= 1 && result.step <= static_cast<int>(task.steps.size())
                                          ? " (" + task.steps[result.step - 1].ToString() + ")"
                                          : std::string()) +
                                     ": " + result.reason);
  });
  wait.Run(Ms(options_.reply_timeout_s));
  if (wait.done) {
    if (result.status == LinkStatus::kMalformedReply) impl_->socket.abort();
    return result;
  }
  if (wait.lost) {
    result.status = LinkStatus::kConnectionLost;
    result.message = "connection to the robot at " + options_.url + " lost during the dry run";
  } else if (wait.timed_out) {
    impl_->socket.abort();
    result.status = LinkStatus::kTimeout;
    result.message = "the robot did not answer the dry run within " + QString::number(options_.reply_timeout_s).toStdString() + " s";
  }
  return result;
}

SendResult RobotLink::Send(const ApprovedTask& task, const std::function<void(const StepProgress&)>& on_step) {
  SendResult result;
  impl_->cancel = false;
  if (Connect(&result.message) != LinkStatus::kOk) {
    result.status = LinkStatus::kUnreachable;
    return result;
  }
  const std::string id = impl_->NextId(std::string("send_action_goal:") + rosbridge::kExecuteTaskAction);
  impl_->SendJson({{"op", "send_action_goal"},
                   {"id", id},
                   {"action", rosbridge::kExecuteTaskAction},
                   {"action_type", rosbridge::kExecuteTaskType},
                   {"args", {{"task_json", TaskScriptToJson(task)}}},
                   {"feedback", true}});
  ReplyWait wait(&impl_->socket);
  bool cancel_sent = false;
  StepProgress last;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, wait.context(), [&] {
    if (impl_->cancel && !cancel_sent && !wait.done) {
      cancel_sent = true;
      impl_->SendJson({{"op", "cancel_action_goal"}, {"id", id}, {"action", rosbridge::kExecuteTaskAction}});
    }
  });
  auto finish = [&](LinkStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    wait.Done();
  };
  auto step_name = [&](int k) {
    return k >= 1 && k <= static_cast<int>(task.steps.size()) ? " (" + task.steps[k - 1].ToString() + ")"
                                                               : std::string();
  };
  QObject::connect(&impl_->socket, &QWebSocket::textMessageReceived, wait.context(), [&](const QString& text) {
    if (wait.done) return;
    wait.Heard();
    Json m;
    std::string why;
    if (!ParseMessage(text, &m, &why)) return finish(LinkStatus::kMalformedReply, "malformed reply from the robot: " + why);
    const std::string op = m["op"].get<std::string>();
    if (op == "status") {
      if (Str(m, "level") == "error") {
        finish(LinkStatus::kFailed, "the robot's rosbridge server reported an error: " + Str(m, "msg"));
      }
      return;
    }
    if (op != "action_feedback" && op != "action_result") {
      return finish(LinkStatus::kMalformedReply, "unexpected reply from the robot to a goal: op \"" + op + "\"");
    }
    if (Str(m, "id") != id) return;  // another goal's message
    if (op == "action_feedback") {
      const Json v = m.value("values", Json());
      if (!v.is_object() || !v.contains("step") || !v["step"].is_number_integer() || !v.contains("total") ||
          !v["total"].is_number_integer() || !v.contains("state") || !v["state"].is_string() ||
          (v.contains("action") && !v["action"].is_string())) {
        return finish(LinkStatus::kMalformedReply,
                      "malformed feedback: expected {step: int, total: int, action: string, state: string}, got " +
                          v.dump());
      }
      last.step = v["step"].get<int>();
      last.total = v["total"].get<int>();
      last.action = v.value("action", std::string());
      last.state = v["state"].get<std::string>();
      if (last.state == "done") result.steps_done = std::max(result.steps_done, last.step);
      if (on_step) on_step(last);
      return;
    }
    // action_result
    const Json v = m.value("values", Json());
    if (!m.contains("status") || !m["status"].is_number_integer() || !v.is_object() ||
        !v.contains("success") || !v["success"].is_boolean() ||
        (v.contains("message") && !v["message"].is_string()) ||
        (v.contains("failed_step") && !v["failed_step"].is_number_integer()) ||
        (v.contains("desk_json") && !v["desk_json"].is_string())) {
      return finish(LinkStatus::kMalformedReply,
                    "malformed result: expected status and values {success: bool, message: string, failed_step: "
                    "int, desk_json: string}, got " + m.dump().substr(0, 200));
    }
    const std::string desk_json = v.value("desk_json", std::string());
    if (!desk_json.empty()) {
      Status parsed = ParseTaskDeskJson(desk_json, "the robot's final desk", &result.desk);
      if (!parsed.ok()) return finish(LinkStatus::kMalformedReply, parsed.message());
      result.has_desk = true;
    }
    result.failed_step = v.value("failed_step", 0);
    const std::string robot_message = v.value("message", std::string());
    const int status = m["status"].get<int>();
    if (status == rosbridge::kStatusCanceled) {
      // Simon says how far it got; another robot may not.
      return finish(LinkStatus::kCanceled, !robot_message.empty()
                                               ? robot_message
                                               : "canceled after " + std::to_string(result.steps_done) + " of " +
                                                     std::to_string(task.steps.size()) + " steps");
    }
    if (status == rosbridge::kStatusSucceeded && v["success"].get<bool>()) {
      return finish(LinkStatus::kOk, "the robot carried out all " + std::to_string(task.steps.size()) + " steps");
    }
    if (result.failed_step > 0) {
      return finish(LinkStatus::kRefused, "the robot refused step " + std::to_string(result.failed_step) +
                                              step_name(result.failed_step) + ": " + robot_message);
    }
    finish(LinkStatus::kFailed, "the robot did not carry out the task: " + robot_message);
  });
  poll.start(20);
  wait.Run(Ms(options_.reply_timeout_s));
  poll.stop();
  if (wait.done) {
    if (result.status == LinkStatus::kMalformedReply) impl_->socket.abort();
    return result;
  }
  const std::string where = last.step > 0 ? " during step " + std::to_string(last.step) + " of " +
                                                std::to_string(last.total) + step_name(last.step) + ", " + last.state
                                          : " before the first step";
  if (wait.lost) {
    result.status = LinkStatus::kConnectionLost;
    result.message = "connection to the robot at " + options_.url + " lost" + where + "; " +
                     std::to_string(result.steps_done) + " step(s) reported done (check the desk before resending)";
  } else if (wait.timed_out) {
    if (connected()) {
      impl_->SendJson({{"op", "cancel_action_goal"}, {"id", id}, {"action", rosbridge::kExecuteTaskAction}});
      impl_->socket.flush();
    }
    impl_->socket.abort();
    result.status = LinkStatus::kTimeout;
    result.message = "no reply from the robot within " + QString::number(options_.reply_timeout_s).toStdString() +
                     " s" + where + " (asked it to cancel and closed the link)";
  }
  return result;
}

}  // namespace heed
