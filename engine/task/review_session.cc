#include "engine/task/review_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace heed {

namespace {

TaskEdit MakeEdit(EditKind kind) {
  TaskEdit e;
  e.kind = kind;
  return e;
}

ReviewStatus Error(ReviewCode code, std::string message) { return ReviewStatus{code, std::move(message)}; }

ReviewResult Failed(ReviewCode code, std::string message) {
  ReviewResult r;
  r.status = Error(code, std::move(message));
  return r;
}

bool ChangesRegistrations(const TaskEdit& e) {
  return e.kind == EditKind::kRegister || e.kind == EditKind::kUndoRegistration;
}

// The recognised script of a draft's recognised steps, in the paper's
// notation, as the recogniser last read them.
std::string RecognizedScript(const TaskDraft& draft) {
  std::string s;
  for (const TaskStep& step : draft.steps()) {
    if (!step.provenance.recognized) continue;
    s += (s.empty() ? "" : " ") + step.recognized_action.ToString();
  }
  return s.empty() ? "(no actions)" : s;
}

std::string Script(const std::vector<RecognizedAction>& actions) {
  std::string s;
  for (const auto& a : actions) s += (s.empty() ? "" : " ") + a.ToString();
  return s.empty() ? "(no actions)" : s;
}

std::string Fixed1(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

}  // namespace

const char* ReviewCodeName(ReviewCode code) {
  switch (code) {
    case ReviewCode::kOk:
      return "ok";
    case ReviewCode::kNotReviewing:
      return "not-reviewing";
    case ReviewCode::kRefused:
      return "refused";
    case ReviewCode::kNothingToUndo:
      return "nothing-to-undo";
    case ReviewCode::kNothingToRedo:
      return "nothing-to-redo";
    case ReviewCode::kNotKept:
      return "not-kept";
    case ReviewCode::kNotRedecided:
      return "not-redecided";
    case ReviewCode::kNoSuchQuestion:
      return "no-such-question";
    case ReviewCode::kAnswered:
      return "answered";
    case ReviewCode::kNeedsAttention:
      return "needs-attention";
    case ReviewCode::kNothingPending:
      return "nothing-pending";
    case ReviewCode::kNotOpened:
      return "not-opened";
  }
  return "unknown";
}

const char* AttentionReasonName(AttentionReason reason) {
  switch (reason) {
    case AttentionReason::kQuestion:
      return "question";
    case AttentionReason::kSmallMargin:
      return "small margin";
    case AttentionReason::kRuleTie:
      return "tie settled by a rule";
  }
  return "unknown";
}

bool AttentionOptions::Check(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(small_margin_fraction >= 0 && small_margin_fraction <= 1)) {
    return fail("AttentionOptions.small_margin_fraction must be in [0, 1]");
  }
  if (!(tie_margin >= 0)) return fail("AttentionOptions.tie_margin must be >= 0");
  return true;
}

ReviewSession::ReviewSession(AttentionOptions options) : options_(options) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument(error);
}

ReviewSession::~ReviewSession() = default;

void ReviewSession::Notify(const ReviewChange& change) const {
  if (observer_) observer_(change);
}

ReviewResult ReviewSession::NotReviewing() const {
  return Failed(ReviewCode::kNotReviewing, "the review has not begun yet");
}

void ReviewSession::HistoryFromDraft() {
  done_.clear();
  undone_.clear();
  const auto step_of = [](const TaskEdit& e) {
    HistoryStep step;
    step.text = std::string("journalled ") + EditKindName(e.kind);
    step.edits = 1;
    step.registrations = ChangesRegistrations(e);
    return step;
  };
  for (const TaskEdit& e : draft_.edit_log()) done_.push_back(step_of(e));
  for (const TaskEdit& e : draft_.redo_stack()) undone_.push_back(step_of(e));
}

void ReviewSession::Begin(TaskDraft draft) { BeginWith(std::move(draft), nullptr); }

void ReviewSession::BeginWith(TaskDraft draft, std::unique_ptr<ReviewFolder> folder) {
  sinks_.clear();
  folder_ = std::move(folder);
  questions_.clear();
  draft_ = std::move(draft);
  reviewing_ = true;
  HistoryFromDraft();
  ReviewChange change;
  change.began = true;
  change.registrations = true;
  Notify(change);
}

