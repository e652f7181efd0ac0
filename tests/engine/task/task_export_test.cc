// heed-task/1 task scripts with desk, provenance and approval (issue 12):
// round trips, refusals that name file, JSON path and what was expected, and
// the export from a reviewed draft and from `heed recognize --json` output.
#include "engine/task/task_export.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/pipeline/recognition_json.h"
#include "engine/task/task_script.h"

namespace heed {
namespace {

RecognizedAction Rec(const std::string& name, std::vector<int> args, int begin, bool implied = false) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.begin_frame = begin;
  a.lead_frame = begin + 3;
  a.end_frame = begin + 10;
  a.peak_confidence = implied ? 0 : 80.5;
  a.conf_ratio = implied ? 0 : 1.75;
  a.implied = implied;
  return a;
}

TaskDesk Desk() {
  TaskDesk d;
  d.table_width_m = 1.2;
  d.table_depth_m = 0.8;
  d.gap_m = 0.02;
  d.markers = {{0, -0.5, -0.3, 0.05}, {1, 0.5, -0.3, 0.05}, {2, 0.5, 0.3, 0.05}, {3, -0.5, 0.3, 0.05}};
  for (int id : {1, 2, 3, 4}) {
    DeskBlock b;
    b.id = id;
    b.size_m = 0.06;
    b.tags = {{"top", id * 10}, {"front", id * 10 + 1}};
    b.has_position = true;
    b.x_m = -0.3 + 0.15 * id;
    b.y_m = 0.05;
    d.blocks.push_back(b);
  }
  return d;
}

// A reviewed draft with one step of every provenance and one rejected step.
TaskDraft ReviewedDraft() {
  TaskDraft d = TaskDraft::FromRecognition(
      "task1",
      {Rec("moveUp", {1}, 10), Rec("moveLeft", {1}, 30), Rec("moveDown", {1}, 60, true),
       Rec("placeLeftOf", {1, 4}, 80), Rec("moveUp", {2}, 100)},
      {RegistrationEvent{4, 5, 0.2}});
  const std::vector<TaskStep> steps = d.steps();
  EXPECT_TRUE(d.Confirm(steps[0].id).ok());
  EXPECT_TRUE(d.Confirm(steps[1].id).ok());
  EXPECT_TRUE(d.Confirm(steps[2].id).ok());
  TaskAction right{"placeRightOf", {1, 4}};
  EXPECT_TRUE(d.Relabel(steps[3].id, right).ok());
  EXPECT_TRUE(d.Reject(steps[4].id).ok());
  EXPECT_TRUE(d.Insert(5, TaskAction{"moveUp", {3}}).ok());
  return d;
}

ApprovedTask Exported() {
  ApprovedTask task;
  EXPECT_TRUE(
      ExportDraft(ReviewedDraft(), Desk(), Approval{"Ana Teacher", "2026-12-15T01:00:00Z"}, &task).ok());
  return task;
}

TEST(TaskExport, DraftStepsKeepProvenanceAndEvidence) {
  const ApprovedTask t = Exported();
  ASSERT_EQ(t.steps.size(), 5u);  // the rejected moveUp(2) is left out
  ASSERT_EQ(t.records.size(), 5u);
  EXPECT_EQ(t.records[0].origin, StepOrigin::kConfirmed);
  EXPECT_EQ(t.records[0].begin_frame, 10);
  EXPECT_EQ(t.records[0].lead_frame, 13);
  EXPECT_EQ(t.records[0].confidence, 80.5);
  EXPECT_EQ(t.records[2].origin, StepOrigin::kImplied);
  EXPECT_EQ(t.records[3].origin, StepOrigin::kCorrected);
  EXPECT_EQ(t.steps[3].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(t.records[3].recognized.ToString(), "placeLeftOf(1,4)");
  EXPECT_EQ(t.records[4].origin, StepOrigin::kInserted);
  EXPECT_EQ(t.records[4].begin_frame, -1);
  EXPECT_EQ(t.registered, std::vector<int>({4}));
  ASSERT_EQ(t.registrations.size(), 1u);
  EXPECT_EQ(t.registrations[0].frame, 5);
  EXPECT_EQ(t.approved_by, "Ana Teacher");
  EXPECT_EQ(t.desk, Desk());
}

TEST(TaskExport, RefusesPendingStepsMissingApproverAndUnknownBlocks) {
  ApprovedTask task;
  TaskDraft pending = TaskDraft::FromRecognition("t", {Rec("moveUp", {1}, 10)}, {});
  Status s = ExportDraft(pending, Desk(), Approval{"x", ""}, &task);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("step 1 (moveUp(1)"), std::string::npos) << s.message();
  EXPECT_FALSE(ExportDraft(ReviewedDraft(), Desk(), Approval{"", ""}, &task).ok());
  TaskDraft unknown =
      DraftApprovedAsRecognized("t", RecognitionRead{Status::Ok(), {Rec("moveUp", {9}, 1)}, {}});
  s = ExportDraft(unknown, Desk(), Approval{"x", ""}, &task);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("block 9 is not on the desk"), std::string::npos) << s.message();
}

