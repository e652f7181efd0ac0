#include "ui/review_panel.h"

#include <algorithm>
#include <map>
#include <set>

#include <QAction>
#include <QComboBox>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeySequence>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QSpinBox>
#include <QTreeWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include "engine/hammer/primitive.h"
#include "engine/task/task_action.h"

namespace heed::ui {

namespace {

constexpr int kIdRole = Qt::UserRole;
constexpr int kFrameRole = Qt::UserRole + 1;

// The review state comes right after the action: it is what the teacher
// works through; the long provenance text goes last.
enum StepColumn { kIndex, kAction, kReview, kFrames, kConfidence, kMargin, kProvenance, kColumns };

QString Text(const std::string& s) { return QString::fromStdString(s); }

QString FramesText(int begin, int end) {
  if (begin < 0) return QStringLiteral("—");
  return QStringLiteral("%1–%2").arg(begin).arg(end);
}

QString MarginText(const std::string& runner_up, double margin) {
  if (runner_up.empty()) return QString();
  return QStringLiteral("+%1 over %2").arg(margin, 0, 'f', 1).arg(Text(runner_up));
}

// Where a step came from, as the teacher reads it.
QString ProvenanceText(const TaskStep& s) {
  if (!s.provenance.recognized) return QStringLiteral("inserted by the teacher");
  QString text = s.provenance.implied ? QStringLiteral("implied") : QStringLiteral("recognised");
  if (s.action != s.recognized_action) {
    text += QStringLiteral(", relabelled (recognised %1)").arg(Text(s.recognized_action.ToString()));
  }
  if (s.added_by_revision) text += QStringLiteral(", new after re-deciding");
  if (!s.revised_from.name.empty()) {
    text += QStringLiteral(", re-decided (was %1)").arg(Text(s.revised_from.ToString()));
  }
  return text;
}

std::vector<std::string> PrimitiveNames() {
  std::vector<std::string> names;
  for (Primitive p : {Primitive::kMoveUp, Primitive::kMoveDown, Primitive::kMoveLeft, Primitive::kMoveRight,
                      Primitive::kPlaceLeftOf, Primitive::kPlaceRightOf}) {
    names.push_back(PrimitiveName(p));
  }
  return names;
}

TaskEdit MakeEdit(EditKind kind) {
  TaskEdit e;
  e.kind = kind;
  return e;
}

}  // namespace

// One undo step: the edits it made, undone and redone through the draft's
// own Undo / Redo (journalled as such), so the QUndoStack and the draft's
// log walk together. The first redo() (QUndoStack::push) applies the
// edits; the draft's edits were tried on a copy before, so they apply.
class ReviewPanel::EditCommand : public QUndoCommand {
 public:
  EditCommand(ReviewPanel* panel, const QString& text, std::vector<TaskEdit> edits, bool redecide,
              bool registrations)
      : QUndoCommand(text),
        panel_(panel),
        edits_(std::move(edits)),
        redecide_(redecide),
        registrations_(registrations) {}

  // A command for an edit already in the draft (a reopened review).
  static EditCommand* Done(ReviewPanel* panel, const TaskEdit& edit) {
    const bool registrations = edit.kind == EditKind::kRegister || edit.kind == EditKind::kUndoRegistration;
    auto* c = new EditCommand(panel, Text(std::string("journalled ") + EditKindName(edit.kind)), {}, false,
                              registrations);
    c->applied_ = 1;
    c->first_ = false;
    return c;
  }

  void redo() override {
    if (panel_->replaying_) return;
    if (first_) {
      first_ = false;
      for (const TaskEdit& e : edits_) {
        Status s = panel_->ApplyEdit(e);
        if (!s.ok()) {
          panel_->ShowMessage(Text(s.message()), true);
          break;
        }
        ++applied_;
      }
      if (redecide_ && applied_ == static_cast<int>(edits_.size()) && panel_->redecider_) {
        std::vector<int> removed;
        std::vector<RegistrationEvent> added;
        panel_->draft_.RegistrationCorrections(&removed, &added);
        std::vector<RecognizedAction> actions;
        std::string error;
        if (!panel_->redecider_(removed, added, &actions, &error)) {
          panel_->ShowMessage(QStringLiteral("The task could not be re-decided: %1").arg(Text(error)), true);
        } else {
          TaskEdit e = MakeEdit(EditKind::kRecognition);
          e.recognition = std::move(actions);
          Status s = panel_->ApplyEdit(e);
          if (s.ok()) {
            ++applied_;
          } else {
            panel_->ShowMessage(Text(s.message()), true);
          }
        }
      }
      if (applied_ == 0) setObsolete(true);
    } else {
      Walk(EditKind::kRedo);
    }
    panel_->AfterChange(registrations_);
  }

  void undo() override {
    if (panel_->replaying_) return;
    Walk(EditKind::kUndo);
    panel_->AfterChange(registrations_);
  }

 private:
  void Walk(EditKind kind) {
    for (int i = 0; i < applied_; ++i) {
      Status s = panel_->ApplyEdit(MakeEdit(kind));
      if (!s.ok()) {
        panel_->ShowMessage(Text(s.message()), true);
        return;
      }
    }
  }