ReviewResult ReviewSession::Create(const std::string& dir, const ReviewInfo& info,
                                   const nlohmann::json& recognition) {
  auto folder = std::make_unique<ReviewFolder>();
  TaskDraft draft;
  const Status created = ReviewFolder::Create(dir, info, recognition, folder.get(), &draft);
  if (!created.ok()) return Failed(ReviewCode::kNotOpened, created.message());
  BeginWith(std::move(draft), std::move(folder));
  ReviewResult r;
  r.status.message = "review kept in " + dir;
  r.change.began = true;
  return r;
}

ReviewResult ReviewSession::Open(const std::string& dir) {
  auto folder = std::make_unique<ReviewFolder>();
  TaskDraft draft;
  const Status opened = ReviewFolder::Open(dir, folder.get(), &draft);
  if (!opened.ok()) return Failed(ReviewCode::kNotOpened, opened.message());
  BeginWith(std::move(draft), std::move(folder));
  ReviewResult r;
  r.status.message =
      "review " + dir + " reopened with " + std::to_string(folder_->journal_lines()) + " edits";
  r.change.began = true;
  return r;
}

ReviewResult ReviewSession::Restore(const std::string& dir, const ReviewInfo& info,
                                    const nlohmann::json& origin, const std::vector<TaskEdit>& edits,
                                    const std::function<std::string(size_t)>& where) {
  auto folder = std::make_unique<ReviewFolder>();
  TaskDraft draft;
  const Status created = ReviewFolder::Create(dir, info, origin, folder.get(), &draft);
  if (!created.ok()) return Failed(ReviewCode::kNotOpened, created.message());
  // The log replayed in order, undo and redo included, so the draft is
  // where the teacher left it; each edit journalled in the new folder.
  ReviewStatus replayed;
  for (size_t i = 0; i < edits.size(); ++i) {
    const Status st = folder->Apply(edits[i], &draft);
    if (!st.ok()) {
      replayed = Error(ReviewCode::kNotOpened,
                       (where ? where(i) : "edit " + std::to_string(i + 1)) + ": " + st.message());
      break;
    }
  }
  BeginWith(std::move(draft), std::move(folder));
  ReviewResult r;
  r.status = replayed.ok()
                 ? ReviewStatus{ReviewCode::kOk, "restored with " + std::to_string(edits.size()) + " edits"}
                 : replayed;
  r.change.began = true;
  return r;
}

void ReviewSession::End() {
  sinks_.clear();
  folder_.reset();
  questions_.clear();
  draft_ = TaskDraft();
  reviewing_ = false;
  done_.clear();
  undone_.clear();
  ReviewChange change;
  change.began = true;
  change.registrations = true;
  Notify(change);
}

void ReviewSession::AddSink(std::unique_ptr<ReviewSink> sink) {
  if (reviewing_ && sink) sinks_.push_back(std::move(sink));
}

void ReviewSession::SetQuestions(const std::vector<Question>& questions) {
  questions_.clear();
  const auto& steps = draft_.steps();
  for (const Question& q : questions) {
    AskedQuestion asked;
    asked.question = q;
    if (reviewing_ && q.step >= 0 && q.step < static_cast<int>(steps.size()))
      asked.step_id = steps[q.step].id;
    questions_.push_back(asked);
  }
  ReviewChange change;
  change.questions = true;
  Notify(change);
}

int ReviewSession::open_questions() const {
  return static_cast<int>(std::count_if(questions_.begin(), questions_.end(),
                                        [](const AskedQuestion& q) { return !q.answered; }));
}

std::string ReviewSession::undo_text() const { return done_.empty() ? std::string() : done_.back().text; }
std::string ReviewSession::redo_text() const { return undone_.empty() ? std::string() : undone_.back().text; }

ReviewStatus ReviewSession::Keep(const std::vector<TaskEdit>& edits) {
  std::vector<ReviewSink*> all;
  if (folder_) all.push_back(folder_.get());
  for (const auto& s : sinks_) all.push_back(s.get());
  for (size_t prepared = 0; prepared < all.size(); ++prepared) {
    const Status st = all[prepared]->Prepare(edits);
    if (!st.ok()) {
      for (size_t j = 0; j < prepared; ++j) all[j]->Abort();
      return Error(ReviewCode::kNotKept, "the edit is not made, it cannot be kept: " + st.message());
    }
  }
  // The last first: a session's log, whose commit can fail, before the
  // folder, whose lines are already flushed and can still be cut.
  for (size_t k = all.size(); k-- > 0;) {
    const Status st = all[k]->Commit();
    if (!st.ok()) {
      for (size_t j = 0; j < k; ++j) all[j]->Abort();
      return Error(ReviewCode::kNotKept, "the edit is not made, it cannot be kept: " + st.message());
    }
  }
  return ReviewStatus{};
}

