#include "engine/task/task_draft.h"

#include <algorithm>
#include <set>

namespace heed {

const char* ReviewStateName(ReviewState state) {
  switch (state) {
    case ReviewState::kPending:
      return "pending";
    case ReviewState::kConfirmed:
      return "confirmed";
    case ReviewState::kRejected:
      return "rejected";
    case ReviewState::kEdited:
      return "edited";
  }
  return "unknown";
}

const char* EditKindName(EditKind kind) {
  switch (kind) {
    case EditKind::kConfirm:
      return "confirm";
    case EditKind::kReject:
      return "reject";
    case EditKind::kRelabel:
      return "relabel";
    case EditKind::kInsert:
      return "insert";
    case EditKind::kDelete:
      return "delete";
    case EditKind::kMove:
      return "move";
    case EditKind::kRegister:
      return "register";
    case EditKind::kUndoRegistration:
      return "undo-registration";
  }
  return "unknown";
}

TaskDraft::TaskDraft(std::string name) : name_(std::move(name)) {}

TaskDraft TaskDraft::FromRecognition(std::string name, const std::vector<RecognizedAction>& actions,
                                     const std::vector<RegistrationEvent>& registrations) {
  TaskDraft draft(std::move(name));
  State& s = draft.origin_;
  for (const RecognizedAction& a : actions) {
    TaskStep step;
    step.id = s.next_id++;
    step.action = TaskAction{a.name, a.args};
    step.recognized_action = step.action;
    step.provenance.recognized = true;
    step.provenance.begin_frame = a.begin_frame;
    step.provenance.end_frame = a.end_frame;
    step.provenance.lead_frame = a.lead_frame;
    step.provenance.peak_confidence = a.peak_confidence;
    step.provenance.conf_ratio = a.conf_ratio;
    step.provenance.implied = a.implied;
    s.steps.push_back(step);
  }
  for (const RegistrationEvent& r : registrations) {
    s.registrations.push_back(Registration{r.block, r.frame, false});
  }
  draft.current_ = s;
  return draft;
}

Status TaskDraft::ApplyToState(const TaskEdit& edit, State* state) const {
  auto find = [state](int id) -> int {
    for (size_t i = 0; i < state->steps.size(); ++i) {
      if (state->steps[i].id == id) return static_cast<int>(i);
    }
    return -1;
  };
  const std::string what = std::string(EditKindName(edit.kind)) + ": ";
  auto need_step = [&](int* index) -> Status {
    *index = find(edit.step_id);
    if (*index < 0) return Status::Error(what + "no step with id " + std::to_string(edit.step_id));
    return Status::Ok();
  };
  int i = -1;
  switch (edit.kind) {
    case EditKind::kConfirm:
    case EditKind::kReject:
    case EditKind::kDelete: {
      Status found = need_step(&i);
      if (!found.ok()) return found;
      if (edit.kind == EditKind::kDelete) {
        state->steps.erase(state->steps.begin() + i);
      } else {
        state->steps[i].review =
            edit.kind == EditKind::kConfirm ? ReviewState::kConfirmed : ReviewState::kRejected;
      }
      return Status::Ok();
    }
    case EditKind::kRelabel: {
      Status found = need_step(&i);
      if (!found.ok()) return found;
      Status valid = ValidateAction(edit.action);
      if (!valid.ok()) return Status::Error(what + valid.message());
      state->steps[i].action = edit.action;
      state->steps[i].review = ReviewState::kEdited;
      return Status::Ok();
    }
    case EditKind::kInsert: {
      if (edit.index < 0 || edit.index > static_cast<int>(state->steps.size())) {
        return Status::Error(what + "index " + std::to_string(edit.index) + " is outside 0.." +
                             std::to_string(state->steps.size()));
      }
      Status valid = ValidateAction(edit.action);
      if (!valid.ok()) return Status::Error(what + valid.message());
      TaskStep step;
      step.id = state->next_id++;
      step.action = edit.action;
      step.review = ReviewState::kEdited;
      state->steps.insert(state->steps.begin() + edit.index, step);
      return Status::Ok();
    }
    case EditKind::kMove: {
      Status found = need_step(&i);
      if (!found.ok()) return found;
      if (edit.index < 0 || edit.index >= static_cast<int>(state->steps.size())) {
        return Status::Error(what + "index " + std::to_string(edit.index) + " is outside 0.." +
                             std::to_string(state->steps.size() - 1));
      }
      TaskStep step = state->steps[i];
      state->steps.erase(state->steps.begin() + i);
      state->steps.insert(state->steps.begin() + edit.index, step);
      return Status::Ok();
    }
    case EditKind::kRegister: {
      if (edit.block < 0) return Status::Error(what + "block id " + std::to_string(edit.block) + " is negative");
      for (const Registration& r : state->registrations) {
        if (r.block == edit.block && !r.undone) {
          return Status::Error(what + "block " + std::to_string(edit.block) + " is already registered");
        }
      }
      state->registrations.push_back(Registration{edit.block, edit.frame, false});
      return Status::Ok();
    }
    case EditKind::kUndoRegistration: {
      for (auto it = state->registrations.rbegin(); it != state->registrations.rend(); ++it) {
        if (it->block == edit.block && !it->undone) {
          it->undone = true;
          return Status::Ok();
        }
      }
      return Status::Error(what + "block " + std::to_string(edit.block) + " is not registered");
    }
  }
  return Status::Error(what + "unknown edit");
}

Status TaskDraft::Apply(const TaskEdit& edit) {
  State next = current_;
  Status status = ApplyToState(edit, &next);
  if (!status.ok()) return status;
  current_ = std::move(next);
  log_.push_back(edit);
  return Status::Ok();
}

Status TaskDraft::Confirm(int step_id) {
  TaskEdit e;
  e.kind = EditKind::kConfirm;
  e.step_id = step_id;
  return Apply(e);
}

Status TaskDraft::Reject(int step_id) {
  TaskEdit e;
  e.kind = EditKind::kReject;
  e.step_id = step_id;
  return Apply(e);
}

Status TaskDraft::Relabel(int step_id, const TaskAction& action) {
  TaskEdit e;
  e.kind = EditKind::kRelabel;
  e.step_id = step_id;
  e.action = action;
  return Apply(e);
}

Status TaskDraft::Insert(int index, const TaskAction& action, int* new_step_id) {
  TaskEdit e;
  e.kind = EditKind::kInsert;
  e.index = index;
  e.action = action;
  const int id = current_.next_id;
  Status status = Apply(e);
  if (status.ok() && new_step_id) *new_step_id = id;
  return status;
}

Status TaskDraft::Delete(int step_id) {
  TaskEdit e;
  e.kind = EditKind::kDelete;
  e.step_id = step_id;
  return Apply(e);
}

Status TaskDraft::Move(int step_id, int new_index) {
  TaskEdit e;
  e.kind = EditKind::kMove;
  e.step_id = step_id;
  e.index = new_index;
  return Apply(e);
}

Status TaskDraft::Register(int block, int frame) {
  TaskEdit e;
  e.kind = EditKind::kRegister;
  e.block = block;
  e.frame = frame;
  return Apply(e);
}

Status TaskDraft::UndoRegistration(int block) {
  TaskEdit e;
  e.kind = EditKind::kUndoRegistration;
  e.block = block;
  return Apply(e);
}

Status TaskDraft::Replay(const TaskDraft& origin, const std::vector<TaskEdit>& log, TaskDraft* out) {
  TaskDraft draft(origin.name_);
  draft.origin_ = origin.origin_;
  draft.current_ = origin.origin_;
  for (size_t i = 0; i < log.size(); ++i) {
    Status status = draft.Apply(log[i]);
    if (!status.ok()) {
      return Status::Error("edit " + std::to_string(i) + " does not replay: " + status.message());
    }
  }
  *out = std::move(draft);
  return Status::Ok();
}

Status TaskDraft::Replayed(size_t edit_count, TaskDraft* out) const {
  const size_t n = std::min(edit_count, log_.size());
  return Replay(*this, std::vector<TaskEdit>(log_.begin(), log_.begin() + n), out);
}

std::vector<int> TaskDraft::registered() const {
  std::set<int> ids;
  for (const Registration& r : current_.registrations) {
    if (!r.undone) ids.insert(r.block);
  }
  return std::vector<int>(ids.begin(), ids.end());
}

const TaskStep* TaskDraft::Find(int step_id) const {
  for (const TaskStep& s : current_.steps) {
    if (s.id == step_id) return &s;
  }
  return nullptr;
}

Status TaskDraft::Approve(ApprovedTask* task) const {
  ApprovedTask approved;
  approved.name = name_;
  approved.registered = registered();
  for (size_t i = 0; i < current_.steps.size(); ++i) {
    const TaskStep& s = current_.steps[i];
    if (s.review == ReviewState::kPending) {
      return Status::Error("step " + std::to_string(i + 1) + " (" + s.action.ToString() +
                           ", id " + std::to_string(s.id) + ") is still pending review");
    }
    if (s.review == ReviewState::kRejected) continue;
    approved.steps.push_back(s.action);
  }
  *task = std::move(approved);
  return Status::Ok();
}

}  // namespace heed
