// The robot link against what a real rosbridge 2.x server sends (issue 24),
// and Simon's stand-in answering as one does (issues 23 and 24): a scripted
// bridge for the shapes simon-sim does not make on its own, and SimonServer
// through its reader for the rest. Each of these failed before its fix.
#include <functional>
#include <string>
#include <vector>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <QWebSocket>
#include <QWebSocketServer>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "engine/robot/robot_link.h"
#include "engine/robot/rosbridge.h"
#include "engine/robot/simon_server.h"
#include "tests/support/task1_approved.h"

namespace heed {
namespace {

using Json = nlohmann::json;

QCoreApplication* App() {
  static int argc = 1;
  static char name[] = "bridge_faults_test";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* app = new QCoreApplication(argc, argv);
  return app;
}

ApprovedTask Task1() { return testing::Task1Approved(); }

RobotLinkOptions Options(const std::string& url, double timeout_s = 2.0, double cancel_wait_s = 0.5) {
  RobotLinkOptions o;
  o.url = url;
  o.reply_timeout_s = timeout_s;
  o.cancel_wait_s = cancel_wait_s;
  o.connect_timeout_s = 1.0;
  o.connect_attempts = 2;
  o.retry_delay_s = 0.05;
  return o;
}

// A rosbridge server whose answers a test writes: `respond` gets every
// message the client sends (parsed) and returns the texts to send back.
class ScriptedBridge {
 public:
  using Respond = std::function<std::vector<std::string>(const Json&)>;
  explicit ScriptedBridge(Respond respond) : respond_(std::move(respond)) {
    App();
    EXPECT_TRUE(server_.listen(QHostAddress::LocalHost, 0));
    QObject::connect(&server_, &QWebSocketServer::newConnection, &server_, [this] {
      while (QWebSocket* socket = server_.nextPendingConnection()) {
        QObject::connect(socket, &QWebSocket::textMessageReceived, socket,
                         [this, socket](const QString& text) {
                           const Json m = Json::parse(text.toStdString());
                           received.push_back(m);
                           for (const std::string& r : respond_(m))
                             socket->sendTextMessage(QString::fromStdString(r));
                         });
        QObject::connect(socket, &QWebSocket::disconnected, socket, &QObject::deleteLater);
      }
    });
  }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(server_.serverPort()); }
  std::vector<Json> received;