  ReviewPanel* panel_;
  std::vector<TaskEdit> edits_;
  bool redecide_;
  bool registrations_;
  bool first_ = true;
  int applied_ = 0;
};

ReviewPanel::ReviewPanel(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<std::vector<int>>();
  qRegisterMetaType<std::vector<heed::RegistrationEvent>>("std::vector<heed::RegistrationEvent>");
  setObjectName(QStringLiteral("review_panel"));

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  title_ = new QLabel(this);
  title_->setObjectName(QStringLiteral("review_title"));
  layout->addWidget(title_);

  steps_ = new QTreeWidget(this);
  steps_->setObjectName(QStringLiteral("review_steps"));
  steps_->setColumnCount(kColumns);
  steps_->setHeaderLabels(
      {tr("#"), tr("Action"), tr("Review"), tr("Frames"), tr("Confidence"), tr("Margin"), tr("Provenance")});
  steps_->setRootIsDecorated(false);
  steps_->setUniformRowHeights(true);
  steps_->setAllColumnsShowFocus(true);
  steps_->setSelectionMode(QAbstractItemView::SingleSelection);
  steps_->header()->setStretchLastSection(false);
  steps_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  steps_->setToolTip(
      tr("The task's steps in order. Select one to show its frames in every view "
         "and the plot. Enter confirms, Delete rejects, Ctrl+Up/Down reorders."));
  layout->addWidget(steps_, 3);

  // Step actions.
  auto* step_buttons = new QHBoxLayout;
  auto button = [this](QHBoxLayout* row, QPushButton** out, const QString& text, const char* name,
                       const QString& tip) {
    *out = new QPushButton(text, this);
    (*out)->setObjectName(QString::fromLatin1(name));
    (*out)->setToolTip(tip);
    (*out)->setAutoDefault(false);
    row->addWidget(*out);
  };
  button(step_buttons, &confirm_, tr("Confirm"), "review_confirm",
         tr("The selected step is part of the task as shown (Enter)"));
  button(step_buttons, &reject_, tr("Reject"), "review_reject",
         tr("The selected step is not part of the task: kept in the list, left out of the export "
            "(Delete; deletes a step you inserted or already rejected)"));
  button(step_buttons, &delete_, tr("Delete"), "review_delete",
         tr("Remove the selected step from the list (Shift+Delete)"));
  button(step_buttons, &up_, tr("Up"), "review_up", tr("Move the selected step earlier (Ctrl+Up)"));
  button(step_buttons, &down_, tr("Down"), "review_down", tr("Move the selected step later (Ctrl+Down)"));
  layout->addLayout(step_buttons);

  auto* edit_row = new QHBoxLayout;
  primitive_ = new QComboBox(this);
  primitive_->setObjectName(QStringLiteral("review_primitive"));
  for (const std::string& name : PrimitiveNames()) primitive_->addItem(Text(name));
  primitive_->setToolTip(tr("The primitive action for Relabel and Insert (section III-B.1)"));
  block_a_ = new QComboBox(this);
  block_a_->setObjectName(QStringLiteral("review_block_a"));
  block_a_->setToolTip(tr("The block that moves (for a place: the block being placed)"));
  block_b_ = new QComboBox(this);
  block_b_->setObjectName(QStringLiteral("review_block_b"));
  block_b_->setToolTip(tr("For a place: the block it is placed beside"));
  edit_row->addWidget(primitive_);
  edit_row->addWidget(block_a_);
  edit_row->addWidget(block_b_);
  button(edit_row, &relabel_, tr("Relabel"), "review_relabel",
         tr("Give the selected step the action chosen on the left (Ctrl+R)"));
  button(edit_row, &insert_, tr("Insert"), "review_insert",
         tr("Insert the action chosen on the left after the selected step (Insert)"));
  layout->addLayout(edit_row);

  auto* reg_box = new QGroupBox(tr("Registrations (blocks shaken to mark them relevant)"), this);
  auto* reg_layout = new QVBoxLayout(reg_box);
  registrations_ = new QTreeWidget(reg_box);
  registrations_->setObjectName(QStringLiteral("review_registrations"));
  registrations_->setHeaderLabels({tr("Block"), tr("Frame"), tr("Origin"), tr("State")});
  registrations_->setRootIsDecorated(false);
  registrations_->setAllColumnsShowFocus(true);
  registrations_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  registrations_->setToolTip(
      tr("Registration events (section III-C). Removing or adding one "
         "decides the place tie-break of eq. (3) again."));
  reg_layout->addWidget(registrations_);
  auto* reg_row = new QHBoxLayout;
  button(reg_row, &confirm_registration_, tr("Confirm"), "review_confirm_registration",
         tr("The selected registration is right"));
  button(reg_row, &remove_registration_, tr("Remove"), "review_remove_registration",
         tr("The selected block was not registered: remove it and re-decide the task"));
  registration_block_ = new QComboBox(reg_box);
  registration_block_->setObjectName(QStringLiteral("review_registration_block"));
  registration_block_->setToolTip(tr("The block to register"));
  registration_frame_ = new QSpinBox(reg_box);
  registration_frame_->setObjectName(QStringLiteral("review_registration_frame"));
  registration_frame_->setRange(0, 100000000);
  registration_frame_->setPrefix(tr("frame "));
  registration_frame_->setToolTip(
      tr("The frame of the registration (the frame on screen by "
         "default)"));
  reg_row->addWidget(registration_block_);
  reg_row->addWidget(registration_frame_);
  button(reg_row, &add_registration_, tr("Add"), "review_add_registration",
         tr("Register the chosen block at the chosen frame and re-decide the task"));
  reg_layout->addLayout(reg_row);
  layout->addWidget(reg_box, 1);

  auto* question_box = new QGroupBox(tr("Questions (the recogniser was unsure)"), this);
  auto* question_layout = new QVBoxLayout(question_box);
  questions_view_ = new QTreeWidget(question_box);
  questions_view_->setObjectName(QStringLiteral("review_questions"));
  questions_view_->setHeaderLabels({tr("Step"), tr("Question"), tr("Answer")});
  questions_view_->setRootIsDecorated(false);
  questions_view_->setToolTip(tr("Where the recogniser was unsure: answer each with one click; the task "
                                 "keeps the recogniser's best reading until you do"));
  question_layout->addWidget(questions_view_);
  layout->addWidget(question_box, 1);

  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("review_message"));
  message_->setWordWrap(true);
  message_->setToolTip(tr("What the last review action said"));
  layout->addWidget(message_);

