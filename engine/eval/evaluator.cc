#include "engine/eval/evaluator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "engine/core/options_check.h"
#include "engine/sim/scenario.h"

namespace heed {

bool EvaluatorOptions::Check(std::string* error) const {
  std::string unused;
  if (error == nullptr) error = &unused;  // may be null: docs/errors.md
  if (jobs < 1 || jobs > 64) {
    *error = "jobs must be from 1 to 64";
    return false;
  }
  // The names of ApplyAblation (engine/pipeline/pipeline.h), comma-separated.
  static const std::set<std::string> kNames = {"trv",       "registration", "trv-persist",
                                               "trv-knock", "gate",         "impulse"};
  size_t from = 0;
  while (!ablation.empty() && from <= ablation.size()) {
    const size_t comma = std::min(ablation.find(',', from), ablation.size());
    if (!kNames.count(ablation.substr(from, comma - from))) {
      *error =
          "ablation must be empty or comma-separated names of trv, registration, trv-persist, trv-knock, "
          "gate, impulse";
      return false;
    }
    from = comma + 1;
  }
  return true;
}

bool ParseShard(const std::string& text, int* k, int* n, std::string* error) {
  const size_t slash = text.find('/');
  size_t used_k = 0, used_n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    *k = std::stoi(text.substr(0, slash), &used_k);
    *n = std::stoi(text.substr(slash + 1), &used_n);
  } catch (const std::exception&) {
    *error = "shard \"" + text + "\" is not K/N (two integers, e.g. 0/4)";
    return false;
  }
  if (used_k != slash || used_n != text.size() - slash - 1) {
    *error = "shard \"" + text + "\" is not K/N (two integers, e.g. 0/4)";
    return false;
  }
  if (*n < 1 || *k < 0 || *k >= *n) {
    *error = "shard \"" + text + "\": need 0 <= K < N";
    return false;
  }
  return true;
}

std::vector<std::string> SelectShard(const std::vector<std::string>& files, int k, int n) {
  std::vector<std::string> out;
  for (size_t i = static_cast<size_t>(k); i < files.size(); i += static_cast<size_t>(n))
    out.push_back(files[i]);
  return out;
}

namespace {

ScenarioOutcome RunOne(const std::string& file, const ScenarioRunner& runner) {
  ScenarioOutcome o;
  o.file = file;
  const ScenarioLoadResult loaded = LoadScenarioFile(file);
  if (!loaded.status.ok()) {
    o.name = file;
    o.failure = loaded.status.message();
    ScoreOutcome(&o);
    return o;
  }
  o.name = loaded.scenario.name;
  o.expected = loaded.scenario.expected.actions;
  o.expected_registered = loaded.scenario.expected.registered;
  const auto start = std::chrono::steady_clock::now();
  try {
    const RecognitionRun run = runner(file);
    if (!run.status.ok()) o.failure = run.status.message();
    o.recognized = run.script;
    o.registered = run.registered;
    o.frames = run.frames;
    o.questions = run.questions;
    o.actions = run.actions;
    o.perception = run.perception;
  } catch (const std::exception& e) {
    o.failure = e.what();
  } catch (...) {
    o.failure = "the scenario runner failed with an exception that is not a std::exception";
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ScoreOutcome(&o);
  return o;
}

}  // namespace

EvalReport Evaluate(const std::vector<std::string>& files, const ScenarioRunner& runner,
                    const EvaluatorOptions& options,
                    const std::function<void(const ScenarioOutcome&, int, int)>& progress) {
  CheckOptionsOrThrow(options, "EvaluatorOptions");
  EvalReport report;
  report.ablation = options.ablation;
  report.scenarios.resize(files.size());
  if (!options.cost.empty() && options.cost.size() != files.size()) {
    throw std::invalid_argument("Evaluate: " + std::to_string(options.cost.size()) + " costs for " +
                                std::to_string(files.size()) + " files");
  }
  std::vector<size_t> order(files.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (!options.cost.empty()) {
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return options.cost[a] > options.cost[b]; });
  }
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  // An exception outside the runner (loading, scoring, the progress
  // callback) must not leave a worker thread, where it would end the
  // process: the first one stops every worker and is rethrown here.
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  auto worker = [&]() {
    try {
      for (size_t k = next++; k < files.size() && !stop; k = next++) {
        const size_t i = order[k];
        report.scenarios[i] = RunOne(files[i], runner);
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        if (progress) progress(report.scenarios[i], done, static_cast<int>(files.size()));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(options.jobs, std::max<size_t>(1, files.size()));
  for (int t = 0; t < n; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return report;
}

}  // namespace heed
