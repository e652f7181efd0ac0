#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/status.h"
#include "engine/hammer/questions.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/task/review_folder.h"
#include "engine/task/review_sink.h"
#include "engine/task/task_draft.h"

namespace heed {

// What a review operation came to. kOk is the only success; every other
// code comes with a message a person can act on, saying what and where.
enum class ReviewCode {
  kOk,
  kNotReviewing,  // no review has begun (the demonstration is not recognised yet)
  kRefused,       // the edit does not apply to the draft (unknown step, bad action, ...)
  kNothingToUndo,
  kNothingToRedo,
  kNotKept,         // a sink could not keep the edit: nothing changed anywhere
  kNotRedecided,    // the recogniser could not decide the task again (see Apply)
  kNoSuchQuestion,  // a question or reading index out of range
  kAnswered,        // the question is answered already
  kNeedsAttention,  // ConfirmRemaining while a step still needs a look
  kNothingPending,  // ConfirmRemaining with no pending step
  kNotOpened,       // a review folder or a session's review that cannot be read or made
};

// "ok", "not-reviewing", "refused", ... for logs and tests.
const char* ReviewCodeName(ReviewCode code);

struct ReviewStatus {
  ReviewCode code = ReviewCode::kOk;
  std::string message;  // what happened, for a person; set for kOk too ("Confirm moveUp(1)")
  bool ok() const { return code == ReviewCode::kOk; }
};

// What an operation changed, so a view redraws only that and says it.
struct ReviewChange {
  // Edits applied to the draft, undo and redo edits included: each one a
  // line in every sink. 0 when nothing changed.
  int edits = 0;
  // The draft is a new one (begun, opened, restored, ended).
  bool began = false;
  // The teacher's registration corrections changed (a registration
  // removed or added, or such an edit undone or redone).
  bool registrations = false;
  // A question was answered, or an answer undone or redone.
  bool questions = false;
  // The steps the operation named (confirmed, relabelled, inserted, ...):
  // where a view puts its selection next. May be empty.
  std::vector<int> step_ids;
  // A re-decision: the recognised script before and after, in the paper's
  // notation ("moveUp(1) placeLeftOf(1,3)"; "(no actions)" when empty).
  std::string recognized_before;
  std::string recognized_after;
};

struct ReviewResult {
  ReviewStatus status;
  ReviewChange change;
  bool ok() const { return status.ok(); }
};

// Why a step wants the teacher's look before the rest is confirmed in one
// go, in the order ReviewSession::NeedingAttention lists them.
enum class AttentionReason {
  kQuestion,     // the recogniser asked about it (engine/hammer/questions.h)
  kSmallMargin,  // its model led the runner-up by little (but not so little that it asked)
  kRuleTie,      // a place whose runner-up read as high: settled by a rule of Fig. 5(d), not evidence
};

// "question", "small margin", "tie settled by a rule".
const char* AttentionReasonName(AttentionReason reason);

struct Attention {
  AttentionReason reason = AttentionReason::kQuestion;
  int step_id = -1;   // the pending step, or -1 (a question about a block, not a step)
  int question = -1;  // index into questions() for kQuestion, else -1
  int frame = -1;     // where to look: the step's or question's first frame
  std::string why;    // for the teacher ("+0.0 over placeLeftOf(1,3)")
};

// Which steps need a look (NeedingAttention); each field names its band.
struct AttentionOptions {
  // A recognised step whose lead over its runner-up is under this fraction
  // of its own peak confidence (eq. 2) is looked at. Twice the questions'
  // own bands (QuestionOptions::move_margin_fraction and
  // place_margin_fraction, 0.25): the questions ask below a quarter, the
  // review points at what is under a half (default 0.5).
  double small_margin_fraction = 0.5;
  // A place step whose lead is at most this (confidence units of eq. 2)
  // read as high as its runner-up: what decided it was eq. (3)'s
  // tie-break (a registered reference, relevance, nearness or the block
  // ids), shown as "+0.0 over ...". The panel prints margins to 0.1, so
  // below 0.05 is what shows as zero (default 0.05).
  double tie_margin = 0.05;
  bool Check(std::string* error) const;
};

// One review of a recognised demonstration, without Qt (issue 21): the
// draft, the one history of undo steps over it, the questions asked, and
// the sinks every edit is kept in (the review folder, a session's edit
// log), all or none. Each operation returns a ReviewResult: a status with
// a code and a message, and what changed. The panel and the window show it
// and forward the teacher's clicks; they never touch a journal.
//
// An undo step is one or more edits (an answer that rejects every step of
// a block, a registration and the re-decision it causes, confirming the
// remaining steps); undoing it journals one kUndo edit per edit, so the
// draft's own Undo walks back exactly those. A reopened review has one undo
// step per journalled edit (the journal keeps edits, not their grouping).
class ReviewSession {
 public:
  // LIVE's RecognizeAgain over the recorded frames with the current
  // parameters and these registration corrections
  // (TaskDraft::RegistrationCorrections): the new reading, or a status
  // saying why not.
  using Recognizer =
      std::function<Status(const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
                           std::vector<RecognizedAction>* actions)>;
  // Called after every operation that changed something, with what it
  // changed (a view redraws from it).
  using Observer = std::function<void(const ReviewChange&)>;

