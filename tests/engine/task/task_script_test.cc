#include "engine/task/task_script.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace heed {
namespace {

ApprovedTask Task2() {
  ApprovedTask t;
  t.name = "task2";
  t.registered = {4};
  for (const char* s : {"moveUp(3)", "moveLeft(3)", "moveDown(3)", "placeRightOf(1,4)"}) {
    TaskAction a;
    EXPECT_TRUE(ParseAction(s, &a).ok()) << s;
    t.steps.push_back(a);
  }
  return t;
}

void ExpectSame(const ApprovedTask& a, const ApprovedTask& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.registered, b.registered);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) EXPECT_EQ(a.steps[i], b.steps[i]) << i;
}

TEST(TaskScript, JsonHasTheAgreedShape) {
  const std::string json = TaskScriptToJson(Task2());
  EXPECT_NE(json.find("\"format\": \"heed-task/1\""), std::string::npos);
  EXPECT_NE(json.find("\"action\": \"placeRightOf\""), std::string::npos);
  const TaskScriptResult r = ParseTaskScriptJson(json, "mem");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ExpectSame(r.task, Task2());
}

TEST(TaskScript, TextIsOneActionPerLineAndRoundTrips) {
  const std::string text = TaskScriptToText(Task2());
  EXPECT_NE(text.find("\nmoveUp(3)\nmoveLeft(3)\n"), std::string::npos);
  const TaskScriptResult r = ParseTaskScriptText(text, "mem");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  ExpectSame(r.task, Task2());
}

TEST(TaskScript, FileRoundTripIsAtomic) {
  const std::string dir = ::testing::TempDir();
  for (const std::string ext : {".json", ".txt"}) {
    const std::string path = dir + "heed_task_script_test" + ext;
    ASSERT_TRUE(WriteTaskScriptFile(path, Task2()).ok());
    ASSERT_TRUE(WriteTaskScriptFile(path, Task2()).ok());  // replaces
    EXPECT_NE(access((path + ".tmp." + std::to_string(getpid())).c_str(), F_OK), 0);
    const TaskScriptResult r = ReadTaskScriptFile(path);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    ExpectSame(r.task, Task2());
    std::remove(path.c_str());
  }
}

std::string JsonError(const std::string& json) {
  const TaskScriptResult r = ParseTaskScriptJson(json, "task.json");
  EXPECT_FALSE(r.status.ok()) << json;
  return r.status.message();
}

TEST(TaskScript, JsonErrorsNameFilePathAndReason) {
  EXPECT_EQ(
      JsonError("{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[{\"action\":\"moveUp\",\"args\":[1]},"
                "{\"action\":\"placeRightOf\",\"args\":[1]}]}"),
      "task.json: steps[1].args: placeRightOf takes 2 block ids, got 1");
  EXPECT_NE(JsonError("{\"format\":\"heed-task/2\",\"name\":\"t\",\"steps\":[]}")
                .find("task.json: format: expected \"heed-task/1\""),
            std::string::npos);
  EXPECT_NE(
      JsonError("{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[{\"action\":\"jump\",\"args\":[1]}]}")
          .find("task.json: steps[0].action: unknown action \"jump\""),
      std::string::npos);
  EXPECT_NE(
      JsonError(
          "{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[{\"action\":\"moveUp\",\"args\":[\"a\"]}]}")
          .find("task.json: steps[0].args[0]: expected a block id"),
      std::string::npos);
  EXPECT_NE(JsonError("{\"format\":\"heed-task/1\",\"name\":\"t\",\"registered\":[-1],\"steps\":[]}")
                .find("task.json: registered[0]"),
            std::string::npos);
  EXPECT_NE(JsonError("{\"format\":\"heed-task/1\",\"name\":\"t\"}").find("task.json: steps:"),
            std::string::npos);
  EXPECT_NE(JsonError("{\"format\": ").find("task.json: not valid JSON"), std::string::npos);
}

