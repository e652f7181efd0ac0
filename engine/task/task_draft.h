#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/hammer/hammer.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/task/task_action.h"
#include "engine/task/task_script.h"

namespace heed {

// Where the teacher's review of a step stands.
enum class ReviewState {
  kPending,    // recognised, not reviewed yet
  kConfirmed,  // the teacher agreed
  kRejected,   // the teacher said it is not part of the task (kept, not exported)
  kEdited,     // relabelled or inserted by the teacher
};

// "pending", "confirmed", "rejected", "edited".
const char* ReviewStateName(ReviewState state);

// Where a step came from: the recogniser's evidence (frames, eq. 2 peak,
// eq. 3 ratio), or the teacher (recognized = false).
struct StepProvenance {
  bool recognized = false;
  int begin_frame = -1;
  int end_frame = -1;
  int lead_frame = -1;
  double peak_confidence = 0;
  double conf_ratio = 0;
  bool implied = false;  // RecognizedAction::implied: for the teacher to check first
};

struct TaskStep {
  int id = -1;  // stable across edits; never reused in a draft
  TaskAction action;
  // What the recogniser said, kept when the teacher relabels the step.
  TaskAction recognized_action;
  StepProvenance provenance;
  ReviewState review = ReviewState::kPending;
};

// A block the teacher registered by shaking it (section III-C); an undo
// keeps the record and marks it undone.
struct Registration {
  int block = -1;
  int frame = -1;
  bool undone = false;
};

// One review edit. The draft keeps them in an append-only log; replaying
// the log on the draft's origin rebuilds it exactly.
enum class EditKind {
  kConfirm,           // step_id
  kReject,            // step_id
  kRelabel,           // step_id, action
  kInsert,            // index (0..size), action; the new step gets the next id
  kDelete,            // step_id
  kMove,              // step_id, index (its new position, 0..size-1)
  kRegister,          // block, frame
  kUndoRegistration,  // block
};

// "confirm", "reject", ... as written in session logs.
const char* EditKindName(EditKind kind);

struct TaskEdit {
  EditKind kind = EditKind::kConfirm;
  int step_id = -1;
  int index = -1;
  TaskAction action;
  int block = -1;
  int frame = -1;
};

// The task as recognised and then reviewed by the teacher: steps with
// provenance and review state, registrations, and the log of edits.
class TaskDraft {
 public:
  explicit TaskDraft(std::string name = "task");

  // A draft of the recogniser's actions (all pending) and the relevance
  // stage's registrations.
  static TaskDraft FromRecognition(std::string name, const std::vector<RecognizedAction>& actions,
                                   const std::vector<RegistrationEvent>& registrations);

  // Applies one edit; on success appends it to the log. A failed edit
  // changes nothing and says why (unknown step id, index out of range,
  // invalid action, block not registered).
  Status Apply(const TaskEdit& edit);

  // Shorthands for Apply.
  Status Confirm(int step_id);
  Status Reject(int step_id);
  Status Relabel(int step_id, const TaskAction& action);
  Status Insert(int index, const TaskAction& action, int* new_step_id = nullptr);
  Status Delete(int step_id);
  Status Move(int step_id, int new_index);
  Status Register(int block, int frame = -1);
  Status UndoRegistration(int block);

  // The draft's origin with the first `edit_count` edits of its log
  // replayed (undo by replay). Fails only if the log does not replay.
  Status Replayed(size_t edit_count, TaskDraft* out) const;

  // Replays `log` on `origin` (whose own log is ignored).
  static Status Replay(const TaskDraft& origin, const std::vector<TaskEdit>& log, TaskDraft* out);

  // The approved task: confirmed and edited steps in order; rejected steps
  // left out. Fails, naming the step, while any step is pending.
  Status Approve(ApprovedTask* task) const;

  const std::string& name() const { return name_; }
  const std::vector<TaskStep>& steps() const { return current_.steps; }
  const std::vector<TaskEdit>& edit_log() const { return log_; }
  const std::vector<Registration>& registrations() const { return current_.registrations; }
  // Registered blocks, sorted, undone ones left out.
  std::vector<int> registered() const;
  // The step with this id, or nullptr.
  const TaskStep* Find(int step_id) const;

 private:
  struct State {
    std::vector<TaskStep> steps;
    std::vector<Registration> registrations;
    int next_id = 1;
  };
  Status ApplyToState(const TaskEdit& edit, State* state) const;

  std::string name_;
  State origin_;
  State current_;
  std::vector<TaskEdit> log_;
};

}  // namespace heed