ReviewResult ReviewSession::Apply(const std::string& text, const std::vector<TaskEdit>& edits,
                                  bool redecide) {
  return ApplyStep(text, edits, redecide, -1);
}

ReviewResult ReviewSession::ApplyStep(const std::string& text, const std::vector<TaskEdit>& edits,
                                      bool redecide, int question) {
  if (!reviewing_) return NotReviewing();
  TaskDraft trial = draft_;
  ReviewChange change;
  for (const TaskEdit& e : edits) {
    const Status st = trial.Apply(e);
    if (!st.ok()) return Failed(ReviewCode::kRefused, st.message());
    change.registrations = change.registrations || ChangesRegistrations(e);
    if (e.kind == EditKind::kInsert) {
      if (e.index >= 0 && e.index < static_cast<int>(trial.steps().size())) {
        change.step_ids.push_back(trial.steps()[e.index].id);
      }
    } else if (e.step_id >= 0) {
      change.step_ids.push_back(e.step_id);
    }
  }
  std::vector<TaskEdit> all = edits;
  ReviewStatus redecided;
  if (redecide && recognizer_) {
    std::vector<int> removed;
    std::vector<RegistrationEvent> added;
    trial.RegistrationCorrections(&removed, &added);
    std::vector<RecognizedAction> actions;
    const Status st = recognizer_(removed, added, &actions);
    if (st.ok()) {
      TaskEdit e = MakeEdit(EditKind::kRecognition);
      e.recognition = std::move(actions);
      const Status merged = trial.Apply(e);
      if (merged.ok()) {
        change.recognized_before = RecognizedScript(draft_);
        change.recognized_after = Script(e.recognition);
        all.push_back(std::move(e));
      } else {
        redecided = Error(ReviewCode::kNotRedecided, merged.message());
      }
    } else {
      redecided = Error(ReviewCode::kNotRedecided, st.message());
    }
  }
  ReviewResult r;
  if (all.empty()) {
    r.status.message = text;
    return r;
  }
  const ReviewStatus kept = Keep(all);
  if (!kept.ok()) return ReviewResult{kept, {}};
  draft_ = std::move(trial);
  undone_.clear();
  HistoryStep step;
  step.text = text;
  step.edits = static_cast<int>(all.size());
  step.registrations = change.registrations;
  step.question = question;
  done_.push_back(step);
  change.edits = step.edits;
  if (question >= 0) {
    questions_[question].answered = true;
    change.questions = true;
  }
  r.status = redecided.ok() ? ReviewStatus{ReviewCode::kOk, text} : redecided;
  r.change = change;
  Notify(change);
  return r;
}

ReviewResult ReviewSession::Walk(EditKind kind) {
  if (!reviewing_) return NotReviewing();
  const bool undo = kind == EditKind::kUndo;
  std::vector<HistoryStep>& from = undo ? done_ : undone_;
  std::vector<HistoryStep>& to = undo ? undone_ : done_;
  if (from.empty()) {
    return undo ? Failed(ReviewCode::kNothingToUndo, "there is nothing to undo")
                : Failed(ReviewCode::kNothingToRedo, "there is nothing to redo");
  }
  const HistoryStep step = from.back();
  const std::vector<TaskEdit> edits(step.edits, MakeEdit(kind));
  TaskDraft trial = draft_;
  for (const TaskEdit& e : edits) {
    const Status st = trial.Apply(e);
    if (!st.ok()) return Failed(ReviewCode::kRefused, st.message());
  }
  const ReviewStatus kept = Keep(edits);
  if (!kept.ok()) return ReviewResult{kept, {}};
  draft_ = std::move(trial);
  from.pop_back();
  to.push_back(step);
  ReviewResult r;
  r.status.message = (undo ? "Undo: " : "Redo: ") + step.text;
  r.change.edits = step.edits;
  r.change.registrations = step.registrations;
  if (step.question >= 0 && step.question < static_cast<int>(questions_.size())) {
    questions_[step.question].answered = !undo;
    r.change.questions = true;
  }
  Notify(r.change);
  return r;
}

