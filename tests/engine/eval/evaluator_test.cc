#include "engine/eval/evaluator.h"

#include <algorithm>
#include <stdexcept>

#include <gtest/gtest.h>

namespace heed {
namespace {

std::string Example(const char* name) { return std::string(HEED_RESOURCE_DIR) + "/scenarios/" + name; }

// The evaluator's own logic (loading, scoring, grouping, failures, jobs),
// with a runner that answers from a table; the recognizer itself is tested
// end to end in tests/engine/pipeline.
TEST(Evaluator, ScoresGroupsAndReportsFailures) {
  const std::vector<std::string> task1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                          "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};
  const ScenarioRunner runner = [&](const std::string& file) {
    if (file.find("task1") != std::string::npos) return RecognitionRun{Status::Ok(), task1, {}, 10, {}};
    if (file.find("task2") != std::string::npos)
      return RecognitionRun{Status::Ok(), {"moveUp(3)"}, {4, 3}, 10, {}};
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

// With costs the costliest scenario starts first (one job: exactly in
// descending cost), and the report keeps the files' order.
TEST(Evaluator, StartsTheCostliestFirstAndReportsInTheGivenOrder) {
  const std::vector<std::string> files = {Example("task1-example.json"), Example("task2-example.json"),
                                          std::string(HEED_RESOURCE_DIR) + "/devset/task1-fast-r1.json"};
  std::vector<std::string> started;
  const ScenarioRunner runner = [&](const std::string& file) {
    started.push_back(file);
    return RecognitionRun{Status::Ok(), {}, {}, 10, {}};
  };
  EvaluatorOptions options;
  options.cost = {1, 3, 2};
  const EvalReport report = Evaluate(files, runner, options);
  ASSERT_EQ(started.size(), 3u);
  EXPECT_EQ(started[0], files[1]);
  EXPECT_EQ(started[1], files[2]);
  EXPECT_EQ(started[2], files[0]);
  ASSERT_EQ(report.scenarios.size(), 3u);
  for (size_t i = 0; i < files.size(); ++i) EXPECT_EQ(report.scenarios[i].file, files[i]);
  options.cost = {1, 2};
  EXPECT_THROW(Evaluate(files, runner, options), std::invalid_argument);
}

// Issue 14: the questions a run asked are kept per scenario, and each task
// counts the demonstrations asked about among the wrong and the right ones.
TEST(Evaluator, CountsQuestionsOnWrongAndRightDemonstrations) {
  const std::vector<std::string> task1 = {"moveUp(1)", "moveLeft(1)",  "moveDown(1)", "placeRightOf(1,4)",
                                          "moveUp(4)", "moveRight(4)", "moveDown(4)", "placeRightOf(4,1)"};
  int call = 0;
  const ScenarioRunner runner = [&](const std::string&) {
    // Run 1 right and asked twice, run 2 wrong and asked, run 3 wrong, not asked.
    const int n = ++call;
    if (n == 1) return RecognitionRun{Status::Ok(), task1, {}, 10, {"place question a", "action question b"}};
    if (n == 2) return RecognitionRun{Status::Ok(), {"moveUp(1)"}, {}, 10, {"bump question"}};
    return RecognitionRun{Status::Ok(), {"moveUp(4)"}, {}, 10, {}};
  };
  const std::string file = Example("task1-example.json");
  const EvalReport report = Evaluate({file, file, file}, runner, {});
  const TaskSummary t = report.Summary().at("task1");
  EXPECT_EQ(t.correct, 1);
  EXPECT_EQ(t.questions, 3);
  EXPECT_EQ(t.asked_right, 1);
  EXPECT_EQ(t.asked_wrong, 1);
  const std::string table = report.FormatTable();
  EXPECT_NE(table.find("asked on 1 of 2 wrong, 1 of 1 right"), std::string::npos) << table;
  EXPECT_NE(table.find("bump question"), std::string::npos) << table;
  // Per demonstration: right or wrong, how many questions, their kinds.
  EXPECT_NE(table.find("per demonstration"), std::string::npos) << table;
  EXPECT_NE(table.find("right   2 action, place"), std::string::npos) << table;
  EXPECT_NE(table.find("WRONG   1 bump"), std::string::npos) << table;
  const nlohmann::json j = report.ToJson();
  EXPECT_EQ(j["scenarios"][0]["question_kinds"], (std::vector<std::string>{"action", "place"}));
  EXPECT_EQ(j["scenarios"][2]["asked"], false);
  EvalReport back;
  ASSERT_TRUE(EvalReportFromJson(report.ToJson(), "report", &back).ok());
  EXPECT_EQ(back.scenarios[0].questions, report.scenarios[0].questions);
  EXPECT_EQ(back.Summary().at("task1").asked_wrong, 1);
}

// What a runner measured of perception is in the report, and read back.
TEST(Evaluator, ARunsPerceptionErrorIsReportedAndReadBack) {
  const nlohmann::json perception = {{"untouched", {{"median_mm", 0.4}}}};
  const ScenarioRunner runner = [&](const std::string&) {
    RecognitionRun run{Status::Ok(), {"moveUp(1)"}, {}, 10, {}};
    run.perception = perception;
    return run;
  };
  const EvalReport report = Evaluate({Example("task1-example.json")}, runner, {});
  EXPECT_EQ(report.ToJson()["scenarios"][0]["perception"], perception);
  EvalReport back;
  ASSERT_TRUE(EvalReportFromJson(report.ToJson(), "report", &back).ok());
  EXPECT_EQ(back.scenarios[0].perception, perception);
}

TEST(Evaluator, AcceptsKnownAblationsAlsoCombined) {
  EvaluatorOptions options;
  std::string error;
  for (const char* name : {"trv", "impulse", "trv,impulse", "gate,trv-persist", "trv-knock"}) {
    options.ablation = name;
    EXPECT_TRUE(options.Check(&error)) << name << ": " << error;
  }
  for (const char* name : {"trv,", "frobnicate", "trv,frobnicate"}) {
    options.ablation = name;
    EXPECT_FALSE(options.Check(&error)) << name;
  }
}

TEST(Evaluator, ARunThatFailedIsAFailedScenarioWithItsMessage) {
  const ScenarioRunner runner = [](const std::string&) {
    RecognitionRun failed;
    failed.status = Status::Error("simulator for task2-example.json: EGL: no display");
    failed.script = {"moveUp(3)"};  // what it saw before failing is not scored
    return failed;
  };
  const EvalReport report = Evaluate({Example("task2-example.json")}, runner, {});
  ASSERT_EQ(report.scenarios.size(), 1u);
  EXPECT_FALSE(report.scenarios[0].correct);
  EXPECT_EQ(report.scenarios[0].failure, "simulator for task2-example.json: EGL: no display");
  EXPECT_EQ(report.Summary().at("task2").failed_runs, 1);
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

// Issue 13: an exception outside the runner escaped a worker thread and
// ended the process; it now reaches the caller.
TEST(Evaluator, AnExceptionOutsideTheRunnerReachesTheCaller) {
  const ScenarioRunner runner = [](const std::string&) { return RecognitionRun{}; };
  EvaluatorOptions options;
  options.jobs = 2;
  const auto progress = [](const ScenarioOutcome&, int, int) {
    throw std::runtime_error("terminal went away");
  };
  EXPECT_THROW(
      Evaluate({Example("task1-example.json"), Example("task2-example.json")}, runner, options, progress),
      std::runtime_error);
}

TEST(Evaluator, RefusesBadOptions) {
  EvaluatorOptions options;
  options.jobs = 0;
  EXPECT_THROW(Evaluate({}, {}, options), std::invalid_argument);
  options.jobs = 1;
  options.ablation = "hammer";
  EXPECT_THROW(Evaluate({}, {}, options), std::invalid_argument);
}

TEST(Evaluator, ShardsCoverEveryFileOnce) {
  const std::vector<std::string> files = {"a", "b", "c", "d", "e"};
  std::vector<std::string> all;
  for (int k = 0; k < 3; ++k) {
    for (const auto& f : SelectShard(files, k, 3)) all.push_back(f);
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, files);
  EXPECT_EQ(SelectShard(files, 1, 3), (std::vector<std::string>{"b", "e"}));
  int k = 0, n = 0;
  std::string error;
  ASSERT_TRUE(ParseShard("2/4", &k, &n, &error)) << error;
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 4);
  for (const char* bad : {"4/4", "-1/4", "1", "1/0", "a/b", "1/4x", ""}) {
    EXPECT_FALSE(ParseShard(bad, &k, &n, &error)) << bad;
    EXPECT_NE(error.find("shard"), std::string::npos) << error;
  }
}

TEST(Evaluator, MergedShardReportsGiveTheWholeTable) {
  const ScenarioRunner runner = [&](const std::string& file) {
    if (file.find("task1") != std::string::npos)
      return RecognitionRun{Status::Ok(), {"moveUp(1)"}, {}, 10, {}};
    return RecognitionRun{Status::Ok(), {"moveUp(3)"}, {4}, 10, {}};
  };
  const std::vector<std::string> files = {Example("task1-example.json"), Example("task2-example.json")};
  const EvalReport whole = Evaluate(files, runner, {});
  std::vector<EvalReport> parts;
  for (int k = 0; k < 2; ++k) {
    // Through JSON, as the shards' --json files are merged.
    EvalReport part;
    const Status st =
        EvalReportFromJson(Evaluate(SelectShard(files, k, 2), runner, {}).ToJson(), "shard", &part);
    ASSERT_TRUE(st.ok()) << st.message();
    parts.push_back(part);
  }
  EvalReport merged;
  ASSERT_TRUE(MergeReports(parts, &merged).ok());
  EXPECT_EQ(merged.FormatTable(), whole.FormatTable());
  EXPECT_EQ(merged.ToJson()["summary"], whole.ToJson()["summary"]);
  EXPECT_EQ(merged.Summary().at("task1").missing, whole.Summary().at("task1").missing);
  EXPECT_GT(merged.Summary().at("task1").missing, 0);

  const Status twice = MergeReports({parts[0], parts[0]}, &merged);
  EXPECT_FALSE(twice.ok());
  EXPECT_NE(twice.message().find("more than one report"), std::string::npos) << twice.message();
  EvalReport ablated = parts[1];
  ablated.ablation = "trv";
  EXPECT_FALSE(MergeReports({parts[0], ablated}, &merged).ok());
  EvalReport junk;
  const Status bad = EvalReportFromJson(nlohmann::json{{"scenarios", {{{"name", "x"}}}}}, "r.json", &junk);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("r.json: scenarios[0]"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace heed
