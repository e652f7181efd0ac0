#include "engine/task/task_draft.h"

#include <algorithm>
#include <cstdint>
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
    case EditKind::kConfirmRegistration:
      return "confirm-registration";
    case EditKind::kRecognition:
      return "recognition";
    case EditKind::kUndo:
      return "undo";
    case EditKind::kRedo:
      return "redo";
  }
  return "unknown";
}

namespace {

// The recogniser's reading of a step: its action and evidence.
void SetReading(const RecognizedAction& a, TaskStep* step) {
  step->recognized_action = TaskAction{a.name, a.args};
  step->provenance.recognized = true;
  step->provenance.begin_frame = a.begin_frame;
  step->provenance.end_frame = a.end_frame;
  step->provenance.lead_frame = a.lead_frame;
  step->provenance.peak_confidence = a.peak_confidence;
  step->provenance.conf_ratio = a.conf_ratio;
  step->provenance.implied = a.implied;
  step->provenance.runner_up = a.runner_up;
  step->provenance.margin = a.margin;
}

// Frames two readings share, counting both ends; <= 0 when they are apart.
int FrameOverlap(const StepProvenance& p, const RecognizedAction& a) {
  return std::min(p.end_frame, a.end_frame) - std::max(p.begin_frame, a.begin_frame) + 1;
}

}  // namespace

TaskDraft::TaskDraft(std::string name) : name_(std::move(name)) {}

TaskDraft TaskDraft::FromRecognition(std::string name, const std::vector<RecognizedAction>& actions,
                                     const std::vector<RegistrationEvent>& registrations) {
  TaskDraft draft(std::move(name));
  State& s = draft.origin_;
  for (const RecognizedAction& a : actions) {
    TaskStep step;
    step.id = s.next_id++;
    SetReading(a, &step);
    step.action = step.recognized_action;
    s.steps.push_back(step);
  }
  for (const RegistrationEvent& r : registrations) {
    Registration reg;
    reg.block = r.block;
    reg.frame = r.frame;
    s.registrations.push_back(reg);
  }
  Reindex(&s);
  draft.current_ = s;
  return draft;
}

Status TaskDraft::ApplyToState(const TaskEdit& edit, State* state) const {
  auto find = [state](int id) -> int { return IndexOf(*state, id); };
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
        if (state->steps[i].provenance.recognized) state->deleted.push_back(state->steps[i]);
        state->steps.erase(state->steps.begin() + i);
        Reindex(state);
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
      Reindex(state);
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
      Reindex(state);
      return Status::Ok();
    }
    case EditKind::kRegister: {
      if (edit.block < 0)
        return Status::Error(what + "block id " + std::to_string(edit.block) + " is negative");
      for (const Registration& r : state->registrations) {
        if (r.block == edit.block && !r.undone) {
          return Status::Error(what + "block " + std::to_string(edit.block) + " is already registered");
        }
      }
      Registration reg;
      reg.block = edit.block;
      reg.frame = edit.frame;
      reg.by_teacher = true;
      state->registrations.push_back(reg);
      return Status::Ok();
    }
    case EditKind::kConfirmRegistration: {
      for (auto it = state->registrations.rbegin(); it != state->registrations.rend(); ++it) {
        if (it->block == edit.block && !it->undone) {
          it->confirmed = true;
          return Status::Ok();
        }
      }
      return Status::Error(what + "block " + std::to_string(edit.block) + " is not registered");
    }
    case EditKind::kRecognition: {
      for (size_t k = 0; k < edit.recognition.size(); ++k) {
        const RecognizedAction& a = edit.recognition[k];
        Status valid = ValidateAction(TaskAction{a.name, a.args});
        if (!valid.ok()) {
          return Status::Error(what + "action " + std::to_string(k) + ": " + valid.message());
        }
        if (a.end_frame < a.begin_frame) {
          return Status::Error(what + "action " + std::to_string(k) + " (" + a.ToString() +
                               ") ends at frame " + std::to_string(a.end_frame) + " before it begins at " +
                               std::to_string(a.begin_frame));
        }
      }
      MergeRecognition(edit.recognition, state);
      return Status::Ok();
    }
    case EditKind::kUndo:
    case EditKind::kRedo:
      // Apply routes these to Undo() / Redo(); they change no state alone.
      return Status::Error(what + "is not a state edit");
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

