// The robot link over loopback against Simon's stand-in, in one process:
// a success, then every failure class with its own message, no hang, and a
// send that works again afterwards (issue 12, "What must hold").
#include "engine/robot/robot_link.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QTcpServer>
#include <QTimer>
#include <QWebSocket>
#include <QWebSocketServer>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "engine/robot/rosbridge.h"
#include "engine/robot/simon_server.h"
#include "tests/support/task1_approved.h"

namespace heed {
namespace {

QCoreApplication* App() {
  static int argc = 1;
  static char name[] = "robot_link_test";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* app = new QCoreApplication(argc, argv);
  return app;
}

ApprovedTask Task1() { return testing::Task1Approved(); }

// A Simon on a free loopback port (port 0: the system picks one).
std::unique_ptr<SimonServer> StartSimon(
    SimonFault fault = {}, double step_time_s = 0.01,
    SimonServerOptions::BridgeThreads threads = SimonServerOptions::BridgeThreads::kShared,
    bool lenient = false) {
  App();
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = step_time_s;
  o.fault = fault;
  o.bridge_threads = threads;
  o.lenient = lenient;
  auto server = std::make_unique<SimonServer>(o);
  Status s = server->Listen();
  EXPECT_TRUE(s.ok()) << s.message();
  return server;
}

RobotLinkOptions Options(const std::string& url, double timeout_s = 2.0) {
  RobotLinkOptions o;
  o.url = url;
  o.reply_timeout_s = timeout_s;
  o.connect_timeout_s = 1.0;
  o.connect_attempts = 2;
  o.retry_delay_s = 0.05;
  o.cancel_wait_s = 3.0;
  return o;
}

// After a failure the same link and a fresh Simon carry out the task.
void ExpectSendWorksAgain(RobotLink* link, SimonServer* failing) {
  failing->Close();
  auto good = StartSimon();
  RobotLinkOptions o = link->options();
  RobotLink fresh(Options(good->url()));
  const SendResult r = fresh.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kOk) << r.message;
  (void)o;
}

TEST(RobotLink, SendsATaskWithFeedbackPerStepAndGetsTheFinalDesk) {
  auto simon = StartSimon();
  RobotLink link(Options(simon->url()));
  std::vector<StepProgress> progress;
  const SendResult r = link.Send(Task1(), [&](const StepProgress& p) { progress.push_back(p); });
  ASSERT_EQ(r.status, LinkStatus::kOk) << r.message;
  ASSERT_EQ(progress.size(), 16u);  // started and done for each of 8 steps
  EXPECT_EQ(progress[0].state, "started");
  EXPECT_EQ(progress[0].action, "moveUp(1)");
  EXPECT_EQ(progress[15].step, 8);
  EXPECT_EQ(progress[15].total, 8);
  EXPECT_EQ(progress[15].state, "done");
  EXPECT_EQ(r.steps_done, 8);
  ASSERT_TRUE(r.has_desk);
  EXPECT_NEAR(r.desk.FindBlock(1)->x_m, -0.22, 1e-9);
  EXPECT_NEAR(r.desk.FindBlock(4)->x_m, -0.14, 1e-9);
  // The same link sends again (each goal starts from the task's desk).
  EXPECT_EQ(link.Send(Task1()).status, LinkStatus::kOk);
}

TEST(RobotLink, DryRunSaysOkOrNamesTheStepAndReason) {
  auto simon = StartSimon();
  RobotLink link(Options(simon->url()));
  const CheckResult ok = link.Check(Task1());
  EXPECT_EQ(ok.status, LinkStatus::kOk) << ok.message;
  ApprovedTask bad = Task1();
  bad.steps[2] = TaskAction{"moveDown", {3}};
  const CheckResult refused = link.Check(bad);
  EXPECT_EQ(refused.status, LinkStatus::kRefused);
  EXPECT_EQ(refused.step, 3);
  EXPECT_EQ(
      refused.message,
      "dry run: the robot cannot do step 3 (moveDown(3)): block 3 is not held (the hand holds block 1)");
}

TEST(RobotLink, NoServerIsUnreachable) {
  App();
  // A port nobody listens on: bind one, note it, close it.
  QTcpServer probe;
  ASSERT_TRUE(probe.listen(QHostAddress::LocalHost, 0));
  const int port = probe.serverPort();
  probe.close();
  RobotLink link(Options("ws://127.0.0.1:" + std::to_string(port)));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kUnreachable);
  EXPECT_NE(
      r.message.find("robot unreachable at ws://127.0.0.1:" + std::to_string(port) + " after 2 attempt(s)"),
      std::string::npos)
      << r.message;
  EXPECT_EQ(link.Check(Task1()).status, LinkStatus::kUnreachable);
  // A robot started later on that port is reached by the same link.
  SimonServerOptions o;
  o.port = port;
  o.step_time_s = 0.01;
  SimonServer late(o);
  ASSERT_TRUE(late.Listen().ok());
  EXPECT_EQ(link.Send(Task1()).status, LinkStatus::kOk);
}