TEST(TaskExport, ApprovalTimeDefaultsToNowInUtc) {
  ApprovedTask task;
  ASSERT_TRUE(ExportDraft(ReviewedDraft(), Desk(), Approval{"x", ""}, &task).ok());
  ASSERT_EQ(task.approved_at.size(), 20u) << task.approved_at;
  EXPECT_EQ(task.approved_at[10], 'T');
  EXPECT_EQ(task.approved_at.back(), 'Z');
}

TEST(TaskScriptV1, JsonRoundTripKeepsEverything) {
  const ApprovedTask t = Exported();
  const std::string json = TaskScriptToJson(t);
  const TaskScriptResult r = ParseTaskScriptJson(json, "task.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.task.name, t.name);
  EXPECT_EQ(r.task.registered, t.registered);
  EXPECT_EQ(r.task.steps, t.steps);
  EXPECT_EQ(r.task.records, t.records);
  EXPECT_EQ(r.task.registrations, t.registrations);
  EXPECT_EQ(r.task.desk, t.desk);
  EXPECT_EQ(r.task.approved_by, t.approved_by);
  EXPECT_EQ(r.task.approved_at, t.approved_at);
  EXPECT_EQ(TaskScriptToJson(r.task), json);
}

TEST(TaskScriptV1, TextIsThePapersNotationWithRegistrationAndApproval) {
  const ApprovedTask t = Exported();
  const std::string text = TaskScriptToText(t);
  EXPECT_EQ(text,
            "# task: task1\n# registered: 4\n# approved: Ana Teacher 2026-12-15T01:00:00Z\n"
            "moveUp(1)\nmoveLeft(1)\nmoveDown(1)\nplaceRightOf(1,4)\nmoveUp(3)\n");
  const TaskScriptResult r = ParseTaskScriptText(text, "task.txt");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.task.steps, t.steps);
  EXPECT_EQ(r.task.registered, t.registered);
  EXPECT_EQ(r.task.approved_by, "Ana Teacher");
  EXPECT_EQ(r.task.approved_at, "2026-12-15T01:00:00Z");
}

TEST(TaskScriptV1, ScriptsWithoutDeskOrProvenanceStillRead) {
  const TaskScriptResult r = ParseTaskScriptJson(
      "{\"format\":\"heed-task/1\",\"name\":\"t\",\"steps\":[{\"action\":\"moveUp\",\"args\":[7]}]}",
      "old.json");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_TRUE(r.task.desk.empty());
  ASSERT_EQ(r.task.records.size(), 1u);
  EXPECT_EQ(r.task.records[0].origin, StepOrigin::kConfirmed);
}

std::string Refusal(const std::string& json) {
  const TaskScriptResult r = ParseTaskScriptJson(json, "task.json");
  EXPECT_FALSE(r.status.ok()) << json;
  return r.status.message();
}