void TaskDraft::MergeRecognition(const std::vector<RecognizedAction>& actions, State* state) {
  // The deleted steps take part in the match after the live ones (their
  // indexes follow), so a reading the teacher deleted stays deleted.
  std::vector<TaskStep> steps = std::move(state->steps);
  const size_t live_count = steps.size();
  steps.insert(steps.end(), state->deleted.begin(), state->deleted.end());
  for (TaskStep& step : steps) {
    step.revised_from = TaskAction();
    step.added_by_revision = false;
  }
  // Pairs (step, new action) with the same actor and shared frames, the
  // largest overlap first; a tie goes to the same action, then to the
  // earlier pair, so the match does not depend on anything but the lists.
  struct Pair {
    int overlap;
    bool same;
    size_t step;
    size_t action;
  };
  std::vector<Pair> pairs;
  for (size_t i = 0; i < steps.size(); ++i) {
    const TaskStep& step = steps[i];
    if (!step.provenance.recognized || step.recognized_action.args.empty()) continue;
    for (size_t k = 0; k < actions.size(); ++k) {
      const RecognizedAction& a = actions[k];
      if (a.args.empty() || a.args[0] != step.recognized_action.args[0]) continue;
      const int overlap = FrameOverlap(step.provenance, a);
      if (overlap <= 0) continue;
      pairs.push_back(Pair{overlap, TaskAction{a.name, a.args} == step.recognized_action, i, k});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.overlap != y.overlap) return x.overlap > y.overlap;
    return x.same && !y.same;
  });
  const size_t kNone = static_cast<size_t>(-1);
  std::vector<size_t> action_of_step(steps.size(), kNone);
  std::vector<bool> action_taken(actions.size(), false);
  for (const Pair& p : pairs) {
    if (action_of_step[p.step] != kNone || action_taken[p.action]) continue;
    action_of_step[p.step] = p.action;
    action_taken[p.action] = true;
  }

  std::vector<TaskStep> kept;
  std::vector<TaskStep> deleted;
  for (size_t i = 0; i < steps.size(); ++i) {
    TaskStep step = steps[i];
    if (i >= live_count) {
      if (action_of_step[i] != kNone) SetReading(actions[action_of_step[i]], &step);
      deleted.push_back(step);
      continue;
    }
    const bool teacher = step.review != ReviewState::kPending || !step.provenance.recognized;
    if (action_of_step[i] == kNone) {
      // A reading the recogniser no longer makes goes unless the teacher
      // has taken a position on it.
      if (teacher) kept.push_back(step);
      continue;
    }
    const RecognizedAction& a = actions[action_of_step[i]];
    const TaskAction before = step.recognized_action;
    SetReading(a, &step);
    if (step.recognized_action != before) step.revised_from = before;
    if (!teacher) step.action = step.recognized_action;
    kept.push_back(step);
  }
  for (size_t k = 0; k < actions.size(); ++k) {
    if (action_taken[k]) continue;
    TaskStep step;
    step.id = state->next_id++;
    SetReading(actions[k], &step);
    step.action = step.recognized_action;
    step.added_by_revision = true;
    size_t at = kept.size();
    for (size_t i = 0; i < kept.size(); ++i) {
      if (kept[i].provenance.recognized && kept[i].provenance.begin_frame > actions[k].begin_frame) {
        at = i;
        break;
      }
    }
    kept.insert(kept.begin() + at, step);
  }
  state->steps = std::move(kept);
  state->deleted = std::move(deleted);
  Reindex(state);
}

void TaskDraft::Reindex(State* state) {
  state->index_of_id.clear();
  state->index_of_id.reserve(state->steps.size());
  for (size_t i = 0; i < state->steps.size(); ++i) state->index_of_id[state->steps[i].id] = i;
}

