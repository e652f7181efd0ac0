#include "engine/eval/evaluator.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace heed {
namespace {

std::string Example(const char* name) { return std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name; }

// The evaluator's own logic (loading, scoring, grouping, failures, jobs),
// with a runner that answers from a table; the recognizer itself is tested
// end to end in tests/engine/pipeline.
TEST(Evaluator, ScoresGroupsAndReportsFailures) {
  const std::vector<std::string> task1 = {"moveUp(1)", "moveLeft(1)", "moveDown(1)", "placeRightOf(1,4)",
                                          "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};
  const ScenarioRunner runner = [&](const std::string& file) {
    if (file.find("task1") != std::string::npos) return RecognitionRun{task1, {}, 10};
    if (file.find("task2") != std::string::npos) return RecognitionRun{{"moveUp(3)"}, {4, 3}, 10};
    throw std::runtime_error("camera 1 gave no frames");
  };
  EvaluatorOptions options;
  options.jobs = 2;
  const EvalReport report = Evaluate({Example("task1-example.json"), Example("task2-example.json"),
                                      "/nonexistent.json", Example("task1-example.json")},
                                     runner, options);
  ASSERT_EQ(report.scenarios.size(), 4u);
  EXPECT_TRUE(report.scenarios[0].correct);
  EXPECT_FALSE(report.scenarios[1].correct);
  EXPECT_EQ(report.scenarios[1].errors.missing, 10);
  EXPECT_EQ(report.scenarios[1].registration_errors, 1);
  EXPECT_FALSE(report.scenarios[2].correct);
  EXPECT_NE(report.scenarios[2].failure.find("/nonexistent.json"), std::string::npos);
  const auto summary = report.Summary();
  EXPECT_EQ(summary.at("task1").correct, 2);
  EXPECT_EQ(summary.at("task1").total, 2);
  EXPECT_EQ(summary.at("task2").correct, 0);
  const auto j = report.ToJson();
  EXPECT_EQ(j["summary"]["task1"]["correct"], 2);
  EXPECT_EQ(j["scenarios"][1]["errors"]["missing"], 10);
  EXPECT_NE(report.FormatTable().find("task1: 2 of 2 correct"), std::string::npos) << report.FormatTable();
}

TEST(Evaluator, RunnerExceptionBecomesAFailedScenario) {
  const ScenarioRunner runner = [](const std::string&) -> RecognitionRun {
    throw std::runtime_error("EGL: no display");
  };
  const EvalReport report = Evaluate({Example("task2-example.json")}, runner, {});
  ASSERT_EQ(report.scenarios.size(), 1u);
  EXPECT_EQ(report.scenarios[0].failure, "EGL: no display");
  EXPECT_EQ(report.scenarios[0].name, "task2-example");
  EXPECT_EQ(report.Summary().at("task2").failed_runs, 1);
}

TEST(Evaluator, RefusesBadOptions) {
  EvaluatorOptions options;
  options.jobs = 0;
  EXPECT_THROW(Evaluate({}, {}, options), std::invalid_argument);
  options.jobs = 1;
  options.ablation = "hammer";
  EXPECT_THROW(Evaluate({}, {}, options), std::invalid_argument);
}

}  // namespace
}  // namespace heed
