#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <QMetaType>
#include <QWidget>

#include "engine/hammer/questions.h"
#include "engine/pipeline/live_recognition.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/task/review_session.h"
#include "engine/task/task_draft.h"

class QAction;
class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTreeWidget;

namespace heed::ui {

// The task review (issue 10, "Task review"): the draft's steps in order
// (index, action, frames, eq. 2 confidence and the margin over the runner-up,
// provenance, review state) and the registrations below them, with confirm,
// reject, relabel, insert, delete, move up/down, and registration confirm,
// remove and add. A view of a ReviewSession (engine/task/review_session.h):
// every click is an operation of the session, which owns the draft, the
// undo history and the journals; the panel shows what it changed and what
// it said. Before the review begins (live processing) SetLiveActions shows
// what the recogniser knows so far, greyed and marked provisional.
//
// Keys (while the panel has focus): Enter confirm, Delete reject (delete a
// step the teacher inserted or already rejected), Shift+Delete delete,
// Insert insert the chosen action after the selection, Ctrl+R relabel the
// selection to the chosen action, Ctrl+Up / Ctrl+Down move, F8 the next
// step needing attention, Ctrl+Enter confirm the remaining steps. Undo and
// redo are window-wide: put undo_action() / redo_action() in the Edit menu.
// A step of a combined review (issue 27, engine/consensus): how many
// demonstrations read it so, and where each of those came from.
struct StepSource {
  int demonstration = -1;  // index into the combined demonstrations
  QString label;           // "demonstration 2: step 3", ", read moveLeft(1)" when it read another action
  int frame = -1;          // where its frames begin ...
  int end_frame = -1;      // ... and end (the Frames column)
};
struct StepAgreement {
  int agreement = 0;  // k ...
  int of = 0;         // ... of n demonstrations
  std::vector<StepSource> sources;
};

class ReviewPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ReviewPanel(QWidget* parent = nullptr);
  ~ReviewPanel() override;

  // The review shown (not owned; it must outlive the panel or the next
  // SetSession). The panel follows every change the session reports.
  void SetSession(ReviewSession* session);
  ReviewSession* session() const { return session_; }

  // While no review has begun: the live actions, greyed, marked
  // provisional or confirmed; ignored once the review has begun.
  void SetLiveActions(const std::vector<LiveAction>& actions);
  // While no review has begun: the registrations the relevance stage has
  // made so far (shakes recognised), listed greyed; ignored once the review
  // has begun (the draft then holds them).
  void SetLiveRegistrations(const std::vector<RegistrationEvent>& registrations);
  // The desk's block ids, for the relabel, insert and registration lists
  // (defaults to the blocks the draft names).
  void SetBlocks(const std::vector<int>& block_ids);
  // The frame on screen: where an added registration goes by default.
  void SetCurrentFrame(int frame);

  // A new reading merged as one undoable step (ReviewSession::
  // ApplyRecognition). False, with the message shown, when it does not
  // apply or cannot be kept.
  bool ApplyRecognition(const std::vector<RecognizedAction>& actions);

  // The recogniser's questions about the review just begun
  // (ReviewSession::SetQuestions). Each is listed under the steps with one
  // button per reading, and its step is marked "?" in the step list. A
  // click answers it as one undoable step (ReviewSession::Answer).
  void SetQuestions(const std::vector<Question>& questions);
  // What a click on reading `reading` of question `index` does; false with
  // the message shown when it does not apply.
  bool AnswerQuestion(int index, int reading);
  int open_questions() const;

  // A combined review (several demonstrations voted into one task): each
  // step's agreement by its step id, shown in an Agreement column ("2 of
  // 3", green when all agree, amber for a majority, red for no majority),
  // with one row under the step per demonstration it came from; selecting
  // such a row asks for that demonstration's frames (SourceFramesRequested).
  // Empty (the default, and after a new review begins): a review of one
  // demonstration, the column hidden.
  void SetAgreement(std::map<int, StepAgreement> by_step_id);
  const std::map<int, StepAgreement>& agreement() const { return agreement_; }