ReviewResult ReviewSession::Undo() { return Walk(EditKind::kUndo); }
ReviewResult ReviewSession::Redo() { return Walk(EditKind::kRedo); }

ReviewResult ReviewSession::Answer(int index, int reading) {
  if (!reviewing_) return NotReviewing();
  if (index < 0 || index >= static_cast<int>(questions_.size())) {
    return Failed(ReviewCode::kNoSuchQuestion, "there is no question " + std::to_string(index + 1));
  }
  AskedQuestion& asked = questions_[index];
  const Question& q = asked.question;
  if (reading < 0 || reading >= static_cast<int>(q.readings.size())) {
    return Failed(ReviewCode::kNoSuchQuestion,
                  "question " + std::to_string(index + 1) + " has no reading " + std::to_string(reading + 1));
  }
  if (asked.answered) return Failed(ReviewCode::kAnswered, "that question is answered already");
  const std::string& answer = q.readings[reading];
  std::vector<TaskEdit> edits;
  const TaskStep* step = draft_.Find(asked.step_id);
  // A reading that is an action of its own goes in where the question's
  // motion was, after the steps that began before it.
  auto insert_reading = [&]() -> Status {
    TaskEdit e = MakeEdit(EditKind::kInsert);
    if (Status s = ParseAction(answer, &e.action); !s.ok()) return s;
    const auto& steps = draft_.steps();
    e.index = 0;
    for (size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].provenance.recognized && steps[i].provenance.begin_frame <= q.begin_frame) {
        e.index = static_cast<int>(i + 1);
      }
    }
    edits.push_back(e);
    return Status::Ok();
  };
  if (q.kind == "bump") {
    // Not a bump after all: the action it would have made goes in.
    if (reading > 0) {
      if (Status s = insert_reading(); !s.ok()) return Failed(ReviewCode::kRefused, s.message());
    }
  } else if (q.kind == "relevance") {
    if (answer == "not relevant") {
      for (const TaskStep& s : draft_.steps()) {
        const auto& args = s.action.args;
        if (s.review != ReviewState::kRejected &&
            std::find(args.begin(), args.end(), q.block) != args.end()) {
          TaskEdit e = MakeEdit(EditKind::kReject);
          e.step_id = s.id;
          edits.push_back(e);
        }
      }
    } else if (step) {
      TaskEdit e = MakeEdit(EditKind::kConfirm);
      e.step_id = step->id;
      edits.push_back(e);
    }
  } else if (asked.step_id < 0) {
    // A question about motion with no step of its own (a set-down beside a
    // block with no place after it): the first reading keeps the task as it
    // is, another that is an action is inserted.
    if (reading > 0 && answer != "none") {
      if (Status s = insert_reading(); !s.ok()) return Failed(ReviewCode::kRefused, s.message());
    }
  } else {
    if (!step)
      return Failed(ReviewCode::kRefused, "the step this question is about is no longer in the task");
    TaskEdit e = MakeEdit(reading == 0       ? EditKind::kConfirm
                          : answer == "none" ? EditKind::kReject
                                             : EditKind::kRelabel);
    e.step_id = step->id;
    if (e.kind == EditKind::kRelabel) {
      if (Status s = ParseAction(answer, &e.action); !s.ok())
        return Failed(ReviewCode::kRefused, s.message());
    }
    edits.push_back(e);
  }
  const std::string text = "Answer: " + answer;
  if (edits.empty()) {
    // An answer that agrees with the draft as it is: nothing to undo.
    asked.answered = true;
    ReviewResult r;
    r.status.message = text;
    r.change.questions = true;
    Notify(r.change);
    return r;
  }
  return ApplyStep(text, edits, false, index);
}

ReviewResult ReviewSession::ApplyRecognition(const std::vector<RecognizedAction>& actions) {
  if (!reviewing_) return NotReviewing();
  TaskEdit e = MakeEdit(EditKind::kRecognition);
  e.recognition = actions;
  const std::string before = RecognizedScript(draft_);
  ReviewResult r = Apply("Re-decide the task", {e}, false);
  if (r.ok()) {
    r.change.recognized_before = before;
    r.change.recognized_after = Script(actions);
  }
  return r;
}

