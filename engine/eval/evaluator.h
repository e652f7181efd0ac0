#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/eval/report.h"

namespace heed {

// What one run of the recognizer on a scenario file produced.
struct RecognitionRun {
  std::vector<std::string> script;
  std::vector<int> registered;
  int frames = 0;
};

// Runs a scenario file from pixels to task; throws with a message on failure.
using ScenarioRunner = std::function<RecognitionRun(const std::string& scenario_file)>;

struct EvaluatorOptions {
  // Scenarios run at once, each on its own thread with its own renderer and
  // pipeline. Default 1.
  int jobs = 1;
  // Named in the report ("", "trv" or "registration").
  std::string ablation;
  bool Check(std::string* error) const;
};

// Runs every scenario and scores it against its `expected` (the paper's
// Table I). A scenario that fails to load or run is reported as failed with
// the reason, and the others still run. `progress`, when set, is called
// after each scenario (from the worker thread, serialised).
EvalReport Evaluate(const std::vector<std::string>& scenario_files, const ScenarioRunner& runner,
                    const EvaluatorOptions& options,
                    const std::function<void(const ScenarioOutcome&, int done, int total)>& progress = {});

}  // namespace heed