  bool reviewing() const;
  // The session's draft (an empty one before a review begins).
  const TaskDraft& draft() const;
  QAction* undo_action() const { return undo_action_; }
  QAction* redo_action() const { return redo_action_; }
  // The selected step's id, or -1.
  int selected_step_id() const;
  // The last message shown (an edit refused, a journal write failed).
  QString message() const;

 public slots:
  void SelectStep(int step_id);
  void ConfirmSelected();
  // Reject a recognised step; delete one the teacher inserted or rejected.
  void RejectOrDeleteSelected();
  void DeleteSelected();
  // Relabel the selection / insert after it, with the action chosen in the
  // primitive and block lists.
  void RelabelSelected();
  void InsertAfterSelected();
  void MoveSelected(int delta);
  void ConfirmSelectedRegistration();
  void RemoveSelectedRegistration();
  // Registers the block chosen in the list at the frame in the spin box.
  void AddRegistration();
  // Selects the next step needing attention after the selection (open
  // questions first, then small margins and ties a rule settled;
  // ReviewSession::NextNeedingAttention) and seeks there.
  void SelectNextNeedingAttention();
  // Confirms every pending step as one undo step once nothing needs
  // attention; says what still does otherwise.
  void ConfirmRemaining();
  void Undo();
  void Redo();

 signals:
  // A step (its begin frame) or a registration (its frame) was selected.
  void SeekRequested(int frame);
  // The teacher's registration corrections changed (after any re-decision).
  void RegistrationsChanged(std::vector<int> removed, std::vector<heed::RegistrationEvent> added);
  // The draft changed in any way (edit, undo, redo, new draft).
  void DraftChanged();
  // A combined review's source row was chosen: show demonstration
  // `demonstration` (StepSource::demonstration) at `frame`.
  void SourceFramesRequested(int demonstration, int frame);

 private:
  // Shows what an operation of the session said; true when it succeeded.
  bool Say(const ReviewResult& result);
  // One undo step of `edits`, said in the message line.
  bool Push(const QString& text, const std::vector<TaskEdit>& edits, bool redecide);
  void OnSessionChanged(const ReviewChange& change);
  void ShowMessage(const QString& text, bool error);
  void Rebuild();
  void RebuildSteps();
  void RebuildRegistrations();
  void RebuildQuestions();
  void RebuildBlockLists();
  void UpdateButtons();
  void UpdateHistoryActions();
  void OnStepSelected();
  void OnRegistrationSelected();
  void OnPrimitiveChosen();
  bool ChosenAction(TaskAction* action) const;
  const Registration* SelectedRegistration() const;

  ReviewSession* session_ = nullptr;
  std::vector<LiveAction> live_;
  std::vector<RegistrationEvent> live_registrations_;
  std::vector<int> blocks_;
  std::map<int, StepAgreement> agreement_;
  QTreeWidget* questions_view_ = nullptr;

  QLabel* title_ = nullptr;
  QTreeWidget* steps_ = nullptr;
  QTreeWidget* registrations_ = nullptr;
  QComboBox* primitive_ = nullptr;
  QComboBox* block_a_ = nullptr;
  QComboBox* block_b_ = nullptr;
  QComboBox* registration_block_ = nullptr;
  QSpinBox* registration_frame_ = nullptr;
  QPushButton* confirm_ = nullptr;
  QPushButton* reject_ = nullptr;
  QPushButton* delete_ = nullptr;
  QPushButton* relabel_ = nullptr;
  QPushButton* insert_ = nullptr;
  QPushButton* up_ = nullptr;
  QPushButton* down_ = nullptr;
  QPushButton* next_attention_ = nullptr;
  QPushButton* confirm_remaining_ = nullptr;
  QPushButton* confirm_registration_ = nullptr;
  QPushButton* remove_registration_ = nullptr;
  QPushButton* add_registration_ = nullptr;
  QLabel* message_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* redo_action_ = nullptr;
};

}  // namespace heed::ui

// For queued connections of RegistrationsChanged (std::vector<T> of a
// metatype is one by Qt's sequential-container support).
Q_DECLARE_METATYPE(heed::RegistrationEvent)