 private:
  Respond respond_;
  QWebSocketServer server_{"scripted bridge", QWebSocketServer::NonSecureMode};
};

std::string Failure(const Json& m, const std::string& reason) {
  return Json{{"op", "action_result"}, {"id", m["id"]}, {"action", m["action"]},
              {"values", reason},      {"status", 0},   {"result", false}}
      .dump();
}

std::string Feedback(const Json& id, int step, const char* state) {
  return Json{{"op", "action_feedback"},
              {"id", id},
              {"action", rosbridge::kExecuteTaskAction},
              {"values", {{"step", step}, {"total", 8}, {"action", "moveUp(1)"}, {"state", state}}}}
      .dump();
}

// Before: "malformed reply: malformed result: expected status and values ..." (exit 6).
TEST(BridgeFaults, AGoalTheBridgeCannotRunShowsItsReasonNotMalformed) {
  for (const std::string reason :
       {"Action goal was rejected", "No module named 'heed_interfaces'", "No action server available"}) {
    ScriptedBridge bridge([&](const Json& m) {
      if (m["op"] == "send_action_goal") return std::vector<std::string>{Failure(m, reason)};
      return std::vector<std::string>{};
    });
    RobotLink link(Options(bridge.url()));
    const SendResult r = link.Send(Task1());
    EXPECT_EQ(r.status, LinkStatus::kBridgeFailure) << r.message;
    EXPECT_EQ(r.message.rfind("the robot's rosbridge server could not run the goal: " + reason, 0), 0u)
        << r.message;
    EXPECT_EQ(r.message.find("malformed"), std::string::npos) << r.message;
    EXPECT_TRUE(link.connected());  // nothing untrusted about the stream
  }
}

TEST(BridgeFaults, ADryRunTheBridgeCannotRunShowsItsReason) {
  ScriptedBridge bridge([](const Json& m) {
    return std::vector<std::string>{Json{
        {"op", "service_response"},
        {"id", m["id"]},
        {"service", m["service"]},
        {"values", "Service /simon/check_task does not exist"},
        {"result", false}}.dump()};
  });
  RobotLink link(Options(bridge.url()));
  const CheckResult c = link.Check(Task1());
  EXPECT_EQ(c.status, LinkStatus::kBridgeFailure);
  EXPECT_EQ(c.message.rfind(
                "the robot's rosbridge server could not run the dry run: Service /simon/check_task does not "
                "exist (is the robot's service /simon/check_task up?",
                0),
            0u)
      << c.message;
}

// A late message of an earlier goal (one whose cancel was not confirmed)
// reaches the next dry run and the next goal: ignored, not fatal. Before,
// the dry run took the goal's feedback for "an unexpected reply" (exit 6).
TEST(BridgeFaults, LateMessagesOfAnEarlierGoalAreIgnored) {
  Json first_goal;
  ScriptedBridge bridge([&](const Json& m) -> std::vector<std::string> {
    if (m["op"] == "send_action_goal" && first_goal.is_null()) {
      first_goal = m["id"];
      return {Feedback(first_goal, 1, "started")};  // and nothing more, a cancel included
    }
    if (m["op"] == "call_service") {
      return {Feedback(first_goal, 1, "done"),
              Json{{"op", "action_result"},
                   {"id", first_goal},
                   {"action", rosbridge::kExecuteTaskAction},
                   {"values", {{"success", true}, {"message", ""}, {"failed_step", 0}, {"desk_json", ""}}},
                   {"status", 4},
                   {"result", true}}
                  .dump(),
              Json{{"op", "service_response"},
                   {"id", m["id"]},
                   {"service", m["service"]},
                   {"values", {{"ok", true}, {"step", 0}, {"reason", ""}}},
                   {"result", true}}
                  .dump()};
    }
    if (m["op"] == "send_action_goal") {
      return {Json{{"op", "service_response"},
                   {"id", "call_service:earlier"},
                   {"values", {{"ok", true}}},
                   {"result", true}}
                  .dump(),
              Feedback(first_goal, 2, "started"),
              Json{{"op", "action_result"},
                   {"id", m["id"]},
                   {"action", rosbridge::kExecuteTaskAction},
                   {"values", {{"success", true}, {"message", "ok"}, {"failed_step", 0}, {"desk_json", ""}}},
                   {"status", 4},
                   {"result", true}}
                  .dump()};
    }
    return {};
  });
  RobotLink link(Options(bridge.url(), 2.0, 0.3));
  const SendResult first = link.Send(Task1(), [&](const StepProgress& p) {
    if (p.step == 1) link.Cancel();
  });
  EXPECT_EQ(first.status, LinkStatus::kCancelNotConfirmed) << first.message;
  const CheckResult dry = link.Check(Task1());
  EXPECT_EQ(dry.status, LinkStatus::kOk) << dry.message;
  std::vector<StepProgress> progress;
  const SendResult second = link.Send(Task1(), [&](const StepProgress& p) { progress.push_back(p); });
  EXPECT_EQ(second.status, LinkStatus::kOk) << second.message;
  EXPECT_TRUE(progress.empty());  // the earlier goal's feedback is not this one's
}

// A goal no one answers: a timeout naming the likely causes, then a cancel
// sent and waited for before the link closes. Before: the cancel was sent
// and the link aborted at once (the cancel dropped), with no hint.
TEST(BridgeFaults, AGoalNeverAnsweredTimesOutNamingTheCausesAndIsCanceledBeforeClosing) {
  ScriptedBridge bridge([](const Json&) { return std::vector<std::string>{}; });
  RobotLink link(Options(bridge.url(), 0.3, 0.3));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kTimeout);
  EXPECT_EQ(
      r.message,
      "no reply from the robot within 0.3 s before the first step (no message at all for the goal: is the "
      "action "
      "server /simon/execute_task up? an older rosbridge server does not answer a goal the action server "
      "rejected, as a busy robot does); asked it to cancel: no answer within 0.3 s (the robot may still be "
      "moving); closed the link");
  ASSERT_EQ(bridge.received.size(), 2u);
  EXPECT_EQ(bridge.received[1]["op"], "cancel_action_goal");
  EXPECT_EQ(bridge.received[1]["id"], bridge.received[0]["id"]);
  EXPECT_FALSE(link.connected());
}

