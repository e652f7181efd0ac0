#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/command_list.h"
#include "engine/perception/world_state_json.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/recognize_source.h"
#include "engine/scenario_bridge/recognize_scenario.h"
#include "engine/sim/scenario.h"
#include "engine/task/task_draft.h"
#include "engine/task/task_script.h"

namespace heed::app {
namespace {

void PrintRunHelp() {
  std::printf(
      "usage: heed run [SCENARIO] [--out DIR]\n\n"
      "The main job, headless: renders the simulated demonstration (default: the\n"
      "paper's first task, %s), recognises it from the\n"
      "pixels alone and prints the task it saw beside the task the teacher meant.\n"
      "Writes DIR/recognition.json (every recorded action with its frames and\n"
      "confidence) and DIR/task-draft.txt, the draft task script awaiting the\n"
      "teacher's review (default DIR: heed-run).\n",
      DefaultScenarioPath().c_str());
}

}  // namespace

int RunRun(const std::vector<std::string>& args) {
  std::string scenario_path = DefaultScenarioPath();
  std::string out = "heed-run";
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      PrintRunHelp();
      return 0;
    } else if (a == "--out" && i + 1 < args.size()) {
      out = args[++i];
    } else if (!a.empty() && a[0] != '-') {
      scenario_path = a;
    } else {
      std::fprintf(stderr, "heed run: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  const ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
  for (const auto& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!loaded.status.ok()) {
    std::fprintf(stderr, "heed run: %s\n", loaded.status.message().c_str());
    return 1;
  }
  const Scenario& scenario = loaded.scenario;
  std::printf("heed: recognising '%s' from two simulated cameras (headless)\n", scenario.name.c_str());
  PipelineOptions options;
  options.keep_saliency = false;
  // Each action is printed as soon as the live (zero-lag) recognition
  // knows it, provisional, and the final list, as the lagged recogniser
  // confirmed it, at the end; every action labelled with its own frames.
  std::set<std::pair<std::string, int>> announced;
  const SourceRecognition recognition = RecognizeScenario(scenario, options, [&](const FrameResult& r) {
    for (const auto& e : r.relevance.new_registrations) {
      std::printf("  frame %5d  registered block %d (shaken)\n", e.frame, e.block);
    }
    for (const LiveAction& a : r.live.actions) {
      if (a.pending || a.status != LiveActionStatus::kProvisional) continue;
      if (!announced.emplace(a.action.ToString(), a.action.lead_frame).second) continue;
      std::printf("  frame %5d  %-20s provisional, %s\n", r.frame, a.action.ToString().c_str(),
                  DescribeAction(a.action).c_str());
    }
    return true;
  });
  if (!recognition.status.ok()) {
    std::fprintf(stderr, "heed run: %s\n", recognition.status.message().c_str());
    return 1;
  }
  const RecognitionSummary& summary = recognition.summary;
  std::printf("\nconfirmed actions, in task order:\n");
  for (const auto& a : summary.actions)
    std::printf("  %-20s %s\n", a.ToString().c_str(), DescribeAction(a).c_str());
  std::printf("\nrecognised (%d frames):", summary.frames);
  for (const auto& s : summary.script) std::printf(" %s", s.c_str());
  std::printf("\nthe teacher meant:     ");
  for (const auto& s : scenario.expected.actions) std::printf(" %s", s.c_str());
  const bool same =
      summary.script == scenario.expected.actions && summary.registered == scenario.expected.registered;
  std::printf("\n%s\n", same ? "the recognised task is the intended one"
                             : "the recognised task differs: review it before it goes to the robot");

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "heed run: %s: cannot create the folder: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  const Status written =
      WriteJsonFileAtomically(RecognitionSummaryToJson(summary), out + "/recognition.json");
  const TaskDraft draft = TaskDraft::FromRecognition(scenario.name, summary.actions, summary.registrations);
  std::string text = "# draft: recognised, not yet reviewed by the teacher\n# task: " + scenario.name + "\n";
  for (const auto& step : draft.steps()) text += step.action.ToString() + "\n";
  const Status draft_written = WriteFileAtomically(out + "/task-draft.txt", text);
  for (const Status& st : {written, draft_written}) {
    if (!st.ok()) {
      std::fprintf(stderr, "heed run: %s\n", st.message().c_str());
      return 1;
    }
  }
  std::printf("wrote %s/recognition.json and %s/task-draft.txt\n", out.c_str(), out.c_str());
  // With no display the teaching station cannot open, so its final window
  // (views, bars, plot, review list) goes next to the task as a PNG, drawn by
  // `heed render`'s code. The task above stands whatever the render says.
  const char* x11 = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x11 == nullptr || *x11 == '\0') && (wayland == nullptr || *wayland == '\0')) {
    std::printf("heed: no display: rendering the final window to %s/window.png\n", out.c_str());
    std::fflush(stdout);
    if (RunRender({scenario_path, "--frame", "-1", "--out", out + "/window.png", "--reviews-root",
                   out + "/reviews"}) != 0) {
      std::fprintf(stderr,
                   "heed run: the window was not rendered (see above); the recognised task is written\n");
    }
  }
  return 0;
}

}  // namespace heed::app