  explicit ReviewSession(AttentionOptions options = {});
  ~ReviewSession();
  ReviewSession(const ReviewSession&) = delete;
  ReviewSession& operator=(const ReviewSession&) = delete;

  // Begins a review of `draft` kept nowhere (a review folder that could
  // not be made): edits change the draft and any sink added later only.
  // A draft with a log (a reopened one) gets one undo step per edit.
  void Begin(TaskDraft draft);
  // A new review folder in `dir` (ReviewFolder::Create) with `recognition`
  // as the draft's origin; kNotOpened with the folder's message.
  ReviewResult Create(const std::string& dir, const ReviewInfo& info, const nlohmann::json& recognition);
  // Reopens a review folder with every journalled edit, undo steps and redo
  // tail included (ReviewFolder::Open); kNotOpened with its message.
  ReviewResult Open(const std::string& dir);
  // A recorded session's review: a new review folder in `dir` whose origin
  // is `origin` (the session's recognition) with the session's edit log
  // `edits` replayed into it, journalled in the folder only (the session
  // has them). kNotOpened when the folder cannot be made or an edit does
  // not replay (named by `where(i)`, the i-th edit's place in the log).
  ReviewResult Restore(const std::string& dir, const ReviewInfo& info, const nlohmann::json& origin,
                       const std::vector<TaskEdit>& edits, const std::function<std::string(size_t)>& where);
  // Ends the review: no draft, no history, no questions, no sinks.
  void End();

  // Keeps every later edit in `sink` too, after the review folder (a
  // session's edit log). Needs a review begun; the sink goes with End.
  void AddSink(std::unique_ptr<ReviewSink> sink);
  void SetRecognizer(Recognizer recognizer) { recognizer_ = std::move(recognizer); }
  void SetObserver(Observer observer) { observer_ = std::move(observer); }

  // The recogniser's questions about the draft just begun
  // (RecognitionSummary::questions); each question's step index is read
  // against the draft's steps now.
  void SetQuestions(const std::vector<Question>& questions);

  // Applies `edits` as one undo step named `text`: tried on a copy of the
  // draft first (kRefused, nothing changed, when one does not apply), then
  // kept in every sink (kNotKept, nothing changed, when one cannot keep
  // them). With `redecide`, the recogniser decides the task again with the
  // draft's registration corrections after the edits, and the new reading
  // joins the same undo step; when it cannot (no recogniser, or it fails)
  // the edits still apply and the result is kNotRedecided saying why.
  ReviewResult Apply(const std::string& text, const std::vector<TaskEdit>& edits, bool redecide = false);
  // Undoes / redoes the latest undo step (kNothingToUndo / kNothingToRedo).
  ReviewResult Undo();
  ReviewResult Redo();

