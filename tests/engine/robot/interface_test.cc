// heed_interfaces/ (the ROS 2 interface package a robot builds) read as ROS 2
// reads it, and checked against what Heed's client and simon-sim send: the
// same field names with the same types, so the three cannot drift (issue 24).
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <QCoreApplication>
#include <QElapsedTimer>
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
  static char name[] = "interface_test";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* app = new QCoreApplication(argc, argv);
  return app;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One section of a .msg/.srv/.action file: field name -> type.
using Fields = std::map<std::string, std::string>;

// The ROS 2 interface grammar as far as these files use it (rosidl's
// "Interface definition"): sections separated by a line "---"; in each, one
// field per line, "TYPE NAME" with an optional default value after it; "#"
// starts a comment; a constant is "TYPE NAME=VALUE" (upper-case name) and
// is no field. Fails the test on a line it cannot read.
std::vector<Fields> ParseInterface(const std::string& text, const std::string& file) {
  std::vector<Fields> sections(1);
  std::istringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream words(line);
    std::string type, name;
    if (!(words >> type)) continue;
    if (type == "---") {
      sections.emplace_back();
      continue;
    }
    if (!(words >> name)) {
      ADD_FAILURE() << file << ":" << n << ": a type without a field name: " << line;
      continue;
    }
    if (name.find('=') != std::string::npos) continue;  // a constant
    EXPECT_TRUE(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos &&
                !name.empty() && name[0] >= 'a' && name[0] <= 'z')
        << file << ":" << n << ": field names are lower snake_case: " << name;
    EXPECT_EQ(sections.back().count(name), 0u) << file << ":" << n << ": " << name << " twice";
    sections.back()[name] = type;
  }
  return sections;
}

std::string Dir() { return std::string(HEED_SOURCE_DIR) + "/heed_interfaces/"; }

// Whether a JSON value is what rosbridge makes of a ROS field of `type`.
bool Fits(const Json& v, const std::string& type) {
  if (type == "bool") return v.is_boolean();
  if (type == "int32")
    return v.is_number_integer() && v.get<long long>() >= -2147483648LL && v.get<long long>() <= 2147483647LL;
  if (type == "string") return v.is_string();
  return false;
}

void ExpectMatches(const Json& values, const Fields& fields, const std::string& what) {
  ASSERT_TRUE(values.is_object()) << what << ": " << values.dump();
  for (const auto& [name, type] : fields) {
    ASSERT_TRUE(values.contains(name)) << what << " lacks " << name << ": " << values.dump();
    EXPECT_TRUE(Fits(values[name], type))
        << what << "." << name << " is not a " << type << ": " << values.dump();
  }
  for (const auto& [name, v] : values.items()) {
    EXPECT_EQ(fields.count(name), 1u)
        << what << " has " << name << ", which heed_interfaces does not declare";
  }
}

ApprovedTask Task() {
  return testing::ApprovedTaskOf("t", {"moveUp(1)", "moveLeft(1)", "placeRightOf(1,4)"},
                                 {{4, -0.3}, {1, 0.15}});
}

TEST(HeedInterfaces, ThePackageIsThereAndDeclaresBothInterfaces) {
  const std::string package = Read(Dir() + "package.xml");
  EXPECT_NE(package.find("<name>heed_interfaces</name>"), std::string::npos);
  EXPECT_NE(package.find("<member_of_group>rosidl_interface_packages</member_of_group>"), std::string::npos);
  EXPECT_NE(package.find("rosidl_default_generators"), std::string::npos);
  const std::string cmake = Read(Dir() + "CMakeLists.txt");
  EXPECT_NE(cmake.find("project(heed_interfaces)"), std::string::npos);
  EXPECT_NE(cmake.find("rosidl_generate_interfaces("), std::string::npos);
  EXPECT_NE(cmake.find("\"action/ExecuteTask.action\""), std::string::npos);
  EXPECT_NE(cmake.find("\"srv/CheckTask.srv\""), std::string::npos);
  // The types Heed names on the wire are this package's.
  EXPECT_EQ(std::string(rosbridge::kExecuteTaskType), "heed_interfaces/action/ExecuteTask");
  EXPECT_EQ(std::string(rosbridge::kCheckTaskType), "heed_interfaces/srv/CheckTask");
}

TEST(HeedInterfaces, TheFieldsAreTheOnesHeedNames) {
  const auto action = ParseInterface(Read(Dir() + "action/ExecuteTask.action"), "ExecuteTask.action");
  ASSERT_EQ(action.size(), 3u);  // goal, result, feedback
  EXPECT_EQ(action[0], (Fields{{rosbridge::kFieldTaskJson, "string"}}));
  EXPECT_EQ(action[1], (Fields{{rosbridge::kFieldSuccess, "bool"},
                               {rosbridge::kFieldMessage, "string"},
                               {rosbridge::kFieldFailedStep, "int32"},
                               {rosbridge::kFieldDeskJson, "string"}}));
  EXPECT_EQ(action[2], (Fields{{rosbridge::kFieldStep, "int32"},
                               {rosbridge::kFieldTotal, "int32"},
                               {rosbridge::kFieldAction, "string"},
                               {rosbridge::kFieldState, "string"}}));
  const auto srv = ParseInterface(Read(Dir() + "srv/CheckTask.srv"), "CheckTask.srv");
  ASSERT_EQ(srv.size(), 2u);  // request, response
  EXPECT_EQ(srv[0], (Fields{{rosbridge::kFieldTaskJson, "string"}}));
  EXPECT_EQ(srv[1], (Fields{{rosbridge::kFieldOk, "bool"},
                            {rosbridge::kFieldStep, "int32"},
                            {rosbridge::kFieldReason, "string"}}));
}