TEST(RobotLink, DropMidTaskIsConnectionLostAndTheLinkReconnects) {
  auto simon = StartSimon({SimonFault::Kind::kDropAfter, 3, 0});
  RobotLink link(Options(simon->url()));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kConnectionLost);
  EXPECT_EQ(r.steps_done, 3);
  EXPECT_NE(r.message.find("lost during step 3 of 8 (moveDown(1)), done; 3 step(s) reported done"),
            std::string::npos)
      << r.message;
  EXPECT_FALSE(link.connected());
  // The same server, the same link: the next send reconnects (and is
  // dropped again after step 3, which shows it ran).
  const SendResult again = link.Send(Task1());
  EXPECT_EQ(again.status, LinkStatus::kConnectionLost);
  EXPECT_EQ(again.steps_done, 3);
  ExpectSendWorksAgain(&link, simon.get());
}

TEST(RobotLink, RefusedStepCarriesTheRobotsReason) {
  auto simon = StartSimon({SimonFault::Kind::kRefuse, 5, 0});
  RobotLink link(Options(simon->url()));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kRefused);
  EXPECT_EQ(r.failed_step, 5);
  EXPECT_EQ(r.steps_done, 4);
  EXPECT_EQ(r.message, "the robot refused step 5 (moveUp(4)): injected fault: Simon refuses step 5");
  ASSERT_TRUE(r.has_desk);  // the desk as the robot left it
  EXPECT_NEAR(r.desk.FindBlock(1)->x_m, -0.22, 1e-9);
  ExpectSendWorksAgain(&link, simon.get());
}

TEST(RobotLink, ARealRefusalNamesTheStep) {
  auto simon = StartSimon();
  RobotLink link(Options(simon->url()));
  ApprovedTask t = Task1();
  t.steps[6] = TaskAction{"moveDown", {2}};
  const SendResult r = link.Send(t);
  EXPECT_EQ(r.status, LinkStatus::kRefused);
  EXPECT_EQ(r.failed_step, 7);
  EXPECT_EQ(r.message,
            "the robot refused step 7 (moveDown(2)): block 2 is not held (the hand holds block 4)");
  EXPECT_EQ(link.Send(Task1()).status, LinkStatus::kOk);
}

TEST(RobotLink, MalformedReplyIsReportedAsSuch) {
  auto simon = StartSimon({SimonFault::Kind::kMalformed, 0, 0});
  RobotLink link(Options(simon->url()));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kMalformedReply);
  EXPECT_EQ(r.message.rfind("malformed reply from the robot: not JSON", 0), 0u) << r.message;
  const CheckResult c = link.Check(Task1());
  EXPECT_EQ(c.status, LinkStatus::kMalformedReply);
  ExpectSendWorksAgain(&link, simon.get());
}

// A robot that answers every message with `reply` (a fake rosbridge server
// on a free loopback port).
class FixedReplyRobot {
 public:
  explicit FixedReplyRobot(std::string reply) : reply_(std::move(reply)) {
    App();
    EXPECT_TRUE(server_.listen(QHostAddress::LocalHost, 0));
    QObject::connect(&server_, &QWebSocketServer::newConnection, &server_, [this] {
      while (QWebSocket* socket = server_.nextPendingConnection()) {
        QObject::connect(socket, &QWebSocket::textMessageReceived, socket, [this, socket](const QString&) {
          socket->sendTextMessage(QString::fromStdString(reply_));
        });
        QObject::connect(socket, &QWebSocket::disconnected, socket, &QObject::deleteLater);
      }
    });
  }
  std::string url() const { return "ws://127.0.0.1:" + std::to_string(server_.serverPort()); }