int TaskDraft::IndexOf(const State& state, int id) {
  const auto at = state.index_of_id.find(id);
  return at == state.index_of_id.end() ? -1 : static_cast<int>(at->second);
}

Status TaskDraft::Rebuild(const std::vector<TaskEdit>& log, State* out) const {
  State state = origin_;
  for (size_t i = 0; i < log.size(); ++i) {
    Status status = ApplyToState(log[i], &state);
    if (!status.ok()) {
      return Status::Error("edit " + std::to_string(i) + " does not replay: " + status.message());
    }
  }
  *out = std::move(state);
  return Status::Ok();
}

Status TaskDraft::Apply(const TaskEdit& edit) {
  if (edit.kind == EditKind::kUndo) return Undo();
  if (edit.kind == EditKind::kRedo) return Redo();
  // Confirm, reject and relabel change one step, and ApplyToState checks
  // everything before it changes it: applied in place. (A copy of the whole
  // draft per edit made approving n steps quadratic: `heed export` of
  // 16,000 actions took 17 s.) Every other edit is applied to a copy, so a
  // failure leaves the draft as it was.
  if (edit.kind == EditKind::kConfirm || edit.kind == EditKind::kReject || edit.kind == EditKind::kRelabel) {
    Status status = ApplyToState(edit, &current_);
    if (!status.ok()) return status;
    log_.push_back(edit);
    redo_.clear();
    return Status::Ok();
  }
  State next = current_;
  Status status = ApplyToState(edit, &next);
  if (!status.ok()) return status;
  current_ = std::move(next);
  log_.push_back(edit);
  redo_.clear();
  return Status::Ok();
}

Status TaskDraft::Undo() {
  if (log_.empty()) return Status::Error("undo: there is no edit to undo");
  std::vector<TaskEdit> shorter(log_.begin(), log_.end() - 1);
  State state;
  // Every prefix of a log that applied applies again (edits are
  // deterministic), so this fails only on a broken invariant.
  Status status = Rebuild(shorter, &state);
  if (!status.ok()) return Status::Error("undo: " + status.message());
  redo_.push_back(log_.back());
  log_ = std::move(shorter);
  current_ = std::move(state);
  return Status::Ok();
}

Status TaskDraft::Redo() {
  if (redo_.empty()) return Status::Error("redo: there is no undone edit to redo");
  State next = current_;
  Status status = ApplyToState(redo_.back(), &next);
  if (!status.ok()) return Status::Error("redo: " + status.message());
  current_ = std::move(next);
  log_.push_back(redo_.back());
  redo_.pop_back();
  return Status::Ok();
}

Status TaskDraft::UpdateRecognition(const std::vector<RecognizedAction>& actions) {
  TaskEdit e;
  e.kind = EditKind::kRecognition;
  e.recognition = actions;
  return Apply(e);
}

Status TaskDraft::ConfirmRegistration(int block) {
  TaskEdit e;
  e.kind = EditKind::kConfirmRegistration;
  e.block = block;
  return Apply(e);
}

void TaskDraft::RegistrationCorrections(std::vector<int>* removed,
                                        std::vector<RegistrationEvent>* added) const {
  removed->clear();
  added->clear();
  std::set<int> gone;
  for (const Registration& r : current_.registrations) {
    if (!r.by_teacher && r.undone) gone.insert(r.block);
  }
  for (const Registration& r : current_.registrations) {
    if (!r.by_teacher && !r.undone) gone.erase(r.block);
    if (r.by_teacher && !r.undone) added->push_back(RegistrationEvent{r.block, r.frame, 0.0});
  }
  removed->assign(gone.begin(), gone.end());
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
  const int i = IndexOf(current_, step_id);
  return i < 0 ? nullptr : &current_.steps[i];
}

