#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "app/command_list.h"
#include "app/option_values.h"
#include "app/scenario_args.h"
#include "engine/eval/evaluator.h"
#include "engine/eval/perception_error.h"
#include "engine/hammer/recognized_action_json.h"
#include "engine/perception/world_state_json.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/pipeline/recorded_replay.h"
#include "engine/pipeline/recorded_retrack.h"
#include "engine/pipeline/review_recognition.h"
#include "engine/pipeline/session_trace.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/session/session.h"
#include "engine/session/session_recording.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"

namespace heed::app {
namespace {

void PrintEvalHelp() {
  std::printf(
      "usage: heed eval SCENARIO... [--json REPORT] [--jobs N] [--ablate trv|registration]\n"
      "                 [--trace-dir DIR | --replay-dir DIR [--retrack]] [--shard K/N]\n"
      "       heed eval --merge REPORT... [--json REPORT] [--require-correct]\n\n"
      "Runs each scenario from pixels (simulate, track, relevance, recognition)\n"
      "and scores it against its `expected`: a demonstration is correct when the\n"
      "recognized script equals expected.actions exactly and the registered set\n"
      "equals expected.registered. Prints a table like the paper's Table I per\n"
      "task (the scenario name's part before the first '-').\n\n"
      "  --json REPORT   also write the report as JSON\n"
      "  --jobs N        scenarios run at once (default 1)\n"
      "  --ablate X      rerun with a mechanism off: trv (every block relevant),\n"
      "                  registration (shaking registers nothing), trv-persist (eq. 1\n"
      "                  credited frame by frame, Heed's TRV form off), trv-knock (a knock's\n"
      "                  slide confirms a TRV run as a lift does), gate (models for every\n"
      "                  moved block), impulse\n"
      "                  (a bump's slide is a move); several comma-separated\n"
      "  --require-correct exit with status 3 unless every scenario is correct\n"
      "  --trace-dir DIR also write each scenario's session trace (every frame's\n"
      "                  perception, relevance and HAMMER state) to DIR/NAME.trace.json\n"
      "  --replay-dir DIR instead of rendering, recognise each scenario again from\n"
      "                  DIR/NAME.trace.json (written by --trace-dir) or the session\n"
      "                  folder DIR/NAME/ (written by heed record or heed gui): the recorded\n"
      "                  perception and relevance go through the stale-gap bridge\n"
      "                  and HAMMER of this build; --ablate applies to the recorded\n"
      "                  TRV and registrations\n"
      "  --retrack       with --replay-dir: the recorded measurements (each block's\n"
      "                  fused or one-camera estimate) go through this build's block\n"
      "                  tracker too, so a tracker change is measured against truth\n"
      "                  and recognition without rendering; tag detection, pose,\n"
      "                  fusion and relevance stay as recorded\n"
      "  --shard K/N     run only every N-th scenario from the K-th (0 <= K < N) of the\n"
      "                  list, so N machines (a Slurm array, GNU parallel) share it\n"
      "  --merge REPORT... instead of running, print one Table I of the shards'\n"
      "                  --json reports (and write it with --json)\n"
      "A folder among the SCENARIO arguments stands for every .json file in it.\n"
      "On a terminal a progress line shows scenario k of n, elapsed and estimated\n"
      "time left. Output paths are checked before any scenario runs.\n");
}

// What the evaluator scores of a recognition, questions included.
// A run that failed with `status`.
RecognitionRun FailedRun(Status status) {
  RecognitionRun run;
  run.status = std::move(status);
  return run;
}

RecognitionRun RunOf(const RecognitionSummary& summary) {
  RecognitionRun run;
  run.script = summary.script;
  run.registered = summary.registered;
  run.frames = summary.frames;
  for (const Question& q : summary.questions) run.questions.push_back(DescribeQuestion(q));
  run.actions = nlohmann::json::array();
  for (const RecognizedAction& a : summary.actions) run.actions.push_back(RecognizedActionToJson(a));
  return run;
}

// Where --trace-dir writes, and --replay-dir reads, a scenario's trace.
std::string TracePath(const std::string& dir, const std::string& scenario_name) {
  return dir + "/" + scenario_name + ".trace.json";
}

// Where --replay-dir finds a scenario's session instead (issue 13): a
// session folder named like the scenario, beside the traces.
std::string SessionPath(const std::string& dir, const std::string& scenario_name) {
  return dir + "/" + scenario_name;
}

// "1:05:07" or "4:02" for a duration in seconds.
std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// A file can be created at `path` (and is removed again): the report's and
// the traces' places are checked before minutes of rendering, not after.
bool CanCreate(const std::string& path, std::string* why) {
  const std::string probe = path + ".probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    *why = std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

int MergeEval(const std::vector<std::string>& reports, const std::string& report_path, bool require_correct) {
  if (reports.empty()) {
    std::fprintf(stderr, "heed eval --merge: no reports given (see --help)\n");
    return 2;
  }
  std::vector<EvalReport> parts;
  for (const std::string& path : reports) {
    std::ifstream in(path);
    if (!in) {
      std::fprintf(stderr, "heed eval --merge: %s: cannot open\n", path.c_str());
      return 2;
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      std::fprintf(stderr, "heed eval --merge: %s: not JSON (%s)\n", path.c_str(), e.what());
      return 2;
    }
    EvalReport part;
    if (Status st = EvalReportFromJson(j, path, &part); !st.ok()) {
      std::fprintf(stderr, "heed eval --merge: %s\n", st.message().c_str());
      return 2;
    }
    parts.push_back(std::move(part));
  }
  EvalReport merged;
  if (Status st = MergeReports(parts, &merged); !st.ok()) {
    std::fprintf(stderr, "heed eval --merge: %s\n", st.message().c_str());
    return 2;
  }
  std::printf("%s", merged.FormatTable().c_str());
  if (!report_path.empty()) {
    if (Status st = WriteJsonFileAtomically(merged.ToJson(), report_path); !st.ok()) {
      std::fprintf(stderr, "heed eval: %s\n", st.message().c_str());
      return 1;
    }
  }
  bool all_correct = true;
  for (const auto& s : merged.scenarios) {
    if (!s.failure.empty()) return 1;
    all_correct = all_correct && s.correct;
  }
  return require_correct && !all_correct ? 3 : 0;
}

}  // namespace

int RunEval(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string report_path, trace_dir, replay_dir;
  EvaluatorOptions options;
  bool require_correct = false;
  bool retrack = false;
  bool merge = false;
  std::string shard;
  std::vector<std::string> merge_inputs;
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
      options.jobs = static_cast<int>(WholeNumberOption(a, value(), 1, 256));
    } else if (a == "--require-correct") {
      require_correct = true;
    } else if (a == "--trace-dir") {
      trace_dir = value();
    } else if (a == "--replay-dir") {
      replay_dir = value();
    } else if (a == "--retrack") {
      retrack = true;
    } else if (a == "--ablate") {
      options.ablation = value();
    } else if (a == "--shard") {
      shard = value();
    } else if (a == "--merge") {
      merge = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "heed eval: unknown option '%s' (see --help)\n", a.c_str());
      return 2;
    } else if (merge) {
      merge_inputs.push_back(a);
    } else {
      for (const auto& f : ExpandScenarioArgument(a)) files.push_back(f);
    }
  }
  if (merge) {
    if (!files.empty() || !trace_dir.empty() || !replay_dir.empty() || retrack || !shard.empty() ||
        !options.ablation.empty()) {
      std::fprintf(stderr, "heed eval --merge takes only reports (and --json, --require-correct)\n");
      return 2;
    }
    return MergeEval(merge_inputs, report_path, require_correct);
  }
  if (!trace_dir.empty() && !replay_dir.empty()) {
    std::fprintf(stderr, "heed eval: --trace-dir and --replay-dir exclude each other\n");
    return 2;
  }
  if (retrack && replay_dir.empty()) {
    std::fprintf(stderr, "heed eval: --retrack tracks recorded measurements again: it needs --replay-dir\n");
    return 2;
  }
  if (files.empty()) {
    std::fprintf(stderr, "heed eval: no scenario files given (see --help)\n");
    return 2;
  }
  if (!shard.empty()) {
    int k = 0, n = 1;
    std::string error;
    if (!ParseShard(shard, &k, &n, &error)) {
      std::fprintf(stderr, "heed eval: --shard: %s\n", error.c_str());
      return 2;
    }
    files = SelectShard(files, k, n);
    if (files.empty()) {
      std::fprintf(stderr, "heed eval: shard %s of the list is empty (fewer scenarios than shards)\n",
                   shard.c_str());
      return 2;
    }
  }
  // Every output place before any work: a mistyped directory fails now,
  // not after each scenario has been rendered and recognised.
  std::string why;
  if (!report_path.empty() && !CanCreate(report_path, &why)) {
    std::fprintf(stderr, "heed eval: --json %s: cannot write there: %s\n", report_path.c_str(), why.c_str());
    return 2;
  }
  if (!trace_dir.empty()) {
    if (!IsDirectory(trace_dir)) {
      std::fprintf(stderr, "heed eval: --trace-dir %s: not a directory\n", trace_dir.c_str());
      return 2;
    }
    if (!CanCreate(trace_dir + "/heed-eval", &why)) {
      std::fprintf(stderr, "heed eval: --trace-dir %s: cannot write there: %s\n", trace_dir.c_str(),
                   why.c_str());
      return 2;
    }
  }
  if (!replay_dir.empty()) {
    if (!IsDirectory(replay_dir)) {
      std::fprintf(stderr, "heed eval: --replay-dir %s: not a directory\n", replay_dir.c_str());
      return 2;
    }
    for (const std::string& file : files) {
      const ScenarioLoadResult loaded = LoadScenarioFile(file);
      if (!loaded.status.ok()) continue;  // reported as that scenario's failure
      const std::string trace = TracePath(replay_dir, loaded.scenario.name);
      if (!std::ifstream(trace).good() && !IsSessionFolder(SessionPath(replay_dir, loaded.scenario.name))) {
        std::fprintf(stderr, "heed eval: --replay-dir: neither %s nor the session %s (for %s) is there\n",
                     trace.c_str(), SessionPath(replay_dir, loaded.scenario.name).c_str(), file.c_str());
        return 2;
      }
    }
  }
  if (replay_dir.empty() && options.jobs > 1) {
    // Longest first (EvaluatorOptions::cost): a demonstration's frame count
    // is known from its script without rendering it. One that fails to load
    // costs nothing here and is reported when its turn comes.
    for (const std::string& file : files) {
      const ScenarioLoadResult loaded = LoadScenarioFile(file);
      double frames = 0;
      if (loaded.status.ok()) {
        try {
          frames = Demonstrator(loaded.scenario).frame_count();
        } catch (const std::exception&) {
        }
      }
      options.cost.push_back(frames);
    }
  }
  PipelineOptions pipeline_options;
  pipeline_options.keep_saliency = false;
  // With as many scenarios at once as there are cores, each scenario's
  // stage and camera threads (and OpenCV's pool) only make the jobs take
  // the cores from one another: each then runs on its own thread. The
  // pipeline is a deterministic function of the frames either way.
  const bool cores_taken =
      options.jobs >= static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (cores_taken) {
    pipeline_options.parallel = false;
    pipeline_options.perception.parallel_cameras = false;
    cv::setNumThreads(1);
  }
  if (!ApplyAblation(options.ablation, &pipeline_options)) {
    std::fprintf(stderr, "heed eval: unknown ablation '%s' (%s)\n", options.ablation.c_str(), kAblationNames);
    return 2;
  }
  const ScenarioRunner runner = [&](const std::string& file) {
    const ScenarioLoadResult loaded = LoadScenarioFile(file);
    if (!loaded.status.ok()) return FailedRun(loaded.status);
    if (!replay_dir.empty()) {
      std::vector<RecordedFrame> recorded;
      // A trace first (what --trace-dir writes), else a session folder.
      const std::string trace = TracePath(replay_dir, loaded.scenario.name);
      const Status st =
          std::ifstream(trace).good()
              ? ReadSessionTrace(trace, &recorded)
              : ReadSessionRecordedFrames(SessionPath(replay_dir, loaded.scenario.name), &recorded);
      if (!st.ok()) return FailedRun(st);
      if (retrack) recorded = RetrackRecorded(recorded, pipeline_options.perception.tracker);
      // RecognizeAgain recomputes the TRVs from the recorded stimulus with
      // this build's form of eq. (1) (so --ablate trv-persist replays too);
      // with the recording's options it is the recorded recognition.
      const RecognitionSummary summary = RecognizeAgain(recorded, pipeline_options, RegistrationOverride{});
      RecognitionRun run = RunOf(summary);
      PerceptionErrorMeter perception(loaded.scenario);
      for (const RecordedFrame& f : recorded) perception.Add(f.world);
      run.perception = PerceptionErrorToJson(perception.Result());
      return run;
    }
    // Streamed frame by frame: a trace is never held whole in memory.
    SessionTraceWriter trace;
    Status trace_status;
    // Scored against the simulator's truth as the frames come; the
    // recogniser never sees it.
    PerceptionErrorMeter perception(loaded.scenario);
    const bool tracing = !trace_dir.empty();
    if (tracing) {
      if (Status st = trace.Open(TracePath(trace_dir, loaded.scenario.name)); !st.ok()) return FailedRun(st);
    }
    // A frame that cannot be written ends the run: a trace with a hole
    // would replay as a different demonstration.
    const FrameCallback on_frame = [&](const FrameResult& r) {
      perception.Add(r.world);
      if (!tracing) return true;
      trace_status = trace.Append(FrameResultToTraceJson(r));
      return trace_status.ok();
    };
    const SourceRecognition recognition = RecognizeScenario(loaded.scenario, pipeline_options, on_frame);
    if (!recognition.status.ok()) return FailedRun(recognition.status);
    if (!trace_status.ok()) return FailedRun(trace_status);
    if (tracing) {
      if (Status st = trace.Close(); !st.ok()) return FailedRun(st);
    }
    RecognitionRun run = RunOf(recognition.summary);
    run.perception = PerceptionErrorToJson(perception.Result());
    return run;
  };
  const bool terminal = ::isatty(::fileno(stderr)) == 1;
  const auto start = std::chrono::steady_clock::now();
  const int total_files = static_cast<int>(files.size());
  if (terminal) std::fprintf(stderr, "scenario 1 of %d running, elapsed 0:00", total_files);
  const EvalReport report =
      Evaluate(files, runner, options, [&](const ScenarioOutcome& o, int done, int total) {
        // On a terminal the progress line is rewritten in place under the
        // per-scenario lines (which stay, for a log).
        if (terminal) std::fprintf(stderr, "\r\033[K");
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
        if (terminal) {
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (done < total) {
            std::fprintf(stderr, "scenario %d of %d, elapsed %s, about %s left", done + 1, total,
                         FormatDuration(elapsed).c_str(),
                         FormatDuration(elapsed / done * (total - done)).c_str());
          } else {
            std::fprintf(stderr, "%d scenarios in %s\n", total, FormatDuration(elapsed).c_str());
          }
        }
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
