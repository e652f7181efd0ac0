// End to end over loopback (issue 12): the first shared example recognised
// from its pixels, approved, exported as a task script, sent to Simon's
// stand-in; every place relation of the task must hold on Simon's final desk
// exactly when it held at the end of the demonstration. The task's desk is
// the one Heed perceived; the scenario's layouts (initial and final) come
// from the simulator and are used only to check.
#include <cmath>

#include <QCoreApplication>

#include <gtest/gtest.h>

#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/robot/robot_link.h"
#include "engine/robot/simon_server.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/scenario_bridge/task_desk_from_scenario.h"
#include "engine/task/task_export.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

QCoreApplication* App() {
  static int argc = 1;
  static char name[] = "end_to_end_test";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* app = new QCoreApplication(argc, argv);
  return app;
}

// placeLeftOf/RightOf(a, r) holds on a desk when a stands at the spot beside
// r (half of each block plus the gap along x, r's y) within the forward
// models' proximity band (2.5 cm).
bool PlaceHolds(const TaskDesk& desk, const TaskAction& place) {
  const DeskBlock* a = desk.FindBlock(place.args[0]);
  const DeskBlock* r = desk.FindBlock(place.args[1]);
  if (!a || !r) return false;
  const double offset = (a->size_m + r->size_m) / 2 + desk.gap_m;
  const double spot_x = r->x_m + (place.name == "placeRightOf" ? offset : -offset);
  return std::hypot(a->x_m - spot_x, a->y_m - r->y_m) < 0.025;
}

std::string Where(const TaskDesk& desk) {
  std::string s;
  for (const DeskBlock& b : desk.blocks) {
    s += " " + std::to_string(b.id) + "@(" + std::to_string(b.x_m) + "," + std::to_string(b.y_m) + ")";
  }
  return s;
}

ApprovedTask Task1FromPixels(const Scenario& scenario) {
  PipelineOptions options;
  options.keep_saliency = false;
  const SourceRecognition recognition = RecognizeScenario(scenario, options);
  EXPECT_TRUE(recognition.status.ok()) << recognition.status.message();
  const RecognitionSummary& summary = recognition.summary;
  // Through the same path as `heed recognize --json` + `heed export`.
  const RecognitionRead read = ParseRecognitionJson(RecognitionSummaryToJson(summary).dump(), "recognition");
  EXPECT_TRUE(read.status.ok()) << read.status.message();
  // The desk as `heed export --scenario` makes it: the scenario's table and
  // layout, the blocks where Heed saw them when the demonstration started.
  const TaskDesk desk = PerceivedTaskDesk(DeskDescriptionFromScenario(scenario), read.start_desk);
  // Against the truth, here only: within a centimetre of the scenario's
  // initial layout.
  const TaskDesk truth = TaskDeskFromScenario(scenario);
  for (const DeskBlock& b : truth.blocks) {
    const DeskBlock* seen = desk.FindBlock(b.id);
    EXPECT_TRUE(seen && seen->has_position) << "block " << b.id << " not seen";
    if (!seen || !seen->has_position) continue;
    EXPECT_NEAR(seen->x_m, b.x_m, 0.01) << "block " << b.id;
    EXPECT_NEAR(seen->y_m, b.y_m, 0.01) << "block " << b.id;
  }
  ApprovedTask task;
  Status s = ExportDraft(DraftApprovedAsRecognized(scenario.name, read), desk,
                         Approval{"end_to_end_test", ""}, &task);
  EXPECT_TRUE(s.ok()) << s.message();
  const TaskScriptResult file = ParseTaskScriptJson(TaskScriptToJson(task), "task.json");
  EXPECT_TRUE(file.status.ok()) << file.status.message();
  return file.task;
}

