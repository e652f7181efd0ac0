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
#include "engine/robot/rosbridge_json.h"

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

// One wait for the robot's answer on the event loop: it ends when the reply
// handler calls Done(), when the connection drops (lost) or when the robot
// stays silent for the reply timeout (timed_out). The reply handlers connect
// to context() so they are gone with the wait.
class ReplyWait {
 public:
  explicit ReplyWait(QWebSocket* socket) {
    silence_.setSingleShot(true);
    deadline_.setSingleShot(true);
    QObject::connect(&silence_, &QTimer::timeout, &loop_, [this] {
      timed_out = true;
      loop_.quit();
    });
    QObject::connect(&deadline_, &QTimer::timeout, &loop_, [this] {
      deadline_passed = true;
      loop_.quit();
    });
    QObject::connect(socket, &QWebSocket::disconnected, &loop_, [this] {
      lost = true;
      loop_.quit();
    });
  }
  QObject* context() { return &loop_; }
  // Runs the loop until an end; the silence clock starts at silence_ms
  // (none when 0: then only the deadline, the result or a loss ends it).
  void Run(int silence_ms) {
    if (silence_ms > 0) silence_.start(silence_ms);
    loop_.exec();
    silence_.stop();
  }
  // A message of this request arrived: the robot is not silent.
  void Heard() {
    if (silence_.isActive()) silence_.start();
  }
  // From now on only the deadline ends the wait: a cancel waits for the
  // result however much feedback comes meanwhile.
  void StartDeadline(int ms) {
    silence_.stop();
    deadline_.start(ms);
  }
  void Done() {
    done = true;
    loop_.quit();
  }
  bool done = false, lost = false, timed_out = false, deadline_passed = false;

 private:
  QEventLoop loop_;
  QTimer silence_;
  QTimer deadline_;
};

std::string Seconds(double s) { return QString::number(s).toStdString(); }

// What a bridge's failure string most likely means, for the person reading
// it (the texts rosbridge 2.x's send_action_goal.py and call_service.py send).
std::string BridgeFailureHint(const std::string& reason, const std::string& what) {
  if (reason.find("rejected") != std::string::npos) {
    return " (the robot's action server rejected the goal, as one busy with another goal does)";
  }
  if (reason.find("No action server") != std::string::npos ||
      reason.find("does not exist") != std::string::npos) {
    return " (is the robot's " + what + " up? docs/robot-link.md, \"The robot side\")";
  }
  if (reason.find("No module named") != std::string::npos ||
      reason.find("heed_interfaces") != std::string::npos) {
    return " (the robot's workspace lacks the package heed_interfaces: build and source it before starting "
           "rosbridge, docs/robot-link.md)";
  }
  return std::string();
}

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
    case LinkStatus::kBridgeFailure:
      return "bridge failure";
    case LinkStatus::kCancelNotConfirmed:
      return "cancel not confirmed";
    case LinkStatus::kCancelTooLate:
      return "cancel too late";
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
  if (!(cancel_wait_s > 0)) return fail("cancel_wait_s must be > 0");
  return true;
}

struct RobotLink::Impl {
  QWebSocket socket;
  std::atomic<bool> cancel{false};
  int serial = 0;

  std::string NextId(const std::string& what) {
    return what + ":heed:" + std::to_string(QCoreApplication::applicationPid()) + ":" +
           std::to_string(++serial);
  }
  void SendText(const std::string& text) { socket.sendTextMessage(QString::fromStdString(text)); }

  Impl() {
    // What the robot may send is bounded as what Heed sends is: Qt refuses a
    // larger frame or message from its header, before buffering it, and
    // closes the link (close code 1009).
    socket.setMaxAllowedIncomingFrameSize(static_cast<quint64>(rosbridge::kMaxMessageBytes));
    socket.setMaxAllowedIncomingMessageSize(static_cast<quint64>(rosbridge::kMaxMessageBytes));
  }
};

