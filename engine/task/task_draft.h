#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/hammer/hammer.h"
#include "engine/hammer/recognized_action_json.h"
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
  // The reading that came second and the lead over it when recorded
  // (RecognizedAction::runner_up, margin): what a teacher can judge by.
  std::string runner_up;
  double margin = 0;
};

struct TaskStep {
  int id = -1;  // stable across edits; never reused in a draft
  TaskAction action;
  // What the recogniser said, kept when the teacher relabels the step.
  TaskAction recognized_action;
  StepProvenance provenance;
  ReviewState review = ReviewState::kPending;
  // The recogniser's previous reading when the latest re-decision
  // (UpdateRecognition) changed it, so the teacher sees what changed; an
  // empty name otherwise.
  TaskAction revised_from;
  // Set when the latest re-decision brought this step in.
  bool added_by_revision = false;
};

// A block the teacher registered by shaking it (section III-C); an undo
// keeps the record and marks it undone.
struct Registration {
  int block = -1;
  int frame = -1;
  bool undone = false;
  bool by_teacher = false;  // added in review (kRegister), not recognised from a shake
  bool confirmed = false;   // the teacher agreed with it (kConfirmRegistration)
};

// One review edit. The draft keeps them in an append-only log; replaying
// the log on the draft's origin rebuilds it exactly.
enum class EditKind {
  kConfirm,              // step_id
  kReject,               // step_id
  kRelabel,              // step_id, action
  kInsert,               // index (0..size), action; the new step gets the next id
  kDelete,               // step_id
  kMove,                 // step_id, index (its new position, 0..size-1)
  kRegister,             // block, frame
  kUndoRegistration,     // block
  kConfirmRegistration,  // block
  // A new reading of the demonstration (registrations or parameters
  // corrected, LIVE's RecognizeAgain): recognition. See UpdateRecognition.
  kRecognition,
  // Journal-only kinds: applying one calls Undo() / Redo(). They never
  // appear in edit_log(), but a journal of every edit, undo and redo the
  // teacher made replays (Apply in order) to the exact draft, redo tail
  // included.
  kUndo,
  kRedo,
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
  std::vector<RecognizedAction> recognition;  // kRecognition only
};

// An edit as one JSON object, every field written:
//   {"kind":"relabel","step":3,"index":-1,"action":{"name":"placeLeftOf","args":[1,3]},
//    "block":-1,"frame":-1}
// plus "recognition":[RecognizedActionToJson...] for kRecognition.
nlohmann::json TaskEditToJson(const TaskEdit& edit);

// Reads what TaskEditToJson wrote. A malformed edit (not an object, an
// unknown kind, a missing or mistyped key the kind needs, an invalid
// action) is refused with "<where>: <key>: <reason>", e.g.
// "edits.jsonl:4: action.args: expected an array of block ids".
Status TaskEditFromJson(const nlohmann::json& json, const std::string& where, TaskEdit* edit);

// Reads back one recognised action as RecognizedActionToJson
// (engine/hammer/recognized_action_json.h) writes it; name and args are
// required and validated, the evidence keys are optional (older files lack
// runner_up and margin).
Status RecognizedActionFromJson(const nlohmann::json& json, const std::string& where,
                                RecognizedAction* action);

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
  Status ConfirmRegistration(int block);

  // A re-decision of the demonstration (after the teacher corrected the
  // registrations, eq. 3's place tie-break, or the parameters) merged into
  // the review, as a logged edit so undo and replay reproduce it:
  // - a recognised step the teacher has not reviewed (pending) takes the
  //   new reading it matches: the same actor block (args[0]) and
  //   overlapping frames [begin, end], the largest overlap first;
  // - a new action no step matches comes in as a pending step, placed
  //   before the first recognised step that begins after it;
  // - a pending recognised step no new action matches goes;
  // - a recognised step the teacher deleted stays deleted: the new reading
  //   that matches it does not come back;
  // - the teacher's steps (confirmed, rejected, relabelled, inserted) keep
  //   their action and review; a matched one's recognised reading and
  //   evidence follow the new reading, so a disagreement shows.
  Status UpdateRecognition(const std::vector<RecognizedAction>& actions);

  // Undo: the draft becomes its origin with the log minus its last edit
  // replayed; the edit goes onto the redo stack. Redo re-applies the most
  // recently undone edit. Any other edit drops the redo stack. Each fails
  // with a message when there is nothing to undo / redo.
  Status Undo();
  Status Redo();
  bool CanUndo() const { return !log_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  // Undone edits, the next one to redo last.
  const std::vector<TaskEdit>& redo_stack() const { return redo_; }

  // The teacher's registration corrections against the recognised ones:
  // blocks whose recognised registration was removed, and the
  // registrations the teacher added and kept (t_s is 0: the draft knows
  // frames only). What LIVE's RecognizeAgain takes as RegistrationOverride.
  void RegistrationCorrections(std::vector<int>* removed, std::vector<RegistrationEvent>* added) const;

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
    // Recognised steps the teacher deleted: a re-decision that reads the
    // same action again matches one of these and does not bring it back.
    std::vector<TaskStep> deleted;
    int next_id = 1;
    // Where each step id sits in `steps`, so the edits that name a step
    // (confirm, reject, relabel: one per step when a task is approved) find
    // it at once; a scan per edit made approving n steps quadratic.
    // Renewed by Reindex after every change of the steps' order.
    std::unordered_map<int, size_t> index_of_id;
  };
  static void Reindex(State* state);
  // The index of step `id` in state.steps, or -1.
  static int IndexOf(const State& state, int id);
  Status ApplyToState(const TaskEdit& edit, State* state) const;
  static void MergeRecognition(const std::vector<RecognizedAction>& actions, State* state);
  // The origin with `log` applied, or the first failure.
  Status Rebuild(const std::vector<TaskEdit>& log, State* out) const;

  std::string name_;
  State origin_;
  State current_;
  std::vector<TaskEdit> log_;
  std::vector<TaskEdit> redo_;
};

}  // namespace heed
