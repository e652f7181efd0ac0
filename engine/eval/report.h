#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/eval/score.h"

namespace heed {

// One demonstration, run from pixels and scored against its `expected`.
struct ScenarioOutcome {
  std::string name;
  std::string file;
  std::vector<std::string> expected;
  std::vector<std::string> recognized;
  std::vector<int> expected_registered;
  std::vector<int> registered;
  ScriptErrors errors;
  int registration_errors = 0;
  // Correct when the script equals expected.actions exactly and the
  // registered set equals expected.registered.
  bool correct = false;
  // Empty when the run finished; otherwise why it did not (the scenario
  // then counts as incorrect, with every expected action missing).
  std::string failure;
  double wall_s = 0;
  int frames = 0;
  // What the recogniser asked the teacher about (one line per question).
  std::vector<std::string> questions;
  // RecognitionRun::actions (null when not given).
  nlohmann::json actions;
  // RecognitionRun::perception (null when not measured).
  nlohmann::json perception;
};

// Scores a finished run; fills errors, registration_errors and correct.
void ScoreOutcome(ScenarioOutcome* outcome);

// Per task (the scenario name's part before the first '-'), the paper's
// Table I counts.
struct TaskSummary {
  int correct = 0;
  int total = 0;
  int additional = 0;
  int confusing = 0;
  int missing = 0;
  int registration_errors = 0;
  int failed_runs = 0;
  // Questions asked, and the demonstrations asked about (at least one
  // question) among the wrong ones and among the correct ones: the rates
  // asked-on-wrong = asked_wrong / (total - correct) and asked-on-right =
  // asked_right / correct.
  int questions = 0;
  int asked_wrong = 0;
  int asked_right = 0;
};

struct EvalReport {
  std::string ablation;  // "", "trv" or "registration"
  std::vector<ScenarioOutcome> scenarios;
  std::map<std::string, TaskSummary> Summary() const;
  nlohmann::json ToJson() const;
  // A table like the paper's Table I, one block per task.
  std::string FormatTable() const;
};

std::string TaskOfScenario(const std::string& name);
// The kinds of the questions a demonstration was asked ("perception",
// "sequence", ...), sorted, each once: the first word of each described
// question (DescribeQuestion).
std::vector<std::string> QuestionKinds(const ScenarioOutcome& outcome);

// Reads a report written by EvalReport::ToJson (`heed eval --json`); the
// scores are recomputed from each scenario's expected and recognized
// scripts. `source` names the report in errors.
Status EvalReportFromJson(const nlohmann::json& j, const std::string& source, EvalReport* report);

// One report of the shards' reports (`heed eval --shard K/N`, then
// `--merge`): their scenarios together, in order of the reports. Refused
// when the ablations differ or a scenario appears twice (shards that
// overlap would count it twice in Table I).
Status MergeReports(const std::vector<EvalReport>& parts, EvalReport* merged);

}  // namespace heed