TEST(TaskScriptV1, RefusalsNameFileJsonPathAndExpectation) {
  const std::string head = "{\"format\":\"heed-task/1\",\"name\":\"t\",";
  const std::string desk = "\"desk\":{\"blocks\":[{\"id\":1,\"size\":0.06,\"position\":[0,0]}]},";
  EXPECT_EQ(
      Refusal(head + "\"desk\":{\"blocks\":[{\"id\":1,\"size\":0.06},{\"id\":2,\"size\":-1}]},\"steps\":[]}"),
      "task.json: desk.blocks[1].size: expected a positive number, got -1");
  EXPECT_EQ(
      Refusal(head +
              "\"desk\":{\"blocks\":[{\"id\":1,\"size\":0.06},{\"id\":1,\"size\":0.06}]},\"steps\":[]}"),
      "task.json: desk.blocks[1].id: block 1 is named twice");
  EXPECT_EQ(Refusal(head +
                    "\"desk\":{\"blocks\":[{\"id\":1,\"size\":0.06,\"tags\":{\"bottom\":3}}]},\"steps\":[]}"),
            "task.json: desk.blocks[0].tags.bottom: expected a face: top, front, right, back or left");
  EXPECT_EQ(Refusal(head + "\"desk\":{\"blocks\":[{\"id\":1,\"size\":0.06,\"position\":[0]}]},\"steps\":[]}"),
            "task.json: desk.blocks[0].position: expected [x, y] in metres, got [0]");
  EXPECT_EQ(Refusal(head + "\"desk\":{\"table\":{\"size\":[1.2]},\"blocks\":[]},\"steps\":[]}"),
            "task.json: desk.table.size: expected [width, depth] in metres, both positive, got [1.2]");
  EXPECT_EQ(Refusal(head + "\"desk\":{},\"steps\":[]}"),
            "task.json: desk.blocks: missing; expected an array of blocks");
  EXPECT_EQ(Refusal(head + desk + "\"steps\":[{\"action\":\"moveUp\",\"args\":[2]}]}"),
            "task.json: steps[0].args[0]: block 2 is not on the task's desk");
  EXPECT_EQ(
      Refusal(head + desk + "\"steps\":[{\"action\":\"moveUp\",\"args\":[1],\"provenance\":\"guessed\"}]}"),
      "task.json: steps[0].provenance: expected \"confirmed\", \"corrected\", \"inserted\" or \"implied\", "
      "got "
      "\"guessed\"");
  EXPECT_EQ(Refusal(head + "\"steps\":[{\"action\":\"moveUp\",\"args\":[1],\"frames\":{\"begin\":\"x\"}}]}"),
            "task.json: steps[0].frames.begin: expected an integer >= -1, got \"x\"");
  EXPECT_EQ(Refusal(head + "\"approved\":{\"by\":3},\"steps\":[]}"),
            "task.json: approved.by: expected a string, got number");
  EXPECT_EQ(Refusal(head + "\"registrations\":[{\"frame\":3}],\"steps\":[]}"),
            "task.json: registrations[0].block: missing; expected a block id");
}