// The request as a WebSocket text, or the reason it cannot go out: a task
// script that does not serialise, or a message over the bridge's limit.
static bool Outgoing(const ApprovedTask& task, const std::function<Json(const std::string&)>& build,
                     std::string* text, std::string* why) {
  std::string task_json;
  try {
    task_json = TaskScriptToJson(task);
  } catch (const std::exception& e) {
    *why = std::string("the task script does not serialise: ") + e.what();
    return false;
  }
  if (static_cast<long long>(task_json.size()) > rosbridge::kMaxMessageBytes) {
    *why = "the task script is " + std::to_string(task_json.size()) + " bytes as JSON, over the " +
           std::to_string(rosbridge::kMaxMessageBytes) + " a rosbridge message may carry (max_message_size)";
    return false;
  }
  *text = WriteRosbridgeMessage(build(task_json));
  if (static_cast<long long>(text->size()) > rosbridge::kMaxMessageBytes) {
    *why = "the message is " + std::to_string(text->size()) + " bytes, over the " +
           std::to_string(rosbridge::kMaxMessageBytes) + " a rosbridge message may carry (max_message_size)";
    text->clear();
    return false;
  }
  return true;
}

RobotLink::RobotLink(RobotLinkOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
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
    *message = "robot unreachable at " + options_.url + " after " +
               std::to_string(options_.connect_attempts) + " attempt(s): " + last_error +
               " (is the robot's rosbridge server, or `heed simon-sim`, running?)";
  }
  return LinkStatus::kUnreachable;
}

CheckResult RobotLink::Check(const ApprovedTask& task) {
  CheckResult result;
  const std::string id = impl_->NextId(std::string("call_service:") + rosbridge::kCheckTaskService);
  std::string text, why;
  if (!Outgoing(
          task,
          [&](const std::string& task_json) {
            return Json{{"op", "call_service"},
                        {"id", id},
                        {"service", rosbridge::kCheckTaskService},
                        {"type", rosbridge::kCheckTaskType},
                        {"args", {{rosbridge::kFieldTaskJson, task_json}}}};
          },
          &text, &why)) {
    result.status = LinkStatus::kBadRequest;
    result.message = "dry run not asked: " + why;
    return result;
  }
  if (Connect(&result.message) != LinkStatus::kOk) {
    result.status = LinkStatus::kUnreachable;
    return result;
  }
  impl_->SendText(text);
  text.clear();
  ReplyWait wait(&impl_->socket);
  auto finish = [&](LinkStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    wait.Done();
  };
  auto on_message = [&](const std::string& message) {
    if (wait.done) return;
    const ServiceReply r = ReadServiceReply(message, id);
    switch (r.kind) {
      case ServiceReply::Kind::kOther:
        return;
      case ServiceReply::Kind::kMalformed:
        return finish(LinkStatus::kMalformedReply, r.text);
      case ServiceReply::Kind::kBridgeError:
        return finish(LinkStatus::kFailed, r.text);
      case ServiceReply::Kind::kBridgeFailure:
        return finish(LinkStatus::kBridgeFailure,
                      "the robot's rosbridge server could not run the dry run: " + r.text +
                          BridgeFailureHint(r.text, "service /simon/check_task"));
      case ServiceReply::Kind::kVerdict:
        break;
    }
    result.step = r.step;
    result.reason = r.reason;
    if (r.ok) return finish(LinkStatus::kOk, "the robot can carry out the task");
    finish(LinkStatus::kRefused, "dry run: the robot cannot do step " + std::to_string(result.step) +
                                     (result.step >= 1 && result.step <= static_cast<int>(task.steps.size())
                                          ? " (" + task.steps[result.step - 1].ToString() + ")"
                                          : std::string()) +
                                     ": " + result.reason);
  };
  QObject::connect(&impl_->socket, &QWebSocket::textMessageReceived, wait.context(),
                   [&](const QString& t) { on_message(t.toStdString()); });
  // rosbridge reads a binary frame's bytes as JSON too.
  QObject::connect(&impl_->socket, &QWebSocket::binaryMessageReceived, wait.context(),
                   [&](const QByteArray& b) { on_message(b.toStdString()); });
  wait.Run(Ms(options_.reply_timeout_s));
  if (wait.done) {
    if (result.status == LinkStatus::kMalformedReply) impl_->socket.abort();
    return result;
  }
  if (wait.lost) {
    result.status = LinkStatus::kConnectionLost;
    result.message = "connection to the robot at " + options_.url + " lost during the dry run" +
                     (impl_->socket.closeCode() == QWebSocketProtocol::CloseCodeTooMuchData
                          ? " (it sent a message over the " + std::to_string(rosbridge::kMaxMessageBytes) +
                                " bytes Heed accepts)"
                          : std::string());
  } else {
    impl_->socket.abort();
    result.status = LinkStatus::kTimeout;
    result.message =
        "the robot did not answer the dry run within " + Seconds(options_.reply_timeout_s) + " s";
  }
  return result;
}