Status TaskDraft::Approve(ApprovedTask* task) const {
  ApprovedTask approved;
  approved.name = name_;
  approved.registered = registered();
  for (size_t i = 0; i < current_.steps.size(); ++i) {
    const TaskStep& s = current_.steps[i];
    if (s.review == ReviewState::kPending) {
      return Status::Error("step " + std::to_string(i + 1) + " (" + s.action.ToString() + ", id " +
                           std::to_string(s.id) + ") is still pending review");
    }
    if (s.review == ReviewState::kRejected) continue;
    approved.steps.push_back(s.action);
  }
  *task = std::move(approved);
  return Status::Ok();
}

namespace {

// Readers of one key that say which key is at fault and why.
Status ReadInt(const nlohmann::json& j, const char* key, const std::string& where, bool required, int* out) {
  auto it = j.find(key);
  if (it == j.end()) {
    return required ? Status::Error(where + ": " + key + ": missing") : Status::Ok();
  }
  if (!it->is_number_integer()) return Status::Error(where + ": " + key + ": expected an integer");
  const int64_t v = it->get<int64_t>();
  if (v < INT32_MIN || v > INT32_MAX) return Status::Error(where + ": " + key + ": out of range");
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status ReadDouble(const nlohmann::json& j, const char* key, const std::string& where, double* out) {
  auto it = j.find(key);
  if (it == j.end()) return Status::Ok();
  if (!it->is_number()) return Status::Error(where + ": " + key + ": expected a number");
  *out = it->get<double>();
  return Status::Ok();
}

Status ReadBool(const nlohmann::json& j, const char* key, const std::string& where, bool* out) {
  auto it = j.find(key);
  if (it == j.end()) return Status::Ok();
  if (!it->is_boolean()) return Status::Error(where + ": " + key + ": expected true or false");
  *out = it->get<bool>();
  return Status::Ok();
}

Status ReadString(const nlohmann::json& j, const char* key, const std::string& where, bool required,
                  std::string* out) {
  auto it = j.find(key);
  if (it == j.end()) {
    return required ? Status::Error(where + ": " + key + ": missing") : Status::Ok();
  }
  if (!it->is_string()) return Status::Error(where + ": " + key + ": expected a string");
  *out = it->get<std::string>();
  return Status::Ok();
}

Status ReadArgs(const nlohmann::json& j, const std::string& key_path, const std::string& where,
                std::vector<int>* out) {
  auto it = j.find("args");
  if (it == j.end()) return Status::Error(where + ": " + key_path + ": missing");
  if (!it->is_array()) {
    return Status::Error(where + ": " + key_path + ": expected an array of block ids");
  }
  std::vector<int> args;
  for (const nlohmann::json& v : *it) {
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > INT32_MAX) {
      return Status::Error(where + ": " + key_path + ": expected an array of block ids, got " + v.dump());
    }
    args.push_back(v.get<int>());
  }
  *out = std::move(args);
  return Status::Ok();
}

// Runs readers in order and stops at the first failure.
template <typename... Steps>
Status All(Steps... steps) {
  Status result;
  ((result.ok() ? (void)(result = steps()) : (void)0), ...);
  return result;
}

}  // namespace

Status RecognizedActionFromJson(const nlohmann::json& j, const std::string& where, RecognizedAction* action) {
  if (!j.is_object()) return Status::Error(where + ": expected an object, got " + j.dump());
  RecognizedAction a;
  Status status = All([&] { return ReadString(j, "name", where, true, &a.name); },
                      [&] { return ReadArgs(j, "args", where, &a.args); },
                      [&] { return ReadInt(j, "begin", where, false, &a.begin_frame); },
                      [&] { return ReadInt(j, "end", where, false, &a.end_frame); },
                      [&] { return ReadInt(j, "lead", where, false, &a.lead_frame); },
                      [&] { return ReadDouble(j, "confidence", where, &a.peak_confidence); },
                      [&] { return ReadDouble(j, "conf_ratio", where, &a.conf_ratio); },
                      [&] { return ReadBool(j, "implied", where, &a.implied); },
                      [&] { return ReadString(j, "runner_up", where, false, &a.runner_up); },
                      [&] { return ReadDouble(j, "margin", where, &a.margin); });
  if (!status.ok()) return status;
  Status valid = ValidateAction(TaskAction{a.name, a.args});
  if (!valid.ok()) return Status::Error(where + ": name: " + valid.message());
  *action = std::move(a);
  return Status::Ok();
}