TEST(BridgeFaults, OnItsOwnTimeoutTheLinkReportsTheConfirmedCancel) {
  ScriptedBridge bridge([](const Json& m) -> std::vector<std::string> {
    if (m["op"] == "send_action_goal") return {Feedback(m["id"], 1, "started")};
    if (m["op"] == "cancel_action_goal") {
      return {Json{
          {"op", "action_result"},
          {"id", m["id"]},
          {"action", rosbridge::kExecuteTaskAction},
          {"values",
           {{"success", false},
            {"message", "canceled after 0 of 8 step(s)"},
            {"failed_step", 0},
            {"desk_json", ""}}},
          {"status", 5},
          {"result",
           true}}.dump()};
    }
    return {};
  });
  RobotLink link(Options(bridge.url(), 0.3, 2.0));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kTimeout);
  EXPECT_EQ(
      r.message,
      "no reply from the robot within 0.3 s during step 1 of 8 (moveUp(1)), started; asked it to cancel: "
      "canceled after 0 of 8 step(s); closed the link");
}

// Against simon-sim as rosbridge is by default (one reader per client): the
// cancel is read only when the goal has ended, and the link says so.
// Before: reported "canceled" (simon-sim cancelled at once).
TEST(BridgeFaults, CancelInRosbridgesDefaultThreadingIsReportedTooLate) {
  App();
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0.02;
  SimonServer simon(o);  // bridge_threads kShared, the default
  ASSERT_TRUE(simon.Listen().ok());
  RobotLink link(Options(simon.url(), 2.0, 5.0));
  const SendResult r = link.Send(Task1(), [&](const StepProgress& p) {
    if (p.step == 2 && p.state == "done") link.Cancel();
  });
  EXPECT_EQ(r.status, LinkStatus::kCancelTooLate) << r.message;
  EXPECT_EQ(r.steps_done, 8);
  EXPECT_EQ(r.cancel_after_step, 2);
  EXPECT_EQ(r.message,
            "the cancel came too late: the robot carried out all 8 steps (the cancel went out after step 2; "
            "a rosbridge "
            "server with send_action_goals_in_new_thread:=false reads it only after the goal ends)");
}

TEST(BridgeFaults, CancelWithAGoalThreadIsReportedCanceledAfterTheStep) {
  App();
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0.05;
  o.bridge_threads = SimonServerOptions::BridgeThreads::kNew;
  SimonServer simon(o);
  ASSERT_TRUE(simon.Listen().ok());
  RobotLink link(Options(simon.url(), 2.0, 5.0));
  const SendResult r = link.Send(Task1(), [&](const StepProgress& p) {
    if (p.step == 2 && p.state == "done") link.Cancel();
  });
  EXPECT_EQ(r.status, LinkStatus::kCanceled) << r.message;
  EXPECT_EQ(r.message, "canceled after " + std::to_string(r.steps_done) + " of 8 step(s)");
  EXPECT_GE(r.steps_done, 2);
}

// ---- Simon's stand-in as a rosbridge server, through its reader ----