  undo_stack_ = new QUndoStack(this);
  undo_action_ = undo_stack_->createUndoAction(this, tr("&Undo"));
  undo_action_->setShortcuts(QKeySequence::Undo);
  undo_action_->setShortcutContext(Qt::WindowShortcut);
  undo_action_->setToolTip(tr("Undo the last review edit (Ctrl+Z)"));
  redo_action_ = undo_stack_->createRedoAction(this, tr("&Redo"));
  redo_action_->setShortcuts({QKeySequence(Qt::CTRL + Qt::SHIFT + Qt::Key_Z), QKeySequence::Redo});
  redo_action_->setShortcutContext(Qt::WindowShortcut);
  redo_action_->setToolTip(tr("Redo the last undone review edit (Ctrl+Shift+Z)"));
  addAction(undo_action_);
  addAction(redo_action_);

  auto shortcut = [this](const QKeySequence& key, void (ReviewPanel::*slot)()) {
    auto* s = new QShortcut(key, this);
    s->setContext(Qt::WidgetWithChildrenShortcut);
    connect(s, &QShortcut::activated, this, slot);
  };
  shortcut(QKeySequence(Qt::Key_Return), &ReviewPanel::ConfirmSelected);
  shortcut(QKeySequence(Qt::Key_Enter), &ReviewPanel::ConfirmSelected);
  shortcut(QKeySequence(Qt::Key_Delete), &ReviewPanel::RejectOrDeleteSelected);
  shortcut(QKeySequence(Qt::SHIFT + Qt::Key_Delete), &ReviewPanel::DeleteSelected);
  shortcut(QKeySequence(Qt::Key_Insert), &ReviewPanel::InsertAfterSelected);
  shortcut(QKeySequence(Qt::CTRL + Qt::Key_R), &ReviewPanel::RelabelSelected);
  auto* up = new QShortcut(QKeySequence(Qt::CTRL + Qt::Key_Up), this);
  up->setContext(Qt::WidgetWithChildrenShortcut);
  connect(up, &QShortcut::activated, this, [this] { MoveSelected(-1); });
  auto* down = new QShortcut(QKeySequence(Qt::CTRL + Qt::Key_Down), this);
  down->setContext(Qt::WidgetWithChildrenShortcut);
  connect(down, &QShortcut::activated, this, [this] { MoveSelected(1); });

  connect(confirm_, &QPushButton::clicked, this, &ReviewPanel::ConfirmSelected);
  connect(reject_, &QPushButton::clicked, this, &ReviewPanel::RejectOrDeleteSelected);
  connect(delete_, &QPushButton::clicked, this, &ReviewPanel::DeleteSelected);
  connect(relabel_, &QPushButton::clicked, this, &ReviewPanel::RelabelSelected);
  connect(insert_, &QPushButton::clicked, this, &ReviewPanel::InsertAfterSelected);
  connect(up_, &QPushButton::clicked, this, [this] { MoveSelected(-1); });
  connect(down_, &QPushButton::clicked, this, [this] { MoveSelected(1); });
  connect(confirm_registration_, &QPushButton::clicked, this, &ReviewPanel::ConfirmSelectedRegistration);
  connect(remove_registration_, &QPushButton::clicked, this, &ReviewPanel::RemoveSelectedRegistration);
  connect(add_registration_, &QPushButton::clicked, this, &ReviewPanel::AddRegistration);
  connect(steps_, &QTreeWidget::itemSelectionChanged, this, &ReviewPanel::OnStepSelected);
  connect(registrations_, &QTreeWidget::itemSelectionChanged, this, &ReviewPanel::OnRegistrationSelected);
  connect(primitive_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          &ReviewPanel::OnPrimitiveChosen);

  Rebuild();
}

ReviewPanel::~ReviewPanel() {
  // The commands call back into the panel; none may run once it is going.
  replaying_ = true;
  undo_stack_->clear();
}

void ReviewPanel::SetDraft(const TaskDraft& draft, ReviewFolder* folder) {
  questions_.clear();
  replaying_ = true;
  undo_stack_->clear();
  draft_ = draft;
  folder_ = folder;
  reviewing_ = true;
  // A reopened review keeps its history: one undo step per journalled
  // edit, then the redo tail (the next to redo first), undone again.
  for (const TaskEdit& e : draft_.edit_log()) undo_stack_->push(EditCommand::Done(this, e));
  const std::vector<TaskEdit>& redo = draft_.redo_stack();
  for (auto it = redo.rbegin(); it != redo.rend(); ++it) {
    undo_stack_->push(EditCommand::Done(this, *it));
  }
  undo_stack_->setIndex(static_cast<int>(draft_.edit_log().size()));
  undo_stack_->setClean();
  replaying_ = false;
  ShowMessage(folder_ ? tr("Reviewing; every edit is saved in %1").arg(Text(folder_->dir()))
                      : tr("Reviewing (edits are not saved to a review folder)"),
              false);
  Rebuild();
  emit DraftChanged();
}