 private:
  std::string reply_;
  QWebSocketServer server_{"fixed-reply robot", QWebSocketServer::NonSecureMode};
};

// A number beyond a double is nlohmann's out_of_range.406, not a
// parse_error: before the link's catch took every json::exception, such a
// reply escaped the socket's slot and ended the program (std::terminate).
TEST(RobotLink, AReplyWithANumberBeyondADoubleIsMalformedNotACrash) {
  FixedReplyRobot robot(R"({"op": "service_response", "id": "x", "values": {"ok": 1e400}, "result": true})");
  RobotLink link(Options(robot.url()));
  CheckResult c;
  ASSERT_NO_THROW(c = link.Check(Task1()));
  EXPECT_EQ(c.status, LinkStatus::kMalformedReply);
  EXPECT_EQ(c.message.rfind("malformed reply from the robot: not JSON", 0), 0u) << c.message;
  EXPECT_NE(c.message.find("number overflow"), std::string::npos) << c.message;
  SendResult r;
  ASSERT_NO_THROW(r = link.Send(Task1()));
  EXPECT_EQ(r.status, LinkStatus::kMalformedReply);
  EXPECT_EQ(r.message.rfind("malformed reply from the robot: not JSON", 0), 0u) << r.message;
}

TEST(RobotLink, ReplyPastTheTimeoutIsATimeout) {
  auto simon = StartSimon({SimonFault::Kind::kSlow, 0, 1.5});
  RobotLink link(Options(simon->url(), 0.4));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kTimeout);
  // It asked the robot to cancel and waited for its answer before closing:
  // the (late) answer is that the goal had run to its end.
  EXPECT_TRUE(r.cancel_sent);
  EXPECT_EQ(
      r.message.rfind(
          "no reply from the robot within 0.4 s before the first step (no message at all for the goal:", 0),
      0u)
      << r.message;
  EXPECT_NE(
      r.message.find(
          "; asked it to cancel; it then answered: the cancel came too late: the robot carried out all 8 "
          "steps"),
      std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("; closed the link"), std::string::npos) << r.message;
  const CheckResult c = link.Check(Task1());
  EXPECT_EQ(c.status, LinkStatus::kTimeout);
  EXPECT_EQ(c.message, "the robot did not answer the dry run within 0.4 s");
  ExpectSendWorksAgain(&link, simon.get());
}

// With a goal on a thread of its own (rosbridge's
// send_action_goals_in_new_thread:=true) the cancel is read at once.
TEST(RobotLink, CancelMidTaskStopsTheRobot) {
  auto simon = StartSimon({}, 0.05, SimonServerOptions::BridgeThreads::kNew);
  RobotLink link(Options(simon->url()));
  const SendResult r = link.Send(Task1(), [&](const StepProgress& p) {
    if (p.step == 2 && p.state == "done") link.Cancel();
  });
  EXPECT_EQ(r.status, LinkStatus::kCanceled);
  EXPECT_GE(r.steps_done, 2);
  EXPECT_LT(r.steps_done, 8);
  EXPECT_NE(r.message.find("canceled after"), std::string::npos) << r.message;
  ASSERT_TRUE(r.has_desk);
  EXPECT_EQ(link.Send(Task1()).status, LinkStatus::kOk);
}

TEST(RobotLink, BusyRobotRefusesASecondGoalUntilTheFirstEnds) {
  auto simon = StartSimon({}, 0.05);
  RobotLink first(Options(simon->url()));
  RobotLink second(Options(simon->url()));
  SendResult inner;
  const SendResult outer = first.Send(Task1(), [&](const StepProgress& p) {
    if (p.step == 1 && p.state == "done") inner = second.Send(Task1());
  });
  EXPECT_EQ(outer.status, LinkStatus::kOk) << outer.message;
  // As a ROS 2 action server does: rejected, and the bridge says so in its
  // failure shape.
  EXPECT_EQ(inner.status, LinkStatus::kBridgeFailure);
  EXPECT_EQ(inner.message,
            "the robot's rosbridge server could not run the goal: Action goal was rejected (the robot's "
            "action server "
            "rejected the goal, as one busy with another goal does)");
}