TEST(RobotEndToEnd, FirstExampleFromPixelsIsCarriedOutBySimon) {
  App();
  const Scenario scenario =
      testing::LoadScenarioOrThrow(std::string(HEED_EXAMPLES_DIR) + "/task1-example.json");
  const ApprovedTask task = Task1FromPixels(scenario);
  std::vector<TaskAction> places;
  for (const TaskAction& a : task.steps) {
    if (a.name == "placeLeftOf" || a.name == "placeRightOf") places.push_back(a);
  }
  ASSERT_FALSE(places.empty()) << "no place recognised in " << TaskScriptToText(task);

  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0.01;
  SimonServer simon(o);  // starts from the task script's own desk
  ASSERT_TRUE(simon.Listen().ok());
  RobotLinkOptions lo;
  lo.url = simon.url();
  RobotLink link(lo);
  ASSERT_EQ(link.Check(task).status, LinkStatus::kOk);
  int done = 0;
  const SendResult r = link.Send(task, [&](const StepProgress& p) { done += p.state == "done"; });
  ASSERT_EQ(r.status, LinkStatus::kOk) << r.message;
  EXPECT_EQ(done, static_cast<int>(task.steps.size()));
  ASSERT_TRUE(r.has_desk);

  const TaskDesk demonstrated = SimonDeskFromScenario(scenario, /*final_layout=*/true);
  int held_at_end = 0;
  for (const TaskAction& place : places) {
    const bool demo = PlaceHolds(demonstrated, place);
    held_at_end += demo;
    EXPECT_EQ(PlaceHolds(r.desk, place), demo)
        << place.ToString() << "\nSimon:" << Where(r.desk) << "\ndemonstration:" << Where(demonstrated);
  }
  EXPECT_GT(held_at_end, 0) << "no place relation held at the end of the demonstration";
}

TEST(RobotGeneralisation, PlacesLandAtTheNewPositionsOfAnotherLayout) {
  App();
  const ApprovedTask task = [] {
    ApprovedTask t;
    t.name = "task1";
    for (const std::string& s :
         testing::LoadScenarioOrThrow(std::string(HEED_EXAMPLES_DIR) + "/task1-example.json")
             .expected.actions) {
      TaskAction a;
      EXPECT_TRUE(ParseAction(s, &a).ok());
      t.steps.push_back(a);
    }
    return t;
  }();
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = 0.0;
  o.use_start_desk = true;
  o.start_desk = SimonDeskFromScenario(
      testing::LoadScenarioOrThrow(std::string(HEED_TEST_DATA_DIR) + "/robot/task1-shifted.json"), false);
  SimonServer shifted(o);
  ASSERT_TRUE(shifted.Listen().ok());
  RobotLinkOptions lo;
  lo.url = shifted.url();
  RobotLink link(lo);
  const SendResult r = link.Send(task);
  ASSERT_EQ(r.status, LinkStatus::kOk) << r.message;
  // placeRightOf(4,1) holds at the new place: 1 went right of 4 at -0.40,
  // then 4 right of 1.
  EXPECT_NEAR(r.desk.FindBlock(1)->x_m, -0.32, 1e-9);
  EXPECT_NEAR(r.desk.FindBlock(4)->x_m, -0.24, 1e-9);
  EXPECT_NEAR(r.desk.FindBlock(4)->y_m, 0.10, 1e-9);
  EXPECT_TRUE(PlaceHolds(r.desk, task.steps.back()));

  o.start_desk = SimonDeskFromScenario(
      testing::LoadScenarioOrThrow(std::string(HEED_TEST_DATA_DIR) + "/robot/task1-blocked.json"), false);
  SimonServer blocked(o);
  ASSERT_TRUE(blocked.Listen().ok());
  lo.url = blocked.url();
  RobotLink link2(lo);
  const CheckResult c = link2.Check(task);
  EXPECT_EQ(c.status, LinkStatus::kRefused);
  EXPECT_EQ(c.step, 3);
  EXPECT_EQ(c.message,
            "dry run: the robot cannot do step 3 (moveDown(1)): the spot under block 1 at (-0.220, 0.050) m "
            "is occupied by block 3");
}

}  // namespace
}  // namespace heed