struct LocalSimon {
  explicit LocalSimon(SimonServerOptions o = {}) {
    App();
    o.port = 0;
    o.log = [this](const std::string& line) { log.push_back(line); };
    server = std::make_unique<SimonServer>(o);
    client = server->OpenLocalClient([this](const std::string& r) { replies.push_back(r); });
  }
  static SimonServerOptions Fast() {
    SimonServerOptions o;
    o.step_time_s = 0;
    return o;
  }
  void Send(const std::string& text) { server->Receive(client, text); }
  void RunUntilIdle() {
    QElapsedTimer guard;
    guard.start();
    while (!server->idle() && guard.elapsed() < 10000) QCoreApplication::processEvents();
    QCoreApplication::processEvents();
  }
  std::vector<Json> Parsed() const {
    std::vector<Json> out;
    for (const std::string& r : replies) out.push_back(Json::parse(r));  // throws on a reply that is not JSON
    return out;
  }
  std::unique_ptr<SimonServer> server;
  int client = 0;
  std::vector<std::string> replies;
  std::vector<std::string> log;
};

std::string Goal(const std::string& task_json, const Json& id = "g") {
  return Json{{"op", "send_action_goal"},
              {"id", id},
              {"action", rosbridge::kExecuteTaskAction},
              {"action_type", rosbridge::kExecuteTaskType},
              {"args", {{"task_json", task_json}}}}
      .dump();
}

// Issue 23, item 1. Before: type_error.302 escaped Qt's event handler and
// `heed simon-sim` exited 1.
TEST(SimonAsABridge, NonStringIdsServicesAndActionsDoNotKillIt) {
  LocalSimon simon(LocalSimon::Fast());
  simon.Send(R"({"op":"call_service","id":5,"service":"/simon/check_task","args":{"task_json":"{}"}})");
  simon.Send(R"({"op":"call_service","id":"c","service":7,"args":{"task_json":"{}"}})");
  simon.Send(
      R"({"op":"send_action_goal","id":"g","action":5,"action_type":"heed_interfaces/action/ExecuteTask","args":{}})");
  simon.Send(R"({"op":"cancel_action_goal","id":7,"action":"/simon/execute_task"})");
  simon.RunUntilIdle();
  const std::vector<Json> r = simon.Parsed();
  // The service call is answered with the id as sent; the others are what a
  // bridge only logs.
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0]["op"], "service_response");
  EXPECT_EQ(r[0]["id"], 5);
  EXPECT_EQ(r[0]["result"], true);
  EXPECT_EQ(r[0]["values"]["ok"], false);
  // Still serving.
  simon.Send(Goal(TaskScriptToJson(Task1())));
  simon.RunUntilIdle();
  const std::vector<Json> after = simon.Parsed();
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[1]["status"], rosbridge::kStatusSucceeded);
}

// Issue 23, item 1. Before: the refusal quoted the parser's cut UTF-8
// sequence and writing the reply threw type_error.316.
TEST(SimonAsABridge, ATaskThatFailsToParseAtANonAsciiByteGetsAValidReply) {
  LocalSimon simon(LocalSimon::Fast());
  simon.Send(Goal("{\"format\":\"heed-task/1\",\"name\":\xc3\xa9}"));
  simon.Send(Json{{"op", "call_service"},
                  {"id", "c"},
                  {"service", rosbridge::kCheckTaskService},
                  {"args", {{"task_json", "{\"format\":\"heed-task/1\",\"name\":\xc3\xa9}"}}}}
                 .dump());
  simon.RunUntilIdle();
  const std::vector<Json> r = simon.Parsed();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0]["op"], "action_result");
  EXPECT_EQ(r[0]["status"], rosbridge::kStatusAborted);
  EXPECT_EQ(r[0]["result"], true);
  EXPECT_EQ(r[0]["values"]["message"].get<std::string>().rfind("goal \"g\" task_json", 0), 0u) << r[0].dump();
  EXPECT_EQ(r[1]["values"]["ok"], false);
}