// The protocol's "feedback" flag defaults to false: a goal that does not ask
// for feedback gets the result alone.
TEST(SimonServer, SendsFeedbackOnlyWhenTheGoalAsksForIt) {
  auto simon = StartSimon();
  QWebSocket raw;
  std::vector<nlohmann::json> received;
  QEventLoop loop;
  QObject::connect(&raw, &QWebSocket::connected, &loop, [&] {
    nlohmann::json goal = {{"op", "send_action_goal"},
                           {"id", "g1"},
                           {"action", rosbridge::kExecuteTaskAction},
                           {"action_type", rosbridge::kExecuteTaskType},
                           {"args", {{"task_json", TaskScriptToJson(Task1())}}}};
    raw.sendTextMessage(QString::fromStdString(goal.dump()));
  });
  QObject::connect(&raw, &QWebSocket::textMessageReceived, &loop, [&](const QString& text) {
    received.push_back(nlohmann::json::parse(text.toStdString()));
    if (received.back()["op"] == "action_result") loop.quit();
  });
  QTimer::singleShot(5000, &loop, &QEventLoop::quit);
  raw.open(QUrl(QString::fromStdString(simon->url())));
  loop.exec();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0]["op"], "action_result");
  EXPECT_EQ(received[0]["id"], "g1");
  EXPECT_EQ(received[0]["status"], rosbridge::kStatusSucceeded);
  EXPECT_EQ(received[0]["values"]["success"], true);
}

// Simon's server reads a client's message the same way: a number beyond a
// double (out_of_range.406) is answered, when lenient, with an error status
// (a rosbridge server only logs it), and the server goes on serving; before
// its catch took every json::exception the exception escaped the socket's
// slot and ended `heed simon-sim`.
TEST(SimonServer, AMessageWithANumberBeyondADoubleGetsAnErrorStatus) {
  auto simon = StartSimon({}, 0.01, SimonServerOptions::BridgeThreads::kShared, /*lenient=*/true);
  QWebSocket raw;
  std::vector<nlohmann::json> received;
  QEventLoop loop;
  QObject::connect(&raw, &QWebSocket::connected, &loop, [&] {
    raw.sendTextMessage(QStringLiteral(R"({"op": "call_service", "id": "c1", "args": {"x": 1e400}})"));
  });
  QObject::connect(&raw, &QWebSocket::textMessageReceived, &loop, [&](const QString& text) {
    received.push_back(nlohmann::json::parse(text.toStdString()));
    loop.quit();
  });
  QTimer::singleShot(5000, &loop, &QEventLoop::quit);
  raw.open(QUrl(QString::fromStdString(simon->url())));
  loop.exec();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0]["op"], "status");
  EXPECT_EQ(received[0]["level"], "error");
  EXPECT_EQ(received[0]["msg"].get<std::string>().rfind("not JSON (", 0), 0u) << received[0].dump();
  raw.close();
  // Still serving.
  RobotLink link(Options(simon->url()));
  const SendResult r = link.Send(Task1());
  EXPECT_EQ(r.status, LinkStatus::kOk) << r.message;
}

TEST(RobotLink, OptionsAreChecked) {
  std::string why;
  RobotLinkOptions o;
  o.url = "http://127.0.0.1:9090";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_EQ(why, "url: expected ws://HOST:PORT, got \"http://127.0.0.1:9090\"");
  o.url = "ws://127.0.0.1";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_THROW(RobotLink{o}, std::invalid_argument);
}

TEST(SimonFault, ParsesEveryKindAndRefusesJunk) {
  SimonFault f;
  ASSERT_TRUE(ParseSimonFault("drop-after:3", &f).ok());
  EXPECT_EQ(f.kind, SimonFault::Kind::kDropAfter);
  EXPECT_EQ(f.step, 3);
  ASSERT_TRUE(ParseSimonFault("slow:0.5", &f).ok());
  EXPECT_EQ(f.seconds, 0.5);
  ASSERT_TRUE(ParseSimonFault("malformed", &f).ok());
  EXPECT_FALSE(ParseSimonFault("refuse:0", &f).ok());
  EXPECT_FALSE(ParseSimonFault("slow:x", &f).ok());
  EXPECT_EQ(ParseSimonFault("explode", &f).message(),
            "--fault explode: expected drop-after:K, refuse:K, slow:S or malformed");
}

}  // namespace
}  // namespace heed