void ReviewPanel::ClearDraft() {
  questions_.clear();
  replaying_ = true;
  undo_stack_->clear();
  replaying_ = false;
  draft_ = TaskDraft();
  folder_ = nullptr;
  reviewing_ = false;
  Rebuild();
  emit DraftChanged();
}

void ReviewPanel::SetLiveActions(const std::vector<LiveAction>& actions) {
  // Called every frame: rebuild only when something the list shows changed,
  // so a live action the teacher selected stays selected.
  auto same = [](const LiveAction& x, const LiveAction& y) {
    return x.status == y.status && x.pending == y.pending && x.action.ToString() == y.action.ToString() &&
           x.action.begin_frame == y.action.begin_frame && x.action.end_frame == y.action.end_frame &&
           x.action.peak_confidence == y.action.peak_confidence && x.action.margin == y.action.margin &&
           x.action.runner_up == y.action.runner_up && x.action.implied == y.action.implied;
  };
  const bool unchanged =
      actions.size() == live_.size() && std::equal(actions.begin(), actions.end(), live_.begin(), same);
  live_ = actions;
  if (!reviewing_ && !unchanged) Rebuild();
}

void ReviewPanel::SetLiveRegistrations(const std::vector<RegistrationEvent>& registrations) {
  const bool unchanged = registrations.size() == live_registrations_.size();
  live_registrations_ = registrations;
  if (!reviewing_ && !unchanged) RebuildRegistrations();
}

void ReviewPanel::SetBlocks(const std::vector<int>& block_ids) {
  blocks_ = block_ids;
  std::sort(blocks_.begin(), blocks_.end());
  blocks_.erase(std::unique(blocks_.begin(), blocks_.end()), blocks_.end());
  RebuildBlockLists();
}

void ReviewPanel::SetCurrentFrame(int frame) {
  // Not while the teacher is typing a frame.
  if (frame >= 0 && !registration_frame_->hasFocus()) registration_frame_->setValue(frame);
}

void ReviewPanel::SetRedecider(Redecider redecider) { redecider_ = std::move(redecider); }

bool ReviewPanel::ApplyRecognition(const std::vector<RecognizedAction>& actions) {
  TaskEdit e = MakeEdit(EditKind::kRecognition);
  e.recognition = actions;
  return Push(tr("Re-decide the task"), {e}, false);
}

int ReviewPanel::selected_step_id() const {
  const QList<QTreeWidgetItem*> items = steps_->selectedItems();
  if (items.isEmpty() || !reviewing_) return -1;
  return items.front()->data(kIndex, kIdRole).toInt();
}

QString ReviewPanel::message() const { return message_->text(); }

void ReviewPanel::SelectStep(int step_id) {
  for (int i = 0; i < steps_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = steps_->topLevelItem(i);
    if (item->data(kIndex, kIdRole).toInt() == step_id) {
      steps_->setCurrentItem(item);
      return;
    }
  }
}

Status ReviewPanel::ApplyEdit(const TaskEdit& edit) {
  if (folder_) return folder_->Apply(edit, &draft_);
  return draft_.Apply(edit);
}

bool ReviewPanel::Push(const QString& text, const std::vector<TaskEdit>& edits, bool redecide) {
  if (!reviewing_) {
    ShowMessage(tr("The review has not begun yet"), true);
    return false;
  }
  // Refused edits push nothing: try them on a copy first.
  TaskDraft trial = draft_;
  for (const TaskEdit& e : edits) {
    Status s = trial.Apply(e);
    if (!s.ok()) {
      ShowMessage(Text(s.message()), true);
      return false;
    }
  }
  const bool registrations = std::any_of(edits.begin(), edits.end(), [](const TaskEdit& e) {
    return e.kind == EditKind::kRegister || e.kind == EditKind::kUndoRegistration;
  });
  message_->clear();
  const int before = undo_stack_->index();
  undo_stack_->push(new EditCommand(this, text, edits, redecide, registrations));
  if (message_->text().isEmpty()) ShowMessage(text, false);
  return undo_stack_->index() > before;
}

void ReviewPanel::AfterChange(bool registrations_changed) {
  Rebuild();
  if (registrations_changed) {
    std::vector<int> removed;
    std::vector<RegistrationEvent> added;
    draft_.RegistrationCorrections(&removed, &added);
    emit RegistrationsChanged(removed, added);
  }
  emit DraftChanged();
}

void ReviewPanel::ShowMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
}

void ReviewPanel::ConfirmSelected() {
  const TaskStep* s = draft_.Find(selected_step_id());
  if (!s) return;
  TaskEdit e = MakeEdit(EditKind::kConfirm);
  e.step_id = s->id;
  // The next step takes the selection, so Enter walks down the list.
  int next = -1;
  const auto& steps = draft_.steps();
  for (size_t i = 0; i + 1 < steps.size(); ++i) {
    if (steps[i].id == s->id) next = steps[i + 1].id;
  }
  if (Push(tr("Confirm %1").arg(Text(s->action.ToString())), {e}, false) && next >= 0) {
    SelectStep(next);
  }
}

void ReviewPanel::RejectOrDeleteSelected() {
  const TaskStep* s = draft_.Find(selected_step_id());
  if (!s) return;
  if (!s->provenance.recognized || s->review == ReviewState::kRejected) {
    DeleteSelected();
    return;
  }
  TaskEdit e = MakeEdit(EditKind::kReject);
  e.step_id = s->id;
  Push(tr("Reject %1").arg(Text(s->action.ToString())), {e}, false);
}