  // Answers question `index` with its reading `reading` as one undo step:
  // the kept reading (0) confirms the step, another reading relabels it,
  // "none" rejects it; for a block near the relevance threshold "not
  // relevant" rejects every step naming it; for a bump, "bump" agrees
  // (no edit, nothing to undo) and an action inserts it after the steps
  // that began before the bump. Undoing the answer opens the question
  // again.
  ReviewResult Answer(int index, int reading);

  // Decides the task again with the recogniser and the draft's
  // registration corrections (a parameter changed) and merges the new
  // reading as one undo step (TaskDraft::UpdateRecognition); the change
  // says the recognised script before and after.
  ReviewResult Redecide();
  // Merges a reading the caller has as one undo step.
  ReviewResult ApplyRecognition(const std::vector<RecognizedAction>& actions);

  // The pending steps that want a look, in the order to visit them: open
  // questions first (in the order asked), then steps with a small margin
  // or a tie settled by a rule, in step order.
  std::vector<Attention> NeedingAttention() const;
  // The first of NeedingAttention after the step `after_step_id` in the
  // list's order (from the start when it is not in the list), wrapping
  // round; false when nothing needs attention.
  bool NextNeedingAttention(int after_step_id, Attention* next) const;
  // Confirms every pending step as one undo step, once nothing needs
  // attention (kNeedsAttention naming the first, else kNothingPending when
  // nothing is pending).
  ReviewResult ConfirmRemaining();

  bool reviewing() const { return reviewing_; }
  const TaskDraft& draft() const { return draft_; }
  // The review folder (nullptr when the review is kept nowhere).
  const ReviewFolder* folder() const { return folder_.get(); }
  // The sinks added with AddSink, in order.
  int sink_count() const { return static_cast<int>(sinks_.size()); }
  const ReviewSink* sink(int i) const { return sinks_[i].get(); }

  struct AskedQuestion {
    Question question;
    int step_id = -1;  // the draft step it concerns, or -1
    bool answered = false;
  };
  const std::vector<AskedQuestion>& questions() const { return questions_; }
  int open_questions() const;

  bool CanUndo() const { return !done_.empty(); }
  bool CanRedo() const { return !undone_.empty(); }
  // What Undo / Redo would take back / do again ("Confirm moveUp(1)"), or "".
  std::string undo_text() const;
  std::string redo_text() const;
  // Undo steps done (the history's position) and in all.
  int history_index() const { return static_cast<int>(done_.size()); }
  int history_size() const { return static_cast<int>(done_.size() + undone_.size()); }

 private:
  struct HistoryStep {
    std::string text;
    int edits = 0;
    bool registrations = false;
    int question = -1;  // the question this step answered, or -1
  };
  void BeginWith(TaskDraft draft, std::unique_ptr<ReviewFolder> folder);
  // Apply, the step answering question `question` (-1: none).
  ReviewResult ApplyStep(const std::string& text, const std::vector<TaskEdit>& edits, bool redecide,
                         int question);
  // Writes `edits` to the folder and every sink, all or none (ReviewSink).
  ReviewStatus Keep(const std::vector<TaskEdit>& edits);
  ReviewResult Walk(EditKind kind);
  void HistoryFromDraft();
  void Notify(const ReviewChange& change) const;
  ReviewResult NotReviewing() const;

  AttentionOptions options_;
  TaskDraft draft_;
  bool reviewing_ = false;
  std::unique_ptr<ReviewFolder> folder_;
  std::vector<std::unique_ptr<ReviewSink>> sinks_;  // after the folder
  std::vector<HistoryStep> done_;
  std::vector<HistoryStep> undone_;  // the next to redo last
  std::vector<AskedQuestion> questions_;
  Recognizer recognizer_;
  Observer observer_;
};

}  // namespace heed
