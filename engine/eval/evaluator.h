#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/eval/report.h"

namespace heed {

// What one run of the recognizer on a scenario file produced.
struct RecognitionRun {
  // Not ok when the run failed (the renderer, a trace that cannot be
  // written): the scenario is reported as failed with this message.
  Status status;
  std::vector<std::string> script;
  std::vector<int> registered;
  int frames = 0;
  // The recogniser's questions (RecognitionSummary::questions), as
  // DescribeQuestion prints them.
  std::vector<std::string> questions;
  // Each action with its frames and confidences (RecognizedActionToJson),
  // for looking into a wrong demonstration; null when the runner gives none.
  nlohmann::json actions = nullptr;
  // Perception against the simulator's truth (PerceptionErrorToJson);
  // null when the runner does not measure it.
  nlohmann::json perception = nullptr;
};

// Runs a scenario file from pixels to task; a failure is the run's status
// (an exception escaping the runner is reported as the scenario's failure
// too, but is kept for programmer errors).
using ScenarioRunner = std::function<RecognitionRun(const std::string& scenario_file)>;

struct EvaluatorOptions {
  // Scenarios run at once, each on its own thread with its own renderer and
  // pipeline. Default 1.
  int jobs = 1;
  // Named in the report ("", "trv" or "registration").
  std::string ablation;
  // Each file's expected cost (say its frame count), in the files' order:
  // the costliest start first, so that with several jobs the last to
  // finish is a short one and no job runs alone for long at the end (the
  // longest-first rule). The report keeps the files' order. Empty: in order.
  std::vector<double> cost;
  bool Check(std::string* error) const;
};

// Runs every scenario and scores it against its `expected` (the paper's
// Table I). A scenario that fails to load or run is reported as failed with
// the reason, and the others still run. `progress`, when set, is called
// after each scenario (from the worker thread, serialised).
// `heed eval --shard K/N`: "K/N" with 0 <= K < N; false with a message
// otherwise.
bool ParseShard(const std::string& text, int* k, int* n, std::string* error);

// The shard K of N: every N-th file from the K-th (0-based), in the given
// order, so N machines given the same list and K = 0..N-1 run each file
// exactly once.
std::vector<std::string> SelectShard(const std::vector<std::string>& files, int k, int n);

EvalReport Evaluate(const std::vector<std::string>& scenario_files, const ScenarioRunner& runner,
                    const EvaluatorOptions& options,
                    const std::function<void(const ScenarioOutcome&, int done, int total)>& progress = {});

}  // namespace heed