void ReviewPanel::DeleteSelected() {
  const TaskStep* s = draft_.Find(selected_step_id());
  if (!s) return;
  TaskEdit e = MakeEdit(EditKind::kDelete);
  e.step_id = s->id;
  // The row below takes the selection, so Delete can be pressed again.
  int next = -1;
  const auto& steps = draft_.steps();
  for (size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].id == s->id) {
      if (i + 1 < steps.size())
        next = steps[i + 1].id;
      else if (i > 0)
        next = steps[i - 1].id;
    }
  }
  if (Push(tr("Delete %1").arg(Text(s->action.ToString())), {e}, false) && next >= 0) {
    SelectStep(next);
  }
}

bool ReviewPanel::ChosenAction(TaskAction* action) const {
  TaskAction a;
  a.name = primitive_->currentText().toStdString();
  Primitive p;
  if (!PrimitiveFromName(a.name, &p) || block_a_->currentIndex() < 0) return false;
  a.args.push_back(block_a_->currentData().toInt());
  if (PrimitiveArity(p) == 2) {
    if (block_b_->currentIndex() < 0) return false;
    a.args.push_back(block_b_->currentData().toInt());
  }
  *action = a;
  return true;
}

void ReviewPanel::RelabelSelected() {
  const TaskStep* s = draft_.Find(selected_step_id());
  if (!s) return;
  TaskAction a;
  if (!ChosenAction(&a)) {
    ShowMessage(tr("Choose a primitive and its blocks first"), true);
    return;
  }
  TaskEdit e = MakeEdit(EditKind::kRelabel);
  e.step_id = s->id;
  e.action = a;
  const int id = s->id;
  Push(tr("Relabel %1 as %2").arg(Text(s->action.ToString()), Text(a.ToString())), {e}, false);
  SelectStep(id);
}

void ReviewPanel::InsertAfterSelected() {
  if (!reviewing_) return;
  TaskAction a;
  if (!ChosenAction(&a)) {
    ShowMessage(tr("Choose a primitive and its blocks first"), true);
    return;
  }
  int index = static_cast<int>(draft_.steps().size());
  const int selected = selected_step_id();
  for (size_t i = 0; i < draft_.steps().size(); ++i) {
    if (draft_.steps()[i].id == selected) index = static_cast<int>(i) + 1;
  }
  TaskEdit e = MakeEdit(EditKind::kInsert);
  e.index = index;
  e.action = a;
  if (Push(tr("Insert %1").arg(Text(a.ToString())), {e}, false) &&
      index < static_cast<int>(draft_.steps().size())) {
    SelectStep(draft_.steps()[index].id);
  }
}

void ReviewPanel::MoveSelected(int delta) {
  const int id = selected_step_id();
  const auto& steps = draft_.steps();
  int at = -1;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].id == id) at = static_cast<int>(i);
  }
  const int to = at + delta;
  if (at < 0 || to < 0 || to >= static_cast<int>(steps.size())) return;
  TaskEdit e = MakeEdit(EditKind::kMove);
  e.step_id = id;
  e.index = to;
  Push(tr("Move %1 to %2").arg(Text(steps[at].action.ToString())).arg(to + 1), {e}, false);
  SelectStep(id);
}

const Registration* ReviewPanel::SelectedRegistration() const {
  const QList<QTreeWidgetItem*> items = registrations_->selectedItems();
  if (items.isEmpty() || !reviewing_) return nullptr;
  const int index = items.front()->data(0, kIdRole).toInt();
  if (index < 0 || index >= static_cast<int>(draft_.registrations().size())) return nullptr;
  return &draft_.registrations()[index];
}

void ReviewPanel::ConfirmSelectedRegistration() {
  const Registration* r = SelectedRegistration();
  if (!r) return;
  TaskEdit e = MakeEdit(EditKind::kConfirmRegistration);
  e.block = r->block;
  Push(tr("Confirm the registration of block %1").arg(r->block), {e}, false);
}

void ReviewPanel::RemoveSelectedRegistration() {
  const Registration* r = SelectedRegistration();
  if (!r) return;
  if (r->undone) {
    ShowMessage(tr("Block %1's registration is already removed").arg(r->block), true);
    return;
  }
  TaskEdit e = MakeEdit(EditKind::kUndoRegistration);
  e.block = r->block;
  Push(tr("Remove the registration of block %1").arg(r->block), {e}, true);
}

void ReviewPanel::AddRegistration() {
  if (!reviewing_ || registration_block_->currentIndex() < 0) return;
  TaskEdit e = MakeEdit(EditKind::kRegister);
  e.block = registration_block_->currentData().toInt();
  e.frame = registration_frame_->value();
  Push(tr("Register block %1 at frame %2").arg(e.block).arg(e.frame), {e}, true);
}

void ReviewPanel::OnStepSelected() {
  UpdateButtons();
  const QList<QTreeWidgetItem*> items = steps_->selectedItems();
  if (items.isEmpty()) return;
  const int frame = items.front()->data(kIndex, kFrameRole).toInt();
  // The chosen action follows the selection, so a relabel is a small change.
  if (const TaskStep* s = draft_.Find(selected_step_id())) {
    const QSignalBlocker block(primitive_);
    primitive_->setCurrentText(Text(s->action.name));
    OnPrimitiveChosen();
    if (!s->action.args.empty()) block_a_->setCurrentIndex(block_a_->findData(s->action.args[0]));
    if (s->action.args.size() > 1) block_b_->setCurrentIndex(block_b_->findData(s->action.args[1]));
  }
  if (frame >= 0) emit SeekRequested(frame);
}