// Issue 24, item 3: a real bridge sends result true with the status for a
// goal the action server accepted; before, simon-sim sent false for an
// aborted goal and roslib showed "[object Object]".
TEST(SimonAsABridge, AnAbortedGoalHasResultTrueAndTheReasonInItsValues) {
  LocalSimon simon(LocalSimon::Fast());
  ApprovedTask t = Task1();
  t.steps[2] = TaskAction{"moveDown", {3}};
  simon.Send(Goal(TaskScriptToJson(t)));
  simon.RunUntilIdle();
  const std::vector<Json> r = simon.Parsed();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0]["status"], rosbridge::kStatusAborted);
  EXPECT_EQ(r[0]["result"], true);
  EXPECT_EQ(r[0]["values"]["failed_step"], 3);
  EXPECT_EQ(r[0]["values"]["message"], "block 3 is not held (the hand holds block 1)");
}

// Issue 24: what a bridge only logs gets no reply; lenient, a status.
// Before: a status message for each.
TEST(SimonAsABridge, WhatABridgeOnlyLogsGetsNoReplyUnlessLenient) {
  const std::vector<std::string> logged_only = {
      "{\"op\": \"call_service\", \"id\": ",  // not JSON
      R"({"id":"x"})",                        // no op
      R"({"op":"subscribe","id":"s","topic":"/x"})",
      R"({"op":"send_action_goal","id":"g","action":"/simon/execute_task","args":{}})",  // no action_type
      R"({"op":"cancel_action_goal","id":"nothing","action":"/simon/execute_task"})",
  };
  for (bool lenient : {false, true}) {
    SimonServerOptions o = LocalSimon::Fast();
    o.lenient = lenient;
    LocalSimon simon(o);
    for (const std::string& m : logged_only) simon.Send(m);
    simon.RunUntilIdle();
    const std::vector<Json> r = simon.Parsed();
    if (!lenient) {
      EXPECT_TRUE(r.empty()) << simon.replies[0];
      EXPECT_EQ(simon.log.size(), logged_only.size());
    } else {
      ASSERT_EQ(r.size(), logged_only.size());
      for (const Json& m : r) EXPECT_EQ(m["op"], "status");
    }
  }
}

// Issue 24, items 2 and 4: a client's goal goes on when it leaves (rosbridge
// does not cancel it), and a second goal meanwhile is rejected in the
// bridge's failure shape. Before: the goal stopped; "Simon is busy" came as
// an aborted result.
TEST(SimonAsABridge, AGoalGoesOnWhenItsClientLeavesAndASecondIsRejected) {
  SimonServerOptions o = LocalSimon::Fast();
  o.step_time_s = 0.001;
  LocalSimon simon(o);
  simon.Send(Goal(TaskScriptToJson(Task1())));
  QCoreApplication::processEvents();
  simon.server->CloseLocalClient(simon.client);
  std::vector<std::string> other;
  const int second = simon.server->OpenLocalClient([&](const std::string& r) { other.push_back(r); });
  simon.server->Receive(second, Goal(TaskScriptToJson(Task1()), "g2"));
  simon.RunUntilIdle();
  EXPECT_EQ(simon.server->goals_finished(), 1);
  ASSERT_FALSE(simon.log.empty());
  EXPECT_EQ(simon.log.back(), "goal \"g\": carried out 8 step(s)");
  ASSERT_EQ(other.size(), 1u);
  const Json rejected = Json::parse(other[0]);
  EXPECT_EQ(rejected["result"], false);
  EXPECT_EQ(rejected["status"], 0);
  EXPECT_EQ(rejected["values"], "Action goal was rejected");
  EXPECT_EQ(rejected["id"], "g2");
}