SendResult RobotLink::Send(const ApprovedTask& task,
                           const std::function<void(const StepProgress&)>& on_step) {
  SendResult result;
  impl_->cancel = false;
  const std::string id = impl_->NextId(std::string("send_action_goal:") + rosbridge::kExecuteTaskAction);
  std::string text, why;
  if (!Outgoing(
          task,
          [&](const std::string& task_json) {
            return Json{{"op", "send_action_goal"},
                        {"id", id},
                        {"action", rosbridge::kExecuteTaskAction},
                        {"action_type", rosbridge::kExecuteTaskType},
                        {"args", {{rosbridge::kFieldTaskJson, task_json}}},
                        {"feedback", true}};
          },
          &text, &why)) {
    result.status = LinkStatus::kBadRequest;
    result.message = "not sent: " + why;
    return result;
  }
  if (Connect(&result.message) != LinkStatus::kOk) {
    result.status = LinkStatus::kUnreachable;
    return result;
  }
  impl_->SendText(text);
  text.clear();
  const std::string n_steps = std::to_string(task.steps.size());
  ReplyWait wait(&impl_->socket);
  bool heard = false;        // any message of this goal
  bool user_cancel = false;  // the cancel came from Cancel(), not from the timeout
  StepProgress last;
  auto send_cancel = [&] {
    result.cancel_sent = true;
    result.cancel_after_step = result.steps_done;
    impl_->SendText(WriteRosbridgeMessage(
        Json{{"op", "cancel_action_goal"}, {"id", id}, {"action", rosbridge::kExecuteTaskAction}}));
    impl_->socket.flush();
    wait.StartDeadline(Ms(options_.cancel_wait_s));
  };
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, wait.context(), [&] {
    if (impl_->cancel && !result.cancel_sent && !wait.done) {
      user_cancel = true;
      send_cancel();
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
  auto on_message = [&](const std::string& message) {
    if (wait.done) return;
    GoalReply r = ReadGoalReply(message, id);
    switch (r.kind) {
      case GoalReply::Kind::kOther:
        return;  // not this goal's: the silence clock goes on
      case GoalReply::Kind::kMalformed:
        return finish(LinkStatus::kMalformedReply, r.text);
      case GoalReply::Kind::kBridgeError:
        return finish(LinkStatus::kFailed, r.text);
      case GoalReply::Kind::kBridgeFailure:
        return finish(LinkStatus::kBridgeFailure,
                      "the robot's rosbridge server could not run the goal: " + r.text +
                          BridgeFailureHint(r.text, "action server /simon/execute_task"));
      case GoalReply::Kind::kFeedback:
        heard = true;
        wait.Heard();
        last = r.progress;
        if (last.state == "done") result.steps_done = std::max(result.steps_done, last.step);
        if (on_step) on_step(last);
        return;
      case GoalReply::Kind::kResult:
        break;
    }
    heard = true;
    result.failed_step = r.failed_step;
    if (r.has_desk) {
      result.has_desk = true;
      result.desk = std::move(r.desk);
    }
    if (r.status == rosbridge::kStatusCanceled) {
      // Simon says how far it got; another robot may not.
      return finish(LinkStatus::kCanceled, !r.message.empty()
                                               ? r.message
                                               : "canceled after " + std::to_string(result.steps_done) +
                                                     " of " + n_steps + " steps");
    }
    if (r.status == rosbridge::kStatusSucceeded && r.success) {
      if (result.cancel_sent) {
        return finish(
            LinkStatus::kCancelTooLate,
            "the cancel came too late: the robot carried out all " + n_steps +
                " steps (the cancel went out after step " + std::to_string(result.cancel_after_step) +
                "; a rosbridge server with send_action_goals_in_new_thread:=false reads it only after "
                "the goal ends)");
      }
      return finish(LinkStatus::kOk, "the robot carried out all " + n_steps + " steps");
    }
    if (result.failed_step > 0) {
      return finish(LinkStatus::kRefused, "the robot refused step " + std::to_string(result.failed_step) +
                                              step_name(result.failed_step) + ": " + r.message);
    }
    finish(LinkStatus::kFailed, "the robot did not carry out the task: " + r.message);
  };
  QObject::connect(&impl_->socket, &QWebSocket::textMessageReceived, wait.context(),
                   [&](const QString& t) { on_message(t.toStdString()); });
  QObject::connect(&impl_->socket, &QWebSocket::binaryMessageReceived, wait.context(),
                   [&](const QByteArray& b) { on_message(b.toStdString()); });
  poll.start(20);
  wait.Run(Ms(options_.reply_timeout_s));
  std::string timeout_message;
  if (wait.timed_out && !wait.done && !wait.lost) {
    // The robot fell silent: ask it to cancel and wait for its answer before
    // closing (closing at once would drop the queued cancel, and rosbridge
    // does not cancel a goal whose client left).
    const std::string where = last.step > 0
                                  ? " during step " + std::to_string(last.step) + " of " +
                                        std::to_string(last.total) + step_name(last.step) + ", " + last.state
                                  : " before the first step";
    timeout_message = "no reply from the robot within " + Seconds(options_.reply_timeout_s) + " s" + where;
    if (!heard) {
      timeout_message +=
          " (no message at all for the goal: is the action server /simon/execute_task up? an older "
          "rosbridge server does not answer a goal the action server rejected, as a busy robot does)";
    }
    if (connected()) {
      send_cancel();
      wait.Run(0);
    }
  }
  poll.stop();
  if (!timeout_message.empty()) {
    std::string after;
    if (wait.done) {
      after = result.status == LinkStatus::kCanceled
                  ? "; asked it to cancel: " + result.message
                  : "; asked it to cancel; it then answered: " + result.message;
    } else if (wait.lost) {
      after = "; asked it to cancel, and the connection dropped";
    } else {
      after = "; asked it to cancel: no answer within " + Seconds(options_.cancel_wait_s) +
              " s (the robot may still be moving)";
    }
    impl_->socket.abort();
    result.status = LinkStatus::kTimeout;
    result.message = timeout_message + after + "; closed the link";
    return result;
  }
  if (wait.done) {
    if (result.status == LinkStatus::kMalformedReply) impl_->socket.abort();
    return result;
  }
  const std::string where = last.step > 0
                                ? " during step " + std::to_string(last.step) + " of " +
                                      std::to_string(last.total) + step_name(last.step) + ", " + last.state
                                : " before the first step";
  if (wait.lost) {
    const bool too_big = impl_->socket.closeCode() == QWebSocketProtocol::CloseCodeTooMuchData;
    result.status = LinkStatus::kConnectionLost;
    result.message =
        "connection to the robot at " + options_.url + " lost" + where + "; " +
        std::to_string(result.steps_done) + " step(s) reported done" +
        (result.cancel_sent ? ", a cancel sent after step " + std::to_string(result.cancel_after_step)
                            : std::string()) +
        (too_big ? " (it sent a message over the " + std::to_string(rosbridge::kMaxMessageBytes) +
                       " bytes Heed accepts)"
                 : std::string()) +
        " (check the desk before resending)";
    return result;
  }
  // The cancel's deadline passed with no result (user_cancel).
  (void)user_cancel;
  result.status = LinkStatus::kCancelNotConfirmed;
  result.message = "asked the robot to cancel after step " + std::to_string(result.cancel_after_step) +
                   " of " + n_steps + "; no result within " + Seconds(options_.cancel_wait_s) + " s, " +
                   std::to_string(result.steps_done) +
                   " step(s) reported done since: the robot may still be moving (a rosbridge server with "
                   "send_action_goals_in_new_thread:=false reads a cancel only after the goal ends)";
  return result;
}

}  // namespace heed