TEST(TaskExport, RecognitionJsonReadsBackWhatRecognizeWrote) {
  RecognitionSummary summary = SummarizeRecognition(
      {Rec("moveUp", {1}, 10), Rec("moveDown", {1}, 40, true), Rec("placeRightOf", {1, 4}, 50)},
      {RegistrationEvent{4, 7, 0.25}}, 90);
  const RecognitionRead read = ParseRecognitionJson(RecognitionSummaryToJson(summary).dump(), "rec.json");
  ASSERT_TRUE(read.status.ok()) << read.status.message();
  ASSERT_EQ(read.actions.size(), 3u);
  EXPECT_EQ(read.actions[2].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(read.actions[2].lead_frame, 53);
  EXPECT_EQ(read.actions[0].peak_confidence, 80.5);
  EXPECT_TRUE(read.actions[1].implied);
  ASSERT_EQ(read.registrations.size(), 1u);
  EXPECT_EQ(read.registrations[0].frame, 7);

  ApprovedTask task;
  ASSERT_TRUE(ExportDraft(DraftApprovedAsRecognized("t", read), Desk(), Approval{"x", ""}, &task).ok());
  EXPECT_EQ(task.records[0].origin, StepOrigin::kConfirmed);
  EXPECT_EQ(task.records[1].origin, StepOrigin::kImplied);
  EXPECT_EQ(task.registered, std::vector<int>({4}));
}

TEST(TaskExport, RecognitionJsonRefusalsNamePath) {
  auto refusal = [](const std::string& json) {
    const RecognitionRead r = ParseRecognitionJson(json, "rec.json");
    EXPECT_FALSE(r.status.ok()) << json;
    return r.status.message();
  };
  EXPECT_EQ(
      refusal("{\"script\":[]}"),
      "rec.json: actions: expected an array of recognised actions (the output of `heed recognize --json`)");
  EXPECT_EQ(refusal("{\"actions\":[{\"name\":\"moveUp\",\"args\":[1]},{\"name\":\"hop\",\"args\":[1]}]}")
                .rfind("rec.json: actions[1]: unknown action \"hop\"", 0),
            0u);
  EXPECT_EQ(refusal("{\"actions\":[{\"name\":\"moveUp\",\"args\":[1],\"begin\":1.5}]}"),
            "rec.json: actions[0].begin: expected a frame number, got 1.5");
  EXPECT_EQ(refusal("{\"actions\":[],\"registrations\":[{\"frame\":1}]}"),
            "rec.json: registrations[0].block: expected a block id (integer >= 0)");
  EXPECT_NE(refusal("[1,").find("rec.json: not valid JSON"), std::string::npos);
}

// A number beyond a double is nlohmann's out_of_range.406, not a
// parse_error: before the catch took every json::exception it escaped
// ParseRecognitionJson and ended `heed export`.
TEST(TaskExport, ANumberBeyondADoubleIsRefusedNotThrown) {
  RecognitionRead r;
  ASSERT_NO_THROW(r = ParseRecognitionJson("{\"actions\":[], \"frames\": 1e400}", "rec.json"));
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("rec.json: not valid JSON"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("number overflow"), std::string::npos) << r.status.message();
}

TEST(TaskExport, ARegisteredBlockThatIsNotOnTheDeskIsRefused) {
  // Before: `registered: [99]` was exported though the desk has no block 99.
  const RecognitionRead read = ParseRecognitionJson(
      "{\"actions\":[{\"name\":\"moveUp\",\"args\":[1]}],\"registered\":[99]}", "rec.json");
  ASSERT_TRUE(read.status.ok()) << read.status.message();
  ApprovedTask task;
  const Status s = ExportDraft(DraftApprovedAsRecognized("t", read), Desk(), Approval{"x", ""}, &task);
  ASSERT_FALSE(s.ok()) << "registered block 99 exported";
  EXPECT_NE(s.message().find("block 99 is not on the desk"), std::string::npos) << s.message();
  // A task script naming one is refused when read, too.
  ApprovedTask good;
  ASSERT_TRUE(ExportDraft(ReviewedDraft(), Desk(), Approval{"x", ""}, &good).ok());
  nlohmann::json j = nlohmann::json::parse(TaskScriptToJson(good));
  j["registered"] = {99};
  const TaskScriptResult r = ParseTaskScriptJson(j.dump(), "task.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("task.json: registered[0]: block 99 is not on the task's desk"),
            std::string::npos)
      << r.status.message();
}

TEST(TaskExport, ExportingManyActionsTakesTimeLinearInTheirNumber) {
  // Approving each step once copied the whole draft and then looked its id
  // up by a scan: 100,000 actions took 85 s. Each confirm now finds its step
  // by the draft's id index; a quadratic path again runs this test past the
  // suite's timeout (no timing assertion here).
  std::vector<RecognizedAction> actions;
  for (int i = 0; i < 100000; ++i) actions.push_back(Rec(i % 2 ? "moveDown" : "moveUp", {1}, 10 * i));
  const RecognitionRead read{Status::Ok(), actions, {}};
  const TaskDraft draft = DraftApprovedAsRecognized("many", read);
  ApprovedTask task;
  ASSERT_TRUE(ExportDraft(draft, Desk(), Approval{"x", ""}, &task).ok());
  EXPECT_EQ(task.steps.size(), 100000u);
}

TEST(TaskExport, NestingDeeperThanAnyRecognitionIsRefusedBeforeParsing) {
  const RecognitionRead r = ParseRecognitionJson(
      "{\"actions\": " + std::string(100000, '[') + std::string(100000, ']') + "}", "rec.json");
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("rec.json: not a recognition: nested deeper than 64 levels"),
            std::string::npos)
      << r.status.message();
}

