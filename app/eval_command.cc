#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/scenario_args.h"
#include "engine/eval/evaluator.h"
#include "engine/perception/world_state_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/pipeline/recorded_replay.h"
#include "engine/pipeline/session_trace.h"
#include "engine/sim/scenario.h"

namespace heed::app {
namespace {

void PrintEvalHelp() {
  std::printf(
      "usage: heed eval SCENARIO... [--json REPORT] [--jobs N] [--ablate trv|registration]\n"
      "                 [--trace-dir DIR | --replay-dir DIR]\n\n"
      "Runs each scenario from pixels (simulate, track, relevance, recognition)\n"
      "and scores it against its `expected`: a demonstration is correct when the\n"
      "recognized script equals expected.actions exactly and the registered set\n"
      "equals expected.registered. Prints a table like the paper's Table I per\n"
      "task (the scenario name's part before the first '-').\n\n"
      "  --json REPORT   also write the report as JSON\n"
      "  --jobs N        scenarios run at once (default 1)\n"
      "  --ablate X      rerun with a mechanism off: trv (every block relevant)\n"
      "                  or registration (shaking registers nothing)\n"
      "  --require-correct exit with status 3 unless every scenario is correct\n"
      "  --trace-dir DIR also write each scenario's session trace (every frame's\n"
      "                  perception, relevance and HAMMER state) to DIR/NAME.trace.json\n"
      "  --replay-dir DIR instead of rendering, recognise each scenario again from\n"
      "                  DIR/NAME.trace.json (written by --trace-dir): the recorded\n"
      "                  perception and relevance go through the stale-gap bridge\n"
      "                  and HAMMER of this build; --ablate applies to the recorded\n"
      "                  TRV and registrations\n"
      "A folder among the SCENARIO arguments stands for every .json file in it.\n");
}

// Where --trace-dir writes, and --replay-dir reads, a scenario's trace.
std::string TracePath(const std::string& dir, const std::string& scenario_name) {
  return dir + "/" + scenario_name + ".trace.json";
}

}  // namespace

int RunEval(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string report_path, trace_dir, replay_dir;
  EvaluatorOptions options;
  bool require_correct = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      PrintEvalHelp();
      return 0;
    } else if (a == "--json") {
      report_path = value();
    } else if (a == "--jobs") {
      options.jobs = std::stoi(value());
    } else if (a == "--require-correct") {
      require_correct = true;
    } else if (a == "--trace-dir") {
      trace_dir = value();
    } else if (a == "--replay-dir") {
      replay_dir = value();
    } else if (a == "--ablate") {
      options.ablation = value();
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "heed eval: unknown option '%s' (see --help)\n", a.c_str());
      return 2;
    } else {
      for (const auto& f : ExpandScenarioArgument(a)) files.push_back(f);
    }
  }
  if (!trace_dir.empty() && !replay_dir.empty()) {
    std::fprintf(stderr, "heed eval: --trace-dir and --replay-dir exclude each other\n");
    return 2;
  }
  if (files.empty()) {
    std::fprintf(stderr, "heed eval: no scenario files given (see --help)\n");
    return 2;
  }
  PipelineOptions pipeline_options;
  pipeline_options.keep_saliency = false;
  if (!ApplyAblation(options.ablation, &pipeline_options)) {
    std::fprintf(stderr, "heed eval: unknown ablation '%s' (trv or registration)\n", options.ablation.c_str());
    return 2;
  }
  const ScenarioRunner runner = [&](const std::string& file) {
    const ScenarioLoadResult loaded = LoadScenarioFile(file);
    if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
    if (!replay_dir.empty()) {
      std::vector<RecordedFrame> recorded;
      if (Status st = ReadSessionTrace(TracePath(replay_dir, loaded.scenario.name), &recorded); !st.ok()) {
        throw std::runtime_error(st.message());
      }
      const RecognitionSummary summary = RecognizeRecorded(recorded, pipeline_options);
      return RecognitionRun{summary.script, summary.registered, summary.frames};
    }
    std::vector<nlohmann::json> trace;
    FrameCallback on_frame;
    if (!trace_dir.empty()) {
      on_frame = [&trace](const FrameResult& r) {
        trace.push_back(FrameResultToTraceJson(r));
        return true;
      };
    }
    const RecognitionSummary summary = RecognizeScenario(loaded.scenario, pipeline_options, on_frame);
    if (!trace_dir.empty()) {
      if (Status st = WriteSessionTrace(trace, TracePath(trace_dir, loaded.scenario.name)); !st.ok()) {
        throw std::runtime_error(st.message());
      }
    }
    return RecognitionRun{summary.script, summary.registered, summary.frames};
  };
  const EvalReport report = Evaluate(files, runner, options, [](const ScenarioOutcome& o, int done, int total) {
    std::string seen;
    if (!o.correct && o.failure.empty()) {
      seen = ":";
      for (const auto& a : o.recognized) seen += " " + a;
      seen += " | registered:";
      for (int b : o.registered) seen += " " + std::to_string(b);
    }
    std::fprintf(stderr, "[%d/%d] %-28s %s (%d frames, %.0f s)%s%s%s\n", done, total, o.name.c_str(),
                 o.correct ? "correct" : "WRONG", o.frames, o.wall_s, o.failure.empty() ? "" : ": ",
                 o.failure.c_str(), seen.c_str());
  });
  std::printf("%s", report.FormatTable().c_str());
  if (!report_path.empty()) {
    const Status st = WriteJsonFileAtomically(report.ToJson(), report_path);
    if (!st.ok()) {
      std::fprintf(stderr, "heed eval: %s\n", st.message().c_str());
      return 1;
    }
  }
  bool all_correct = true;
  for (const auto& s : report.scenarios) {
    if (!s.failure.empty()) return 1;
    all_correct = all_correct && s.correct;
  }
  return require_correct && !all_correct ? 3 : 0;
}

}  // namespace heed::app
