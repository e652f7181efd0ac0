#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/status.h"
#include "engine/task/task_action.h"

namespace heed {

// The format tag of a JSON task script (docs/task-script.md).
inline constexpr char kTaskScriptFormat[] = "heed-task/1";

// A table marker of the desk the task was demonstrated on (table frame:
// origin at the centre of the four markers, +x to the teacher's right, +y
// away from the teacher; metres).
struct DeskMarker {
  int tag = -1;
  double x_m = 0;
  double y_m = 0;
  double size_m = 0;  // edge of the tag's black square
  bool operator==(const DeskMarker& o) const {
    return tag == o.tag && x_m == o.x_m && y_m == o.y_m && size_m == o.size_m;
  }
};

// A block of the desk: its cube edge, its tags by face ("top", "front",
// "right", "back", "left") and, when known, where it stands on the table.
struct DeskBlock {
  int id = -1;
  double size_m = 0;
  std::map<std::string, int> tags;
  bool has_position = false;  // false for a desk from a layout file (no positions)
  double x_m = 0;             // centre on the table, when has_position
  double y_m = 0;
  bool operator==(const DeskBlock& o) const {
    return id == o.id && size_m == o.size_m && tags == o.tags && has_position == o.has_position &&
           x_m == o.x_m && y_m == o.y_m;
  }
};

// The desk: table, markers, blocks. Empty (no blocks) when a script does not
// say, as version-0 scripts written before heed-task/1 had it did not.
struct TaskDesk {
  double table_width_m = 1.2;  // along x
  double table_depth_m = 0.8;  // along y
  // Space between the faces of a placed block and its reference (m,
  // default 0.02, the scenario spec's "gap"): where placeLeftOf/RightOf put
  // a block (forward models, engine/hammer/forward_models.h).
  double gap_m = 0.02;
  std::vector<DeskMarker> markers;
  std::vector<DeskBlock> blocks;

  bool empty() const { return blocks.empty(); }
  // True when every block has a position (a robot can start from it).
  bool HasPositions() const;
  const DeskBlock* FindBlock(int id) const;
  DeskBlock* FindBlock(int id);
  bool operator==(const TaskDesk& o) const {
    return table_width_m == o.table_width_m && table_depth_m == o.table_depth_m && gap_m == o.gap_m &&
           markers == o.markers && blocks == o.blocks;
  }
};

// Where a step of an approved task came from.
enum class StepOrigin {
  kConfirmed,  // recognised and confirmed by the teacher (or approved as recognised)
  kCorrected,  // recognised, then relabelled by the teacher
  kInserted,   // added by the teacher; no recognition behind it
  kImplied,    // not led by its model but implied by the motion around it
};
// "confirmed", "corrected", "inserted", "implied".
const char* StepOriginName(StepOrigin origin);
// Parses a name of StepOriginName; false when it is none of them.
bool ParseStepOrigin(const std::string& name, StepOrigin* origin);

// The evidence behind one step of an approved task.
struct StepRecord {
  StepOrigin origin = StepOrigin::kConfirmed;
  // Source frames of the recognition (-1 when none, e.g. inserted steps).
  int begin_frame = -1;
  int end_frame = -1;
  int lead_frame = -1;
  double confidence = 0;  // eq. (2) peak
  double conf_ratio = 0;  // eq. (3) ratio while leading
  // What the recogniser said, for a corrected step (name empty otherwise).
  TaskAction recognized;
  // A task voted from several demonstrations (engine/consensus): this step
  // was read by `agreement` of `agreement_of` of them; 0 of 0 when the
  // task comes from one demonstration.
  int agreement = 0;
  int agreement_of = 0;
  bool operator==(const StepRecord& o) const {
    return origin == o.origin && begin_frame == o.begin_frame && end_frame == o.end_frame &&
           lead_frame == o.lead_frame && confidence == o.confidence && conf_ratio == o.conf_ratio &&
           recognized == o.recognized && agreement == o.agreement && agreement_of == o.agreement_of;
  }
};

// A registration (a shake, paper section III-C) as the task records it.
struct TaskRegistration {
  int block = -1;
  int frame = -1;  // -1 when the teacher registered the block by hand
  bool operator==(const TaskRegistration& o) const { return block == o.block && frame == o.frame; }
};

// The task the teacher approved: what goes to the robot.
struct ApprovedTask {
  std::string name;
  std::vector<int> registered;  // blocks registered by shaking, sorted
  std::vector<TaskAction> steps;
  // heed-task/1 additions. `records` is empty or one per step.
  std::vector<StepRecord> records;
  std::vector<TaskRegistration> registrations;
  TaskDesk desk;
  std::string approved_by;  // who approved it
  std::string approved_at;  // when, ISO 8601 UTC ("2026-12-15T01:20:07Z")
};

// The JSON task script (docs/task-script.md):
//   {"format":"heed-task/1","name":...,"approved":{"by":...,"at":...},
//    "desk":{...},"registered":[4],"registrations":[{"block":4,"frame":30}],
//    "steps":[{"action":"moveUp","args":[1],"text":"moveUp(1)",
//              "provenance":"confirmed","frames":{"begin":..,"end":..,"lead":..},
//              "confidence":57,"conf_ratio":1.6,"agreement":{"agree":2,"of":3}}, ...],
//    "script":["moveUp(1)", ...]}
std::string TaskScriptToJson(const ApprovedTask& task);

// The text task script in the paper's notation: one action per line
// ("moveUp(1)"), after comment lines giving the name, the registered blocks
// and the approval:
//   # task: task1
//   # registered: 4
//   # approved: teacher 2026-12-15T01:20:07Z
std::string TaskScriptToText(const ApprovedTask& task);

// The desk alone as JSON (the task script's "desk" object; also the final
// desk a robot reports) and back. `path` prefixes the JSON paths in
// messages ("desk" inside a task script).
std::string TaskDeskToJson(const TaskDesk& desk);
Status ParseTaskDeskJson(const std::string& text, const std::string& source, TaskDesk* desk);

struct TaskScriptResult {
  Status status;
  ApprovedTask task;
};

// Parse a task script. `source` names it in messages (a file path); an
// error reads "<source>: <JSON path or line>: <reason>", e.g.
// "task.json: steps[2].args: placeRightOf takes 2 block ids, got 1".
// A JSON script's records are filled for every step (provenance defaults to
// "confirmed" when a step does not say).
TaskScriptResult ParseTaskScriptJson(const std::string& text, const std::string& source);
TaskScriptResult ParseTaskScriptText(const std::string& text, const std::string& source);

// Reads a task script file: JSON when the path ends in ".json", text
// otherwise.
TaskScriptResult ReadTaskScriptFile(const std::string& path);

// Writes a task script file (JSON for ".json", text otherwise) atomically.
Status WriteTaskScriptFile(const std::string& path, const ApprovedTask& task);

}  // namespace heed