nlohmann::json TaskEditToJson(const TaskEdit& e) {
  nlohmann::json j = {{"kind", EditKindName(e.kind)},
                      {"step", e.step_id},
                      {"index", e.index},
                      {"action", {{"name", e.action.name}, {"args", e.action.args}}},
                      {"block", e.block},
                      {"frame", e.frame}};
  if (e.kind == EditKind::kRecognition) {
    j["recognition"] = nlohmann::json::array();
    for (const RecognizedAction& a : e.recognition) j["recognition"].push_back(RecognizedActionToJson(a));
  }
  return j;
}

Status TaskEditFromJson(const nlohmann::json& j, const std::string& where, TaskEdit* edit) {
  if (!j.is_object()) return Status::Error(where + ": expected an edit object, got " + j.dump());
  std::string kind_name;
  Status status = ReadString(j, "kind", where, true, &kind_name);
  if (!status.ok()) return status;
  static const EditKind kKinds[] = {EditKind::kConfirm,
                                    EditKind::kReject,
                                    EditKind::kRelabel,
                                    EditKind::kInsert,
                                    EditKind::kDelete,
                                    EditKind::kMove,
                                    EditKind::kRegister,
                                    EditKind::kUndoRegistration,
                                    EditKind::kConfirmRegistration,
                                    EditKind::kRecognition,
                                    EditKind::kUndo,
                                    EditKind::kRedo};
  TaskEdit e;
  bool known = false;
  for (EditKind k : kKinds) {
    if (kind_name == EditKindName(k)) {
      e.kind = k;
      known = true;
    }
  }
  if (!known) return Status::Error(where + ": kind: unknown edit kind \"" + kind_name + "\"");

  // The keys each kind needs are required; the others are read when
  // present so a round trip keeps every field.
  const EditKind k = e.kind;
  const bool needs_step = k == EditKind::kConfirm || k == EditKind::kReject || k == EditKind::kRelabel ||
                          k == EditKind::kDelete || k == EditKind::kMove;
  const bool needs_index = k == EditKind::kInsert || k == EditKind::kMove;
  const bool needs_action = k == EditKind::kRelabel || k == EditKind::kInsert;
  const bool needs_block =
      k == EditKind::kRegister || k == EditKind::kUndoRegistration || k == EditKind::kConfirmRegistration;
  status = All([&] { return ReadInt(j, "step", where, needs_step, &e.step_id); },
               [&] { return ReadInt(j, "index", where, needs_index, &e.index); },
               [&] { return ReadInt(j, "block", where, needs_block, &e.block); },
               [&] { return ReadInt(j, "frame", where, false, &e.frame); });
  if (!status.ok()) return status;

  auto action = j.find("action");
  if (action == j.end()) {
    if (needs_action) return Status::Error(where + ": action: missing");
  } else {
    if (!action->is_object()) return Status::Error(where + ": action: expected an object");
    status =
        All([&] { return ReadString(*action, "name", where + ": action", needs_action, &e.action.name); },
            [&] { return ReadArgs(*action, "action.args", where, &e.action.args); });
    if (!status.ok()) return status;
    if (needs_action) {
      Status valid = ValidateAction(e.action);
      if (!valid.ok()) return Status::Error(where + ": action: " + valid.message());
    }
  }

  auto recognition = j.find("recognition");
  if (k == EditKind::kRecognition) {
    if (recognition == j.end()) return Status::Error(where + ": recognition: missing");
    if (!recognition->is_array()) {
      return Status::Error(where + ": recognition: expected an array of actions");
    }
    for (size_t i = 0; i < recognition->size(); ++i) {
      RecognizedAction a;
      status =
          RecognizedActionFromJson((*recognition)[i], where + ": recognition[" + std::to_string(i) + "]", &a);
      if (!status.ok()) return status;
      e.recognition.push_back(std::move(a));
    }
  }
  *edit = std::move(e);
  return Status::Ok();
}

}  // namespace heed