// Found by tests/fuzz/task_script_fuzzer: a number beyond a double is
// nlohmann_json's out_of_range, which escaped both JSON readers.
TEST(TaskScript, ANumberBeyondADoubleIsRefusedNotThrown) {
  TaskScriptResult r;
  ASSERT_NO_THROW(
      r = ParseTaskScriptJson(
          "{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[{\"action\":\"moveUp\",\"args\":[1e400]}]}",
          "task.json"));
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("task.json: not valid JSON"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("number overflow"), std::string::npos) << r.status.message();
  TaskDesk desk;
  Status s;
  ASSERT_NO_THROW(s = ParseTaskDeskJson("{\"blocks\":[{\"id\":1,\"size\":1e400}]}", "desk.json", &desk));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("desk.json: not valid JSON"), std::string::npos) << s.message();
}

// Found writing tests/fuzz/task_script_fuzzer: a text script in Latin-1 read in,
// then saved as JSON, threw nlohmann_json's type_error.316 (invalid UTF-8).
TEST(TaskScript, TextThatIsNotUtf8IsRefusedWithItsLine) {
  const TaskScriptResult r = ParseTaskScriptText("# task: caf\xe9\nmoveUp(1)\n", "task.txt");
  ASSERT_FALSE(r.status.ok()) << "accepted; saving it as JSON would throw";
  EXPECT_EQ(r.status.message(), "task.txt: line 1: not UTF-8 text (save the script as UTF-8)");
  // Well-formed UTF-8 (2-, 3- and 4-byte forms) is read and saved as JSON.
  const TaskScriptResult ok =
      ParseTaskScriptText("# task: caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa7\xb1\nmoveUp(1)\n", "task.txt");
  ASSERT_TRUE(ok.status.ok()) << ok.status.message();
  EXPECT_EQ(ok.task.name, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\xa7\xb1");
  EXPECT_NO_THROW(TaskScriptToJson(ok.task));
  // Truncated, overlong and surrogate forms are refused too.
  for (const char* bad :
       {"# task: \xc3\n", "# task: \xc0\xaf\n", "# task: \xed\xa0\x80\n", "# task: \xf4\x90\x80\x80\n"}) {
    EXPECT_FALSE(ParseTaskScriptText(bad, "task.txt").status.ok()) << bad;
  }
}

TEST(TaskScript, TextErrorsNameTheLine) {
  const TaskScriptResult r = ParseTaskScriptText("# task: t\nmoveUp(1)\nplaceLeftOf(2,2)\n", "task.txt");
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.message(), "task.txt: line 3: placeLeftOf needs two different blocks, got 2 twice");
  const TaskScriptResult r2 = ParseTaskScriptText("moveUp 1\n", "task.txt");
  ASSERT_FALSE(r2.status.ok());
  EXPECT_NE(r2.status.message().find("task.txt: line 1:"), std::string::npos);
}

TEST(TaskScript, MissingFileSaysSo) {
  const TaskScriptResult r = ReadTaskScriptFile("/nonexistent/dir/task.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("/nonexistent/dir/task.json: cannot open"), std::string::npos);
  EXPECT_FALSE(WriteTaskScriptFile("/nonexistent/dir/task.json", Task2()).ok());
}

TEST(TaskAction, ParseAcceptsSpacesAndRejectsJunk) {
  TaskAction a;
  ASSERT_TRUE(ParseAction(" placeRightOf( 1 , 4 ) ", &a).ok());
  EXPECT_EQ(a.ToString(), "placeRightOf(1,4)");
  EXPECT_FALSE(ParseAction("moveUp(1) x", &a).ok());
  EXPECT_FALSE(ParseAction("moveUp()", &a).ok());
  EXPECT_FALSE(ParseAction("moveUp(1,2)", &a).ok());
  EXPECT_FALSE(ParseAction("moveUp(12345678901)", &a).ok());
}

}  // namespace
}  // namespace heed