// Issue 23, item 7: an impossible desk in a goal is refused with the reason.
TEST(SimonAsABridge, AGoalOnAnImpossibleDeskIsAbortedWithTheReason) {
  LocalSimon simon(LocalSimon::Fast());
  ApprovedTask overlapping = Task1();
  overlapping.desk.blocks[1].x_m = overlapping.desk.blocks[0].x_m + 0.01;  // block 2 on block 4
  ApprovedTask off = Task1();
  off.desk.blocks[3].x_m = 0.7;  // block 1 off a 1.2 m table
  simon.Send(Goal(TaskScriptToJson(overlapping)));
  simon.Send(Goal(TaskScriptToJson(off), "g2"));
  simon.RunUntilIdle();
  const std::vector<Json> r = simon.Parsed();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0]["status"], rosbridge::kStatusAborted);
  EXPECT_EQ(r[0]["values"]["message"],
            "the task script's desk is not one Simon can start from: block 2 at (-0.290, 0.050) m overlaps "
            "block 4 at "
            "(-0.300, 0.050) m: two blocks cannot stand in one place");
  EXPECT_EQ(r[1]["values"]["message"],
            "the task script's desk is not one Simon can start from: block 1 at (0.700, 0.050) m stands off "
            "the table "
            "(1.200 x 0.800 m)");
  SimonServerOptions o;
  o.use_start_desk = true;
  o.start_desk = overlapping.desk;
  std::string why;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_EQ(why.rfind("start_desk: block 2 at (-0.290, 0.050) m overlaps block 4", 0), 0u) << why;
}

// Over a real socket: a binary frame is read as rosbridge reads one (its
// bytes as JSON), and a message over the limit closes that connection with
// the WebSocket's "too big" code while Simon goes on serving. Before: no
// reply to the binary frame; any size buffered and parsed.
TEST(SimonAsABridge, ABinaryFrameIsAnsweredAndAMessageOverTheLimitIsRefused) {
  App();
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0;
  std::vector<std::string> log;
  o.log = [&](const std::string& line) { log.push_back(line); };
  SimonServer simon(o);
  ASSERT_TRUE(simon.Listen().ok());
  QWebSocket raw;
  std::vector<Json> received;
  QEventLoop loop;
  QObject::connect(&raw, &QWebSocket::connected, &loop, [&] {
    raw.sendBinaryMessage(QByteArray::fromStdString(Json{
        {"op", "call_service"},
        {"id", "b"},
        {"service", rosbridge::kCheckTaskService},
        {"args",
         {{"task_json", TaskScriptToJson(Task1())}}}}.dump()));
  });
  QObject::connect(&raw, &QWebSocket::textMessageReceived, &loop, [&](const QString& text) {
    received.push_back(Json::parse(text.toStdString()));
    loop.quit();
  });
  QTimer::singleShot(5000, &loop, &QEventLoop::quit);
  raw.open(QUrl(QString::fromStdString(simon.url())));
  loop.exec();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0]["id"], "b");
  EXPECT_EQ(received[0]["values"]["ok"], true);

  QEventLoop closed;
  QObject::connect(&raw, &QWebSocket::disconnected, &closed, &QEventLoop::quit);
  QTimer::singleShot(10000, &closed, &QEventLoop::quit);
  raw.sendTextMessage(QString(static_cast<int>(rosbridge::kMaxMessageBytes) + 1, QChar('x')));
  closed.exec();
  EXPECT_EQ(raw.state(), QAbstractSocket::UnconnectedState);
  EXPECT_EQ(raw.closeCode(), QWebSocketProtocol::CloseCodeTooMuchData);
  bool logged = false;
  for (const std::string& l : log) logged |= l.find("over the limit of 10485760 bytes") != std::string::npos;
  EXPECT_TRUE(logged);
  RobotLink link(Options(simon.url()));
  EXPECT_EQ(link.Send(Task1()).status, LinkStatus::kOk);
}

// Issue 23, item 6: a task too large for one rosbridge message is not sent.
TEST(BridgeFaults, ATaskOverTheMessageLimitIsNotSent) {
  ScriptedBridge bridge([](const Json&) { return std::vector<std::string>{}; });
  RobotLink link(Options(bridge.url()));
  ApprovedTask t = Task1();
  t.name = std::string(static_cast<size_t>(rosbridge::kMaxMessageBytes), 'n');
  const SendResult r = link.Send(t);
  EXPECT_EQ(r.status, LinkStatus::kBadRequest);
  EXPECT_NE(r.message.find("over the 10485760 a rosbridge message may carry (max_message_size)"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(link.Check(t).status, LinkStatus::kBadRequest);
  EXPECT_TRUE(bridge.received.empty());
}

}  // namespace
}  // namespace heed
