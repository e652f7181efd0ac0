// `heed export`: the approved task script (heed-task/1, docs/task-script.md)
// from the output of `heed recognize --json`.

#include <sys/stat.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/consensus/consensus_export.h"
#include "engine/consensus/consensus_json.h"
#include "engine/perception/desk_layout.h"
#include "engine/scenario_bridge/task_desk_from_scenario.h"
#include "engine/task/review_folder.h"
#include "engine/task/task_export.h"
#include "engine/task/task_script.h"

namespace heed::app {
namespace {

void PrintExportHelp() {
  std::printf(
      "usage: heed export RECOGNITION|REVIEW --out TASK.json [--text TASK.txt]\n"
      "                   [--scenario FILE | --layout FILE] [--approved-by NAME] [--name NAME]\n\n"
      "Writes the approved task script (format heed-task/1, docs/task-script.md) of a\n"
      "demonstration. RECOGNITION is the JSON `heed recognize --json` wrote: every\n"
      "recognised step is approved as recognised (provenance \"confirmed\", or\n"
      "\"implied\" for a lift or lowering no model led). REVIEW is a review folder of\n"
      "the teaching station (docs/review-folder.md): the task as the teacher left it,\n"
      "every journalled edit replayed; it is refused while a step is still pending.\n"
      "A consensus (`heed consensus --json`, heed-consensus/1) is approved as voted,\n"
      "each step with its agreement (k of n demonstrations); its open questions are\n"
      "printed as warnings, and its desk is the one --scenario or --layout gives.\n"
      "The desk's table, markers, blocks and tags come from --scenario or --layout (a\n"
      "review of a scenario file takes that scenario when neither is given); its\n"
      "blocks stand where Heed saw them when the demonstration started (the\n"
      "recognition's \"desks\").\n\n"
      "options:\n"
      "  --out TASK.json     the JSON task script (required)\n"
      "  --text TASK.txt     also the plain text in the paper's notation, one action a line\n"
      "  --scenario FILE     the desk (table, blocks, tags, markers) of a scenario\n"
      "  --layout FILE       the desk of a desk layout file (docs/desk-layout.md)\n"
      "  --approved-by NAME  who approves it (default: $USER, else \"teacher\")\n"
      "  --name NAME         the task's name (default: the scenario's name, else \"task\")\n\n"
      "exit status: 0 written, 1 a file could not be read or written, 2 usage\n");
}

bool ReadText(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  *text = buffer.str();
  return true;
}

}  // namespace

int RunExport(const std::vector<std::string>& args) {
  std::string input, out_path, text_path, scenario_path, layout_path, approved_by, name;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintExportHelp();
      return 0;
    } else if (a == "--out") {
      out_path = in.Value();
    } else if (a == "--text") {
      text_path = in.Value();
    } else if (a == "--scenario") {
      scenario_path = in.Value();
    } else if (a == "--layout") {
      layout_path = in.Value();
    } else if (a == "--approved-by") {
      approved_by = in.Value();
    } else if (a == "--name") {
      name = in.Value();
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("export", a);
    } else if (input.empty()) {
      input = a;
    } else {
      std::fprintf(stderr, "heed export: more than one RECOGNITION or REVIEW ('%s' and '%s')\n",
                   input.c_str(), a.c_str());
      return 2;
    }
  }
  if (input.empty() || out_path.empty()) {
    std::fprintf(stderr, "heed export: needs RECOGNITION or REVIEW and --out TASK.json (see --help)\n");
    return 2;
  }
  struct stat info {};
  const bool is_review = stat(input.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
  ReviewFolder review;
  TaskDraft reviewed;
  if (is_review) {
    // A teaching-station review folder: the draft is its origin with every
    // journalled edit replayed, exactly as the teacher left it.
    if (Status s = ReviewFolder::Open(input, &review, &reviewed); !s.ok()) {
      std::fprintf(stderr, "heed export: %s\n", s.message().c_str());
      return 1;
    }
    for (const std::string& w : review.warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const std::string& source = review.info().source_spec;
    const bool scenario_source = source.size() > 5 && source.compare(source.size() - 5, 5, ".json") == 0;
    if (scenario_path.empty() && layout_path.empty() && scenario_source) scenario_path = source;
    if (name.empty()) name = review.info().name;
  }
  if (scenario_path.empty() == layout_path.empty()) {
    std::fprintf(stderr, "heed export: give the desk with exactly one of --scenario FILE or --layout FILE\n");
    return 2;
  }
  TaskDesk desk;
  if (!scenario_path.empty()) {
    ScenarioLoadResult loaded = LoadScenarioFile(scenario_path);
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed export: %s\n", loaded.status.message().c_str());
      return 1;
    }
    desk = DeskDescriptionFromScenario(loaded.scenario);
    if (name.empty()) name = loaded.scenario.name;
  } else {
    // The layout's camera part is not used here: any valid intrinsics do.
    CameraIntrinsics any;
    any.width_px = 640;
    any.height_px = 480;
    any.fx = any.fy = 500;
    any.cx = 320;
    any.cy = 240;
    DeskLayoutLoadResult loaded = LoadDeskLayoutFile(layout_path, {any, any});
    if (!loaded.status.ok()) {
      std::fprintf(stderr, "heed export: %s\n", loaded.status.message().c_str());
      return 1;
    }
    desk = TaskDeskFromLayout(loaded.layout);
  }
  if (name.empty()) name = "task";
  if (approved_by.empty()) {
    const char* user = std::getenv("USER");
    approved_by = user && *user ? user : "teacher";
  }
  TaskDraft draft;
  std::optional<ApprovedTask> consensus_task;
  // The recognition says where Heed saw the blocks; a review folder keeps
  // it as its origin.
  RecognitionRead recognition;
  if (is_review) {
    draft = std::move(reviewed);
    recognition = ParseRecognitionJson(review.recognition().dump(), input + "/recognition.json");
  } else {
    std::string text, error;
    if (!ReadText(input, &text, &error)) {
      std::fprintf(stderr, "heed export: %s\n", error.c_str());
      return 1;
    }
    const nlohmann::json probe = nlohmann::json::parse(text, nullptr, false);
    if (probe.is_object() && probe.value("format", std::string()) == kConsensusFormat) {
      // A consensus of several demonstrations, shown on several desks: every
      // step as voted, with its agreement (docs/consensus.md), on the desk
      // given.
      Consensus consensus;
      if (Status s = ParseConsensusJson(text, input, &consensus); !s.ok()) {
        std::fprintf(stderr, "heed export: %s\n", s.message().c_str());
        return 1;
      }
      for (const ConsensusQuestion& q : consensus.questions) {
        std::fprintf(stderr, "warning: %s: open question (%s): %s\n", input.c_str(), q.kind.c_str(),
                     q.why.c_str());
      }
      consensus_task.emplace();
      if (Status s = ExportConsensus(consensus, name, desk, Approval{approved_by, ""}, &*consensus_task);
          !s.ok()) {
        std::fprintf(stderr, "heed export: %s: %s\n", input.c_str(), s.message().c_str());
        return 1;
      }
    } else {
      recognition = ParseRecognitionJson(text, input);
      if (recognition.status.ok()) draft = DraftApprovedAsRecognized(name, recognition);
    }
  }
  if (!consensus_task && !recognition.status.ok()) {
    std::fprintf(stderr, "heed export: %s\n", recognition.status.message().c_str());
    return 1;
  }
  if (!consensus_task && !recognition.ended_early.empty()) {
    std::fprintf(stderr,
                 "warning: %s covers the demonstration only up to where its source failed (%s): the "
                 "task may lack its last steps\n",
                 input.c_str(), recognition.ended_early.c_str());
  }
  if (!consensus_task && recognition.start_desk.empty()) {
    std::fprintf(stderr,
                 "warning: %s does not say where Heed saw the blocks (no \"desks\": written by an older "
                 "heed, or no block was ever seen): the task's blocks have no positions\n",
                 input.c_str());
  }
  if (!consensus_task) desk = PerceivedTaskDesk(desk, recognition.start_desk);
  ApprovedTask task;
  if (consensus_task) {
    task = std::move(*consensus_task);
  } else if (Status s = ExportDraft(draft, desk, Approval{approved_by, ""}, &task); !s.ok()) {
    std::fprintf(stderr, "heed export: %s: %s\n", input.c_str(), s.message().c_str());
    return 1;
  }
  for (const std::string& path : {out_path, text_path}) {
    if (path.empty()) continue;
    // --out is JSON and --text is text whatever their names end in.
    const std::string contents = path == out_path ? TaskScriptToJson(task) : TaskScriptToText(task);
    if (Status s = WriteFileAtomically(path, contents); !s.ok()) {
      std::fprintf(stderr, "heed export: %s\n", s.message().c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "heed export: %zu step(s) of \"%s\" approved by %s -> %s\n", task.steps.size(),
               task.name.c_str(), task.approved_by.c_str(), out_path.c_str());
  return 0;
}

}  // namespace heed::app