void ReviewPanel::OnRegistrationSelected() {
  UpdateButtons();
  const Registration* r = SelectedRegistration();
  if (!r) return;
  registration_block_->setCurrentIndex(registration_block_->findData(r->block));
  if (r->frame >= 0) emit SeekRequested(r->frame);
}

void ReviewPanel::OnPrimitiveChosen() {
  Primitive p;
  const bool place = PrimitiveFromName(primitive_->currentText().toStdString(), &p) && PrimitiveArity(p) == 2;
  block_b_->setEnabled(place && reviewing_);
}

void ReviewPanel::Rebuild() {
  RebuildBlockLists();
  RebuildSteps();
  RebuildRegistrations();
  RebuildQuestions();
  UpdateButtons();
}

void ReviewPanel::SetQuestions(const std::vector<Question>& questions) {
  questions_.clear();
  const auto& steps = draft_.steps();
  for (const Question& q : questions) {
    AskedQuestion asked;
    asked.question = q;
    if (reviewing_ && q.step >= 0 && q.step < static_cast<int>(steps.size())) asked.step_id = steps[q.step].id;
    questions_.push_back(asked);
  }
  Rebuild();
}

int ReviewPanel::open_questions() const {
  return static_cast<int>(std::count_if(questions_.begin(), questions_.end(),
                                        [](const AskedQuestion& q) { return !q.answered; }));
}

