#pragma once

#include <functional>
#include <string>
#include <vector>

#include <QMetaType>
#include <QWidget>

#include "engine/hammer/questions.h"
#include "engine/pipeline/live_recognition.h"
#include "engine/relevance/relevance_frame.h"
#include "engine/task/review_folder.h"
#include "engine/task/task_draft.h"

class QAction;
class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTreeWidget;
class QUndoStack;

namespace heed::ui {

// The task review (issue 10, "Task review"): the draft's steps in order
// (index, action, frames, eq. 2 confidence and the margin over the runner-up,
// provenance, review state) and the registrations below them, with confirm,
// reject, relabel, insert, delete, move up/down, and registration confirm,
// remove and add. Every change is a TaskDraft edit pushed on a QUndoStack
// (Ctrl+Z / Ctrl+Shift+Z), and written through ReviewFolder::Append first
// when a folder is attached, so a closed window or a killed process loses
// nothing. Before the review begins (live processing) SetLiveActions shows
// what the recogniser knows so far, greyed and marked provisional.
//
// Keys (while the panel has focus): Enter confirm, Delete reject (delete a
// step the teacher inserted or already rejected), Shift+Delete delete,
// Insert insert the chosen action after the selection, Ctrl+R relabel the
// selection to the chosen action, Ctrl+Up / Ctrl+Down move. Undo and redo
// are window-wide: put undo_action() / redo_action() in the Edit menu.
class ReviewPanel : public QWidget {
  Q_OBJECT

 public:
  // LIVE's RecognizeAgain bound to the recorded frames and the current
  // options: the recogniser's new reading with these registration
  // corrections (TaskDraft::RegistrationCorrections), or false and a
  // message.
  using Redecider =
      std::function<bool(const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
                         std::vector<RecognizedAction>* actions, std::string* error)>;

  explicit ReviewPanel(QWidget* parent = nullptr);
  ~ReviewPanel() override;

  // Starts (or replaces) the review of `draft`. `folder`, when not null,
  // is where each edit is journalled (not owned; it must outlive the
  // panel or the next SetDraft). A reopened draft's journalled edits and
  // redo tail are on the undo stack, one step per edit.
  void SetDraft(const TaskDraft& draft, ReviewFolder* folder = nullptr);
  // Ends the review: no draft, the undo stack cleared.
  void ClearDraft();
  // While no draft is set: the live actions, greyed, marked provisional
  // or confirmed; ignored once the review has begun.
  void SetLiveActions(const std::vector<LiveAction>& actions);
  // While no draft is set: the registrations the relevance stage has made
  // so far (shakes recognised), listed greyed; ignored once the review has
  // begun (the draft then holds them).
  void SetLiveRegistrations(const std::vector<RegistrationEvent>& registrations);
  // The desk's block ids, for the relabel, insert and registration lists
  // (defaults to the blocks the draft names).
  void SetBlocks(const std::vector<int>& block_ids);
  // The frame on screen: where an added registration goes by default.
  void SetCurrentFrame(int frame);
  // When set, a registration removed or added re-decides the task in the
  // same undo step (eq. 3's place tie-break, Fig. 5(d)); when not, the
  // window can answer RegistrationsChanged with ApplyRecognition.
  void SetRedecider(Redecider redecider);

  // A new reading (a re-decision after a parameter change, or the answer
  // to RegistrationsChanged) merged as one undoable step
  // (TaskDraft::UpdateRecognition). False, with the message shown, when it
  // does not apply or cannot be journalled.
  bool ApplyRecognition(const std::vector<RecognizedAction>& actions);

  // The recogniser's questions about the draft just set
  // (RecognitionSummary::questions). Each is listed under the steps with
  // one button per reading, and its step is marked "?" in the step list;
  // a question's step index is read against the draft's steps now. A
  // click answers it as one undoable edit: the kept reading confirms the
  // step, another reading relabels it, "none" rejects it; for a block near
  // the relevance threshold "not relevant" rejects the steps naming it;
  // for a bump, "bump" agrees and an action inserts it where the bump was.
  // SetDraft and ClearDraft clear them.
  void SetQuestions(const std::vector<Question>& questions);
  // What a click on reading `reading` of question `index` does; false with
  // the message shown when it does not apply.
  bool AnswerQuestion(int index, int reading);
  int open_questions() const;

  bool reviewing() const { return reviewing_; }
  const TaskDraft& draft() const { return draft_; }
  QUndoStack* undo_stack() const { return undo_stack_; }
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

 signals:
  // A step (its begin frame) or a registration (its frame) was selected.
  void SeekRequested(int frame);
  // The teacher's registration corrections changed (after any re-decision).
  void RegistrationsChanged(std::vector<int> removed, std::vector<heed::RegistrationEvent> added);
  // The draft changed in any way (edit, undo, redo, new draft).
  void DraftChanged();

 private:
  class EditCommand;
  friend class EditCommand;

  // Pushes one undo step of `edits` (tried on a copy first, so a refused
  // edit pushes nothing); `redecide` appends the re-decision after them.
  bool Push(const QString& text, const std::vector<TaskEdit>& edits, bool redecide);
  // Applies one edit to the draft, journalled when a folder is attached.
  Status ApplyEdit(const TaskEdit& edit);
  void AfterChange(bool registrations_changed);
  void ShowMessage(const QString& text, bool error);
  void Rebuild();
  void RebuildSteps();
  void RebuildRegistrations();
  void RebuildQuestions();
  void RebuildBlockLists();
  void UpdateButtons();
  void OnStepSelected();
  void OnRegistrationSelected();
  void OnPrimitiveChosen();
  bool ChosenAction(TaskAction* action) const;
  const Registration* SelectedRegistration() const;

  TaskDraft draft_;
  ReviewFolder* folder_ = nullptr;
  bool reviewing_ = false;
  bool replaying_ = false;  // filling the undo stack from a reopened draft
  std::vector<LiveAction> live_;
  std::vector<RegistrationEvent> live_registrations_;
  std::vector<int> blocks_;
  Redecider redecider_;
  // SetQuestions: each question, the draft step id it concerns (-1 for
  // none) and whether the teacher answered it.
  struct AskedQuestion {
    Question question;
    int step_id = -1;
    bool answered = false;
  };
  std::vector<AskedQuestion> questions_;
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
  QPushButton* confirm_registration_ = nullptr;
  QPushButton* remove_registration_ = nullptr;
  QPushButton* add_registration_ = nullptr;
  QLabel* message_ = nullptr;
  QUndoStack* undo_stack_ = nullptr;
  QAction* undo_action_ = nullptr;
  QAction* redo_action_ = nullptr;
};

}  // namespace heed::ui

// For queued connections of RegistrationsChanged (std::vector<T> of a
// metatype is one by Qt's sequential-container support).
Q_DECLARE_METATYPE(heed::RegistrationEvent)