// The exported desk is the one Heed perceived: the description's table,
// markers and tags with each block where perception first saw it; a block
// it never saw has no position, whatever the description said.
TEST(TaskExport, PerceivedDeskPlacesTheBlocksWhereTheyWereSeen) {
  PerceivedDesk seen;
  seen.blocks = {{1, Eigen::Vector3d(0.11, -0.02, 0.03), 4}, {3, Eigen::Vector3d(-0.2, 0.07, 0.03), 9}};
  const TaskDesk desk = PerceivedTaskDesk(Desk(), seen);
  EXPECT_EQ(desk.markers, Desk().markers);
  EXPECT_EQ(desk.table_width_m, 1.2);
  EXPECT_EQ(desk.gap_m, 0.02);
  ASSERT_EQ(desk.blocks.size(), 4u);
  EXPECT_TRUE(desk.FindBlock(1)->has_position);
  EXPECT_EQ(desk.FindBlock(1)->x_m, 0.11);
  EXPECT_EQ(desk.FindBlock(1)->y_m, -0.02);
  EXPECT_EQ(desk.FindBlock(3)->x_m, -0.2);
  EXPECT_EQ(desk.FindBlock(1)->tags, Desk().FindBlock(1)->tags);
  EXPECT_FALSE(desk.FindBlock(2)->has_position);
  EXPECT_FALSE(desk.FindBlock(4)->has_position);
  EXPECT_FALSE(desk.HasPositions());
}

TEST(TaskExport, RecognitionJsonCarriesThePerceivedDesks) {
  RecognitionSummary summary = SummarizeRecognition({Rec("moveUp", {1}, 10)}, {}, 90);
  summary.start_desk.blocks = {{1, Eigen::Vector3d(0.1, 0.2, 0.03), 0},
                               {4, Eigen::Vector3d(-0.1, 0.2, 0.03), 2}};
  summary.end_desk.blocks = {{1, Eigen::Vector3d(0.1, 0.25, 0.03), 89},
                             {4, Eigen::Vector3d(-0.1, 0.2, 0.03), 89}};
  const RecognitionRead read = ParseRecognitionJson(RecognitionSummaryToJson(summary).dump(), "rec.json");
  ASSERT_TRUE(read.status.ok()) << read.status.message();
  EXPECT_EQ(read.start_desk, summary.start_desk);
  EXPECT_EQ(read.end_desk, summary.end_desk);
  // Written before the desks were: read, without them.
  const RecognitionRead old = ParseRecognitionJson("{\"actions\":[]}", "old.json");
  ASSERT_TRUE(old.status.ok()) << old.status.message();
  EXPECT_TRUE(old.start_desk.empty());
}

TEST(TaskExport, PerceivedDeskRefusalsNamePath) {
  auto refusal = [](const std::string& desks) {
    const RecognitionRead r = ParseRecognitionJson("{\"actions\":[],\"desks\":" + desks + "}", "rec.json");
    EXPECT_FALSE(r.status.ok()) << desks;
    return r.status.message();
  };
  EXPECT_EQ(refusal("[]"), "rec.json: desks: expected {\"start\": [...], \"end\": [...]}");
  EXPECT_EQ(refusal("{\"start\":{}}"),
            "rec.json: desks.start: expected an array of {block, frame, position}");
  EXPECT_EQ(refusal("{\"end\":[{\"block\":1,\"frame\":3,\"position\":[0,1]}]}"),
            "rec.json: desks.end[0].position: expected [x, y, z] in metres");
  EXPECT_EQ(refusal("{\"start\":[{\"block\":-1,\"frame\":3,\"position\":[0,1,2]}]}"),
            "rec.json: desks.start[0].block: expected a block id (integer >= 0)");
  EXPECT_EQ(refusal("{\"start\":[{\"block\":1,\"frame\":3,\"position\":[0,\"a\",2]}]}"),
            "rec.json: desks.start[0].position[1]: expected a finite number of metres, got \"a\"");
  EXPECT_EQ(refusal("{\"start\":[{\"block\":1,\"frame\":3,\"position\":[0,1,2]},"
                    "{\"block\":1,\"frame\":4,\"position\":[0,1,2]}]}"),
            "rec.json: desks.start[1].block: block 1 is named twice");
}

}  // namespace
}  // namespace heed