// What simon-sim sends, through its reader (an in-process client).
TEST(HeedInterfaces, SimonSendsExactlyTheDeclaredFields) {
  App();
  const auto action = ParseInterface(Read(Dir() + "action/ExecuteTask.action"), "ExecuteTask.action");
  const auto srv = ParseInterface(Read(Dir() + "srv/CheckTask.srv"), "CheckTask.srv");
  ASSERT_EQ(action.size(), 3u);
  ASSERT_EQ(srv.size(), 2u);
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0;
  SimonServer simon(o);
  std::vector<Json> replies;
  const int client = simon.OpenLocalClient([&](const std::string& r) { replies.push_back(Json::parse(r)); });
  const std::string task_json = TaskScriptToJson(Task());
  simon.Receive(client, Json{{"op", "send_action_goal"},
                             {"id", "g"},
                             {"action", rosbridge::kExecuteTaskAction},
                             {"action_type", rosbridge::kExecuteTaskType},
                             {"args", {{"task_json", task_json}}},
                             {"feedback", true}}
                            .dump());
  simon.Receive(client, Json{{"op", "call_service"},
                             {"id", "c"},
                             {"service", rosbridge::kCheckTaskService},
                             {"type", rosbridge::kCheckTaskType},
                             {"args", {{"task_json", task_json}}}}
                            .dump());
  QElapsedTimer guard;
  guard.start();
  while (!simon.idle() && guard.elapsed() < 10000) QCoreApplication::processEvents();
  int feedback = 0, results = 0, responses = 0;
  for (const Json& m : replies) {
    if (m["op"] == "action_feedback") {
      ++feedback;
      ExpectMatches(m["values"], action[2], "feedback");
    } else if (m["op"] == "action_result") {
      ++results;
      ExpectMatches(m["values"], action[1], "result");
    } else if (m["op"] == "service_response") {
      ++responses;
      ExpectMatches(m["values"], srv[1], "CheckTask response");
    }
  }
  EXPECT_EQ(feedback, 6);
  EXPECT_EQ(results, 1);
  EXPECT_EQ(responses, 1);
}

// What Heed's client sends: a bridge that records the goal and the request
// and answers each with a bridge failure (so the link returns at once).
TEST(HeedInterfaces, TheClientSendsExactlyTheDeclaredFields) {
  App();
  const auto action = ParseInterface(Read(Dir() + "action/ExecuteTask.action"), "ExecuteTask.action");
  const auto srv = ParseInterface(Read(Dir() + "srv/CheckTask.srv"), "CheckTask.srv");
  ASSERT_EQ(action.size(), 3u);
  ASSERT_EQ(srv.size(), 2u);
  QWebSocketServer bridge("recording bridge", QWebSocketServer::NonSecureMode);
  ASSERT_TRUE(bridge.listen(QHostAddress::LocalHost, 0));
  std::vector<Json> received;
  QObject::connect(&bridge, &QWebSocketServer::newConnection, &bridge, [&] {
    while (QWebSocket* s = bridge.nextPendingConnection()) {
      QObject::connect(s, &QWebSocket::textMessageReceived, s, [&received, s](const QString& t) {
        Json m = Json::parse(t.toStdString());
        received.push_back(m);
        const bool goal = m["op"] == "send_action_goal";
        s->sendTextMessage(QString::fromStdString(Json{
            {"op", goal ? "action_result" : "service_response"},
            {"id", m["id"]},
            {"values", "recorded"},
            {"result", false}}.dump()));
      });
      QObject::connect(s, &QWebSocket::disconnected, s, &QObject::deleteLater);
    }
  });
  RobotLinkOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(bridge.serverPort());
  o.reply_timeout_s = 5;
  RobotLink link(o);
  EXPECT_EQ(link.Send(Task()).status, LinkStatus::kBridgeFailure);
  EXPECT_EQ(link.Check(Task()).status, LinkStatus::kBridgeFailure);
  ASSERT_EQ(received.size(), 2u);
  EXPECT_EQ(received[0]["action_type"], rosbridge::kExecuteTaskType);
  ExpectMatches(received[0]["args"], action[0], "goal");
  EXPECT_EQ(received[1]["type"], rosbridge::kCheckTaskType);
  ExpectMatches(received[1]["args"], srv[0], "CheckTask request");
}

}  // namespace
}  // namespace heed