bool ReviewPanel::AnswerQuestion(int index, int reading) {
  if (index < 0 || index >= static_cast<int>(questions_.size())) return false;
  AskedQuestion& asked = questions_[index];
  const Question& q = asked.question;
  if (reading < 0 || reading >= static_cast<int>(q.readings.size())) return false;
  if (asked.answered) {
    ShowMessage(tr("That question is answered already"), true);
    return false;
  }
  const std::string& answer = q.readings[reading];
  std::vector<TaskEdit> edits;
  const TaskStep* step = draft_.Find(asked.step_id);
  if (q.kind == "bump") {
    if (reading > 0) {
      // Not a bump after all: the action it would have made goes in where
      // the slide was, after the steps that began before it.
      TaskEdit e = MakeEdit(EditKind::kInsert);
      if (Status s = ParseAction(answer, &e.action); !s.ok()) {
        ShowMessage(Text(s.message()), true);
        return false;
      }
      const auto& steps = draft_.steps();
      e.index = 0;
      for (size_t i = 0; i < steps.size(); ++i) {
        if (steps[i].provenance.recognized && steps[i].provenance.begin_frame <= q.begin_frame) e.index = static_cast<int>(i + 1);
      }
      edits.push_back(e);
    }
  } else if (q.kind == "relevance") {
    if (answer == "not relevant") {
      for (const TaskStep& s : draft_.steps()) {
        const auto& args = s.action.args;
        if (s.review != ReviewState::kRejected && std::find(args.begin(), args.end(), q.block) != args.end()) {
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
  } else {
    if (!step) {
      ShowMessage(tr("The step this question is about is no longer in the task"), true);
      return false;
    }
    TaskEdit e = MakeEdit(reading == 0 ? EditKind::kConfirm : answer == "none" ? EditKind::kReject : EditKind::kRelabel);
    e.step_id = step->id;
    if (e.kind == EditKind::kRelabel) {
      if (Status s = ParseAction(answer, &e.action); !s.ok()) {
        ShowMessage(Text(s.message()), true);
        return false;
      }
    }
    edits.push_back(e);
  }
  if (!edits.empty() && !Push(tr("Answer: %1").arg(Text(answer)), edits, false)) return false;
  asked.answered = true;
  if (edits.empty()) ShowMessage(tr("Answer: %1").arg(Text(answer)), false);
  Rebuild();
  return true;
}

void ReviewPanel::RebuildQuestions() {
  // The answer buttons go with their rows; one of them may be the sender
  // of the click being handled, so they are deleted later (and renamed now:
  // nothing finds a stale answer button).
  for (int row = 0; row < questions_view_->topLevelItemCount(); ++row) {
    if (QWidget* w = questions_view_->itemWidget(questions_view_->topLevelItem(row), 2)) {
      for (QWidget* child : w->findChildren<QWidget*>()) child->setObjectName(QString());
      questions_view_->removeItemWidget(questions_view_->topLevelItem(row), 2);
      w->hide();
    }
  }
  questions_view_->clear();
  // The step list marks the steps asked about.
  std::map<int, QString> asked_steps;
  for (const AskedQuestion& a : questions_) {
    if (a.step_id >= 0 && !a.answered) asked_steps[a.step_id] = Text(a.question.why);
  }
  for (int row = 0; row < steps_->topLevelItemCount(); ++row) {
    QTreeWidgetItem* item = steps_->topLevelItem(row);
    const auto found = asked_steps.find(item->data(kIndex, kIdRole).toInt());
    if (found == asked_steps.end()) continue;
    item->setText(kIndex, item->text(kIndex) + QStringLiteral(" ?"));
    item->setToolTip(kIndex, tr("The recogniser asks: %1").arg(found->second));
  }
  for (size_t i = 0; i < questions_.size(); ++i) {
    const AskedQuestion& a = questions_[i];
    const Question& q = a.question;
    auto* item = new QTreeWidgetItem(questions_view_);
    int row = -1;
    const auto& steps = draft_.steps();
    for (size_t k = 0; k < steps.size(); ++k) {
      if (steps[k].id == a.step_id) row = static_cast<int>(k);
    }
    item->setText(0, row >= 0 ? QString::number(row + 1) : q.block >= 0 ? tr("block %1").arg(q.block) : QString());
    item->setText(1, Text(q.kind + ": " + q.why));
    item->setToolTip(1, tr("frames %1-%2").arg(q.begin_frame).arg(q.end_frame));
    item->setData(0, kFrameRole, q.begin_frame);
    if (a.answered) {
      item->setText(2, tr("answered"));
      for (int c = 0; c < 3; ++c) item->setForeground(c, QBrush(QColor(128, 128, 128)));
      continue;
    }
    auto* answers = new QWidget(questions_view_);
    auto* row_layout = new QHBoxLayout(answers);
    row_layout->setContentsMargins(0, 0, 0, 0);
    for (size_t r = 0; r < q.readings.size(); ++r) {
      auto* b = new QPushButton(Text(q.readings[r]), answers);
      b->setObjectName(QStringLiteral("review_answer_%1_%2").arg(i).arg(r));
      b->setEnabled(reviewing_);
      b->setToolTip(r == 0 ? tr("Keep the recogniser's reading") : tr("Answer with this reading"));
      const int index = static_cast<int>(i), reading = static_cast<int>(r);
      connect(b, &QPushButton::clicked, this, [this, index, reading] { AnswerQuestion(index, reading); });
      row_layout->addWidget(b);
    }
    questions_view_->setItemWidget(item, 2, answers);
  }
}

void ReviewPanel::RebuildBlockLists() {
  std::set<int> ids(blocks_.begin(), blocks_.end());
  if (ids.empty()) {
    for (const TaskStep& s : draft_.steps()) {
      ids.insert(s.action.args.begin(), s.action.args.end());
      ids.insert(s.recognized_action.args.begin(), s.recognized_action.args.end());
    }
    for (const Registration& r : draft_.registrations()) ids.insert(r.block);
  }
  for (QComboBox* combo : {block_a_, block_b_, registration_block_}) {
    const QVariant keep = combo->currentData();
    const QSignalBlocker block(combo);
    combo->clear();
    for (int id : ids) combo->addItem(tr("block %1").arg(id), id);
    const int at = combo->findData(keep);
    combo->setCurrentIndex(at >= 0 ? at : (combo->count() > 0 ? 0 : -1));
  }
  if (block_b_->count() > 1 && block_b_->currentIndex() == block_a_->currentIndex()) {
    block_b_->setCurrentIndex(block_a_->currentIndex() == 0 ? 1 : 0);
  }
}

void ReviewPanel::RebuildSteps() {
  const int keep = selected_step_id();
  const QList<QTreeWidgetItem*> selected = steps_->selectedItems();
  const int keep_row = selected.isEmpty() ? -1 : steps_->indexOfTopLevelItem(selected.front());
  const QString keep_action = selected.isEmpty() ? QString() : selected.front()->text(kAction);
  const QSignalBlocker block(steps_);
  steps_->clear();
  const QColor grey(128, 128, 128);
  if (!reviewing_) {
    title_->setText(live_.empty() ? tr("Task review: no actions yet")
                                  : tr("Live: %1 actions so far (the review begins when the "
                                       "demonstration ends)")
                                        .arg(live_.size()));
    for (size_t i = 0; i < live_.size(); ++i) {
      const LiveAction& l = live_[i];
      const RecognizedAction& a = l.action;
      auto* item = new QTreeWidgetItem(steps_);
      item->setText(kIndex, QString::number(i + 1));
      item->setText(kAction, Text(a.ToString()));
      item->setText(kFrames, FramesText(a.begin_frame, a.end_frame));
      item->setText(kConfidence, a.implied ? tr("implied") : QString::number(a.peak_confidence, 'f', 1));
      item->setText(kMargin, MarginText(a.runner_up, a.margin));
      item->setText(kProvenance, a.implied ? tr("implied") : tr("recognised"));
      const bool provisional = l.status == LiveActionStatus::kProvisional;
      item->setText(kReview, provisional
                                 ? (l.pending ? tr("provisional, relevance pending") : tr("provisional"))
                                 : tr("confirmed by the recogniser"));
      item->setData(kIndex, kIdRole, -1);
      item->setData(kIndex, kFrameRole, a.begin_frame);
      item->setToolTip(kReview, provisional ? tr("Known now; the recogniser may still revise it "
                                                 "when the hidden-block window has passed")
                                            : tr("Decided by the recogniser; not reviewed yet"));
      QFont font = item->font(0);
      font.setItalic(provisional);
      for (int c = 0; c < kColumns; ++c) {
        item->setForeground(
            c, provisional ? QBrush(l.pending ? grey.lighter(130) : grey) : QBrush(grey.darker(150)));
        item->setFont(c, font);
      }
    }
    // The same row, if it still shows the same action (a live action keeps
    // its place unless one before it is dropped).
    if (QTreeWidgetItem* item = steps_->topLevelItem(keep_row)) {
      if (item->text(kAction) == keep_action) steps_->setCurrentItem(item);
    }
    return;
  }
  int pending = 0;
  const auto& steps = draft_.steps();
  for (size_t i = 0; i < steps.size(); ++i) {
    const TaskStep& s = steps[i];
    if (s.review == ReviewState::kPending) ++pending;
    auto* item = new QTreeWidgetItem(steps_);
    item->setText(kIndex, QString::number(i + 1));
    item->setText(kAction, Text(s.action.ToString()));
    item->setText(
        kFrames, FramesText(s.provenance.recognized ? s.provenance.begin_frame : -1, s.provenance.end_frame));
    item->setText(kConfidence, !s.provenance.recognized ? QString()
                               : s.provenance.implied
                                   ? tr("implied")
                                   : QString::number(s.provenance.peak_confidence, 'f', 1));
    item->setText(kMargin, MarginText(s.provenance.runner_up, s.provenance.margin));
    item->setText(kProvenance, ProvenanceText(s));
    item->setText(kReview, Text(ReviewStateName(s.review)));
    item->setData(kIndex, kIdRole, s.id);
    item->setData(kIndex, kFrameRole, s.provenance.recognized ? s.provenance.begin_frame : -1);
    item->setToolTip(kAction, tr("Step id %1; recognised as %2")
                                  .arg(s.id)
                                  .arg(s.provenance.recognized ? Text(s.recognized_action.ToString())
                                                               : tr("nothing (inserted)")));
    item->setToolTip(kConfidence,
                     tr("Peak eq. (2) confidence; eq. (3) ratio %1").arg(s.provenance.conf_ratio, 0, 'f', 2));
    item->setToolTip(kMargin, tr("The lead over the runner-up reading when the action was recorded"));
    QColor background;
    if (s.review == ReviewState::kConfirmed) background = QColor(220, 240, 220);
    if (s.review == ReviewState::kEdited) background = QColor(220, 230, 250);
    if (!s.revised_from.name.empty() || s.added_by_revision) background = QColor(255, 243, 205);
    for (int c = 0; c < kColumns; ++c) {
      if (background.isValid()) item->setBackground(c, background);
      if (s.review == ReviewState::kRejected) {
        QFont font = item->font(c);
        font.setStrikeOut(true);
        item->setFont(c, font);
        item->setForeground(c, grey);
      }
    }
  }
  title_->setText(tr("Task review: %1 steps, %2 pending").arg(steps.size()).arg(pending));
  if (keep >= 0) {
    for (int i = 0; i < steps_->topLevelItemCount(); ++i) {
      if (steps_->topLevelItem(i)->data(kIndex, kIdRole).toInt() == keep) {
        steps_->setCurrentItem(steps_->topLevelItem(i));
      }
    }
  }
}

void ReviewPanel::RebuildRegistrations() {
  const QList<QTreeWidgetItem*> selected = registrations_->selectedItems();
  const int keep = selected.isEmpty() ? -1 : selected.front()->data(0, kIdRole).toInt();
  const QSignalBlocker block(registrations_);
  registrations_->clear();
  if (!reviewing_) {
    // Live: what the relevance stage registered so far, for the teacher to
    // review once the demonstration ends.
    for (const RegistrationEvent& e : live_registrations_) {
      auto* item = new QTreeWidgetItem(registrations_);
      item->setText(0, QString::number(e.block));
      item->setText(1, QString::number(e.frame));
      item->setText(2, tr("shake recognised"));
      item->setText(3, tr("live"));
      for (int c = 0; c < 4; ++c) item->setForeground(c, QColor(128, 128, 128));
    }
    return;
  }
  const auto& regs = draft_.registrations();
  for (size_t i = 0; i < regs.size(); ++i) {
    const Registration& r = regs[i];
    auto* item = new QTreeWidgetItem(registrations_);
    item->setText(0, QString::number(r.block));
    item->setText(1, r.frame >= 0 ? QString::number(r.frame) : QStringLiteral("—"));
    item->setText(2, r.by_teacher ? tr("added by the teacher") : tr("shake recognised"));
    item->setText(3, r.undone ? tr("removed") : r.confirmed ? tr("confirmed") : tr("registered"));
    item->setData(0, kIdRole, static_cast<int>(i));
    if (r.undone) {
      for (int c = 0; c < 4; ++c) item->setForeground(c, QColor(128, 128, 128));
    }
    if (static_cast<int>(i) == keep) registrations_->setCurrentItem(item);
  }
}

void ReviewPanel::UpdateButtons() {
  const TaskStep* s = reviewing_ ? draft_.Find(selected_step_id()) : nullptr;
  int at = -1;
  for (size_t i = 0; s && i < draft_.steps().size(); ++i) {
    if (draft_.steps()[i].id == s->id) at = static_cast<int>(i);
  }
  const int n = static_cast<int>(draft_.steps().size());
  confirm_->setEnabled(s != nullptr);
  reject_->setEnabled(s != nullptr);
  delete_->setEnabled(s != nullptr);
  relabel_->setEnabled(s != nullptr);
  insert_->setEnabled(reviewing_);
  up_->setEnabled(s != nullptr && at > 0);
  down_->setEnabled(s != nullptr && at >= 0 && at + 1 < n);
  primitive_->setEnabled(reviewing_);
  block_a_->setEnabled(reviewing_);
  OnPrimitiveChosen();
  const Registration* r = SelectedRegistration();
  confirm_registration_->setEnabled(r != nullptr && !r->undone);
  remove_registration_->setEnabled(r != nullptr && !r->undone);
  registration_block_->setEnabled(reviewing_);
  registration_frame_->setEnabled(reviewing_);
  add_registration_->setEnabled(reviewing_ && registration_block_->count() > 0);
}

}  // namespace heed::ui