ReviewResult ReviewSession::Redecide() {
  if (!reviewing_) return NotReviewing();
  if (!recognizer_)
    return Failed(ReviewCode::kNotRedecided, "no recorded demonstration to decide the task from");
  std::vector<int> removed;
  std::vector<RegistrationEvent> added;
  draft_.RegistrationCorrections(&removed, &added);
  std::vector<RecognizedAction> actions;
  const Status st = recognizer_(removed, added, &actions);
  if (!st.ok()) return Failed(ReviewCode::kNotRedecided, st.message());
  return ApplyRecognition(actions);
}

std::vector<Attention> ReviewSession::NeedingAttention() const {
  std::vector<Attention> out;
  if (!reviewing_) return out;
  std::vector<int> asked_steps;
  for (size_t i = 0; i < questions_.size(); ++i) {
    const AskedQuestion& a = questions_[i];
    if (a.answered) continue;
    const TaskStep* step = draft_.Find(a.step_id);
    // A question about a step the teacher has reviewed another way (or
    // deleted) is settled; one about a block, not a step, stays open.
    if (a.step_id >= 0 && (!step || step->review != ReviewState::kPending)) continue;
    Attention at;
    at.reason = AttentionReason::kQuestion;
    at.step_id = step ? step->id : -1;
    at.question = static_cast<int>(i);
    at.frame = a.question.begin_frame;
    at.why = a.question.kind + ": " + a.question.why;
    out.push_back(at);
    if (step) asked_steps.push_back(step->id);
  }
  for (const TaskStep& s : draft_.steps()) {
    if (s.review != ReviewState::kPending || !s.provenance.recognized || s.provenance.implied) continue;
    if (s.provenance.runner_up.empty()) continue;
    if (std::find(asked_steps.begin(), asked_steps.end(), s.id) != asked_steps.end()) continue;
    const double margin = s.provenance.margin;
    const bool place = s.action.name.rfind("place", 0) == 0;
    Attention at;
    at.step_id = s.id;
    at.frame = s.provenance.begin_frame;
    at.why = (margin >= 0 ? "+" : "") + Fixed1(margin) + " over " + s.provenance.runner_up;
    if (place && std::abs(margin) <= options_.tie_margin) {
      at.reason = AttentionReason::kRuleTie;
      at.why += " (a tie: eq. (3)'s rule chose, not the evidence)";
    } else if (margin < options_.small_margin_fraction * std::max(s.provenance.peak_confidence, 1e-9)) {
      at.reason = AttentionReason::kSmallMargin;
      at.why += " at confidence " + Fixed1(s.provenance.peak_confidence);
    } else {
      continue;
    }
    out.push_back(at);
  }
  return out;
}

bool ReviewSession::NextNeedingAttention(int after_step_id, Attention* next) const {
  const std::vector<Attention> all = NeedingAttention();
  if (all.empty()) return false;
  size_t at = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    if (after_step_id >= 0 && all[i].step_id == after_step_id) {
      at = (i + 1) % all.size();
      break;
    }
  }
  *next = all[at];
  return true;
}

ReviewResult ReviewSession::ConfirmRemaining() {
  if (!reviewing_) return NotReviewing();
  const std::vector<Attention> attention = NeedingAttention();
  if (!attention.empty()) {
    const Attention& first = attention.front();
    int row = -1;
    const auto& steps = draft_.steps();
    for (size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].id == first.step_id) row = static_cast<int>(i);
    }
    return Failed(ReviewCode::kNeedsAttention,
                  std::to_string(attention.size()) + (attention.size() == 1 ? " step needs" : " steps need") +
                      " a look first" + (row >= 0 ? ": step " + std::to_string(row + 1) : std::string()) +
                      " (" + AttentionReasonName(first.reason) + ", " + first.why + ")");
  }
  std::vector<TaskEdit> edits;
  for (const TaskStep& s : draft_.steps()) {
    if (s.review != ReviewState::kPending) continue;
    TaskEdit e = MakeEdit(EditKind::kConfirm);
    e.step_id = s.id;
    edits.push_back(e);
  }
  if (edits.empty()) return Failed(ReviewCode::kNothingPending, "no step is pending");
  return Apply(
      "Confirm the remaining " + std::to_string(edits.size()) + (edits.size() == 1 ? " step" : " steps"),
      edits, false);
}

}  // namespace heed
