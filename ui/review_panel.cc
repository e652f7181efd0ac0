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
#include <QVBoxLayout>

#include "engine/hammer/primitive.h"
#include "engine/task/task_action.h"

namespace heed::ui {

namespace {

constexpr int kIdRole = Qt::UserRole;
constexpr int kFrameRole = Qt::UserRole + 1;

// The review state comes right after the action: it is what the teacher
// works through; the long provenance text goes last.
enum StepColumn {
  kIndex,
  kAction,
  kReview,
  kFrames,
  kConfidence,
  kMargin,
  kProvenance,
  kAgreement,
  kColumns
};
// A combined review's source row: the demonstration it names.
constexpr int kSourceRole = Qt::UserRole + 2;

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
  steps_->setHeaderLabels({tr("#"), tr("Action"), tr("Review"), tr("Frames"), tr("Confidence"), tr("Margin"),
                           tr("Provenance"), tr("Agreement")});
  steps_->setRootIsDecorated(false);
  // A combined review's agreement is read with the action: shown beside it.
  steps_->header()->moveSection(kAgreement, kAction + 1);
  steps_->setColumnHidden(kAgreement, true);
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

  // What needs a look first, and the rest in one go once nothing does.
  auto* attention_row = new QHBoxLayout;
  button(attention_row, &next_attention_, tr("Next to check"), "review_next_attention",
         tr("Select the next step that needs a look: questions first, then small margins and "
            "place ties a rule settled (F8)"));
  button(attention_row, &confirm_remaining_, tr("Confirm the rest"), "review_confirm_remaining",
         tr("Confirm every pending step as one undoable edit, once nothing needs a look (Ctrl+Enter)"));
  attention_row->addStretch(1);
  layout->addLayout(attention_row);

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
  questions_view_->setToolTip(
      tr("Where the recogniser was unsure: answer each with one click; the task "
         "keeps the recogniser's best reading until you do"));
  question_layout->addWidget(questions_view_);
  layout->addWidget(question_box, 1);

  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("review_message"));
  message_->setWordWrap(true);
  message_->setToolTip(tr("What the last review action said"));
  layout->addWidget(message_);

  undo_action_ = new QAction(tr("&Undo"), this);
  undo_action_->setShortcuts(QKeySequence::Undo);
  undo_action_->setShortcutContext(Qt::WindowShortcut);
  undo_action_->setToolTip(tr("Undo the last review edit (Ctrl+Z)"));
  redo_action_ = new QAction(tr("&Redo"), this);
  redo_action_->setShortcuts({QKeySequence(Qt::CTRL + Qt::SHIFT + Qt::Key_Z), QKeySequence::Redo});
  redo_action_->setShortcutContext(Qt::WindowShortcut);
  redo_action_->setToolTip(tr("Redo the last undone review edit (Ctrl+Shift+Z)"));
  connect(undo_action_, &QAction::triggered, this, &ReviewPanel::Undo);
  connect(redo_action_, &QAction::triggered, this, &ReviewPanel::Redo);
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
  shortcut(QKeySequence(Qt::Key_F8), &ReviewPanel::SelectNextNeedingAttention);
  shortcut(QKeySequence(Qt::CTRL + Qt::Key_Return), &ReviewPanel::ConfirmRemaining);
  shortcut(QKeySequence(Qt::CTRL + Qt::Key_Enter), &ReviewPanel::ConfirmRemaining);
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
  connect(next_attention_, &QPushButton::clicked, this, &ReviewPanel::SelectNextNeedingAttention);
  connect(confirm_remaining_, &QPushButton::clicked, this, &ReviewPanel::ConfirmRemaining);
  connect(steps_, &QTreeWidget::itemSelectionChanged, this, &ReviewPanel::OnStepSelected);
  connect(registrations_, &QTreeWidget::itemSelectionChanged, this, &ReviewPanel::OnRegistrationSelected);
  connect(primitive_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          &ReviewPanel::OnPrimitiveChosen);

  Rebuild();
}

ReviewPanel::~ReviewPanel() {
  if (session_) session_->SetObserver(nullptr);
}

const TaskDraft& ReviewPanel::draft() const {
  static const TaskDraft kNone;
  return session_ ? session_->draft() : kNone;
}

bool ReviewPanel::reviewing() const { return session_ && session_->reviewing(); }

void ReviewPanel::SetSession(ReviewSession* session) {
  if (session_) session_->SetObserver(nullptr);
  session_ = session;
  if (session_) session_->SetObserver([this](const ReviewChange& change) { OnSessionChanged(change); });
  ReviewChange began;
  began.began = true;
  OnSessionChanged(began);
}

void ReviewPanel::OnSessionChanged(const ReviewChange& change) {
  // A new draft is a review of its own: a combined one sets its agreement
  // after it has begun.
  if (change.began) agreement_.clear();
  if (change.began) {
    if (reviewing()) {
      const ReviewFolder* folder = session_->folder();
      ShowMessage(folder ? tr("Reviewing; every edit is saved in %1").arg(Text(folder->dir()))
                         : tr("Reviewing (edits are not saved to a review folder)"),
                  false);
    } else {
      message_->clear();
    }
  }
  Rebuild();
  UpdateHistoryActions();
  if (change.registrations && !change.began) {
    std::vector<int> removed;
    std::vector<RegistrationEvent> added;
    draft().RegistrationCorrections(&removed, &added);
    emit RegistrationsChanged(removed, added);
  }
  emit DraftChanged();
}

void ReviewPanel::UpdateHistoryActions() {
  const bool can_undo = session_ && session_->CanUndo();
  const bool can_redo = session_ && session_->CanRedo();
  undo_action_->setEnabled(can_undo);
  redo_action_->setEnabled(can_redo);
  undo_action_->setText(can_undo ? tr("&Undo %1").arg(Text(session_->undo_text())) : tr("&Undo"));
  redo_action_->setText(can_redo ? tr("&Redo %1").arg(Text(session_->redo_text())) : tr("&Redo"));
}

void ReviewPanel::Undo() {
  if (session_ && session_->CanUndo()) Say(session_->Undo());
}

void ReviewPanel::Redo() {
  if (session_ && session_->CanRedo()) Say(session_->Redo());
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
  if (!reviewing() && !unchanged) Rebuild();
}

void ReviewPanel::SetLiveRegistrations(const std::vector<RegistrationEvent>& registrations) {
  const bool unchanged = registrations.size() == live_registrations_.size();
  live_registrations_ = registrations;
  if (!reviewing() && !unchanged) RebuildRegistrations();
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

bool ReviewPanel::ApplyRecognition(const std::vector<RecognizedAction>& actions) {
  if (!session_)
    return Say(ReviewResult{ReviewStatus{ReviewCode::kNotReviewing, "the review has not begun yet"}, {}});
  return Say(session_->ApplyRecognition(actions));
}

int ReviewPanel::selected_step_id() const {
  const QList<QTreeWidgetItem*> items = steps_->selectedItems();
  if (items.isEmpty() || !reviewing()) return -1;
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

bool ReviewPanel::Say(const ReviewResult& result) {
  const ReviewStatus& st = result.status;
  if (st.code == ReviewCode::kNotRedecided) {
    ShowMessage(tr("The task could not be re-decided: %1").arg(Text(st.message)), true);
  } else {
    QString text = Text(st.message);
    if (!text.isEmpty()) text[0] = text[0].toUpper();
    ShowMessage(text, !st.ok());
  }
  return st.ok() || (st.code == ReviewCode::kNotRedecided && result.change.edits > 0);
}

bool ReviewPanel::Push(const QString& text, const std::vector<TaskEdit>& edits, bool redecide) {
  if (!session_)
    return Say(ReviewResult{ReviewStatus{ReviewCode::kNotReviewing, "the review has not begun yet"}, {}});
  return Say(session_->Apply(text.toStdString(), edits, redecide));
}

void ReviewPanel::ShowMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
}

void ReviewPanel::ConfirmSelected() {
  const TaskStep* s = draft().Find(selected_step_id());
  if (!s) return;
  TaskEdit e = MakeEdit(EditKind::kConfirm);
  e.step_id = s->id;
  // The next step takes the selection, so Enter walks down the list.
  int next = -1;
  const auto& steps = draft().steps();
  for (size_t i = 0; i + 1 < steps.size(); ++i) {
    if (steps[i].id == s->id) next = steps[i + 1].id;
  }
  if (Push(tr("Confirm %1").arg(Text(s->action.ToString())), {e}, false) && next >= 0) {
    SelectStep(next);
  }
}

void ReviewPanel::RejectOrDeleteSelected() {
  const TaskStep* s = draft().Find(selected_step_id());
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
  const TaskStep* s = draft().Find(selected_step_id());
  if (!s) return;
  TaskEdit e = MakeEdit(EditKind::kDelete);
  e.step_id = s->id;
  // The row below takes the selection, so Delete can be pressed again.
  int next = -1;
  const auto& steps = draft().steps();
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
  const TaskStep* s = draft().Find(selected_step_id());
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
  if (!reviewing()) return;
  TaskAction a;
  if (!ChosenAction(&a)) {
    ShowMessage(tr("Choose a primitive and its blocks first"), true);
    return;
  }
  int index = static_cast<int>(draft().steps().size());
  const int selected = selected_step_id();
  for (size_t i = 0; i < draft().steps().size(); ++i) {
    if (draft().steps()[i].id == selected) index = static_cast<int>(i) + 1;
  }
  TaskEdit e = MakeEdit(EditKind::kInsert);
  e.index = index;
  e.action = a;
  if (Push(tr("Insert %1").arg(Text(a.ToString())), {e}, false) &&
      index < static_cast<int>(draft().steps().size())) {
    SelectStep(draft().steps()[index].id);
  }
}

void ReviewPanel::MoveSelected(int delta) {
  const int id = selected_step_id();
  const auto& steps = draft().steps();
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
  if (items.isEmpty() || !reviewing()) return nullptr;
  const int index = items.front()->data(0, kIdRole).toInt();
  if (index < 0 || index >= static_cast<int>(draft().registrations().size())) return nullptr;
  return &draft().registrations()[index];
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
  if (!reviewing() || registration_block_->currentIndex() < 0) return;
  TaskEdit e = MakeEdit(EditKind::kRegister);
  e.block = registration_block_->currentData().toInt();
  e.frame = registration_frame_->value();
  Push(tr("Register block %1 at frame %2").arg(e.block).arg(e.frame), {e}, true);
}

void ReviewPanel::OnStepSelected() {
  UpdateButtons();
  const QList<QTreeWidgetItem*> items = steps_->selectedItems();
  if (items.isEmpty()) return;
  if (items.front()->parent()) {
    // A combined step's source: that demonstration's frames.
    emit SourceFramesRequested(items.front()->data(kIndex, kSourceRole).toInt(),
                               items.front()->data(kIndex, kFrameRole).toInt());
    return;
  }
  const int frame = items.front()->data(kIndex, kFrameRole).toInt();
  // The chosen action follows the selection, so a relabel is a small change.
  if (const TaskStep* s = draft().Find(selected_step_id())) {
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
  block_b_->setEnabled(place && reviewing());
}

void ReviewPanel::Rebuild() {
  RebuildBlockLists();
  RebuildSteps();
  RebuildRegistrations();
  RebuildQuestions();
  UpdateButtons();
}

void ReviewPanel::SetQuestions(const std::vector<Question>& questions) {
  if (session_) session_->SetQuestions(questions);
}

int ReviewPanel::open_questions() const { return session_ ? session_->open_questions() : 0; }

void ReviewPanel::SetAgreement(std::map<int, StepAgreement> by_step_id) {
  agreement_ = std::move(by_step_id);
  // The steps and their questions' marks together.
  RebuildSteps();
  RebuildQuestions();
  UpdateButtons();
}

bool ReviewPanel::AnswerQuestion(int index, int reading) {
  if (!session_) return false;
  return Say(session_->Answer(index, reading));
}

void ReviewPanel::SelectNextNeedingAttention() {
  if (!reviewing()) return;
  Attention next;
  if (!session_->NextNeedingAttention(selected_step_id(), &next)) {
    ShowMessage(draft().steps().empty() ? tr("Nothing to check")
                                        : tr("Nothing needs a look: Ctrl+Enter confirms the remaining steps"),
                false);
    return;
  }
  if (next.step_id >= 0) {
    SelectStep(next.step_id);
    steps_->setFocus();
  } else if (next.question >= 0) {
    // A question about a block, not a step: its row, and its frames.
    if (QTreeWidgetItem* item = questions_view_->topLevelItem(next.question))
      questions_view_->setCurrentItem(item);
    if (next.frame >= 0) emit SeekRequested(next.frame);
  }
  ShowMessage(tr("Check: %1 (%2)").arg(Text(AttentionReasonName(next.reason)), Text(next.why)), false);
}

void ReviewPanel::ConfirmRemaining() {
  if (!session_) return;
  const int keep = selected_step_id();
  if (Say(session_->ConfirmRemaining()) && keep >= 0) SelectStep(keep);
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
  static const std::vector<ReviewSession::AskedQuestion> kNone;
  const std::vector<ReviewSession::AskedQuestion>& questions = session_ ? session_->questions() : kNone;
  std::map<int, QString> asked_steps;
  for (const ReviewSession::AskedQuestion& a : questions) {
    if (a.step_id >= 0 && !a.answered) asked_steps[a.step_id] = Text(a.question.why);
  }
  for (int row = 0; row < steps_->topLevelItemCount(); ++row) {
    QTreeWidgetItem* item = steps_->topLevelItem(row);
    const auto found = asked_steps.find(item->data(kIndex, kIdRole).toInt());
    if (found == asked_steps.end()) continue;
    item->setText(kIndex, item->text(kIndex) + QStringLiteral(" ?"));
    item->setToolTip(kIndex, tr("The recogniser asks: %1").arg(found->second));
  }
  for (size_t i = 0; i < questions.size(); ++i) {
    const ReviewSession::AskedQuestion& a = questions[i];
    const Question& q = a.question;
    auto* item = new QTreeWidgetItem(questions_view_);
    int row = -1;
    const auto& steps = draft().steps();
    for (size_t k = 0; k < steps.size(); ++k) {
      if (steps[k].id == a.step_id) row = static_cast<int>(k);
    }
    item->setText(0, row >= 0       ? QString::number(row + 1)
                     : q.block >= 0 ? tr("block %1").arg(q.block)
                                    : QString());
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
      b->setEnabled(reviewing());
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
    for (const TaskStep& s : draft().steps()) {
      ids.insert(s.action.args.begin(), s.action.args.end());
      ids.insert(s.recognized_action.args.begin(), s.recognized_action.args.end());
    }
    for (const Registration& r : draft().registrations()) ids.insert(r.block);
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
  if (!reviewing()) {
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
  const auto& steps = draft().steps();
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
  // A combined review: each step's agreement, coloured, and the rows of
  // the demonstrations it came from.
  steps_->setColumnHidden(kAgreement, agreement_.empty());
  steps_->setRootIsDecorated(!agreement_.empty());
  for (int row = 0; row < steps_->topLevelItemCount() && !agreement_.empty(); ++row) {
    QTreeWidgetItem* item = steps_->topLevelItem(row);
    const auto found = agreement_.find(item->data(kIndex, kIdRole).toInt());
    if (found == agreement_.end()) {
      item->setText(kAgreement, tr("none"));
      item->setToolTip(kAgreement, tr("Not read by any demonstration: added in this review"));
      continue;
    }
    const StepAgreement& a = found->second;
    item->setText(kAgreement, tr("%1 of %2").arg(a.agreement).arg(a.of));
    const bool all = a.agreement == a.of;
    const bool majority = 2 * a.agreement > a.of;
    item->setBackground(kAgreement, all        ? QColor(190, 230, 190)
                                    : majority ? QColor(255, 222, 160)
                                               : QColor(245, 185, 185));
    item->setToolTip(kAgreement, tr("%1 of the %2 demonstrations read this step so%3; expand the step to see "
                                    "where each came from, select one to show its frames")
                                     .arg(a.agreement)
                                     .arg(a.of)
                                     .arg(all        ? QString()
                                          : majority ? tr(" (a majority)")
                                                     : tr(" (no majority)")));
    for (const StepSource& source : a.sources) {
      auto* child = new QTreeWidgetItem(item);
      child->setText(kAction, source.label);
      child->setText(kFrames, FramesText(source.frame, source.end_frame));
      child->setFirstColumnSpanned(false);
      child->setData(kIndex, kIdRole, -1);
      child->setData(kIndex, kFrameRole, source.frame);
      child->setData(kIndex, kSourceRole, source.demonstration);
      child->setToolTip(kAction, tr("Show this demonstration's frames of the step"));
      child->setForeground(kAction, QColor(60, 60, 140));
    }
  }
  // The steps that want a look before the rest is confirmed in one go.
  const std::vector<Attention> attention = session_->NeedingAttention();
  for (const Attention& at : attention) {
    if (at.reason == AttentionReason::kQuestion) continue;  // marked "?" with its question
    for (int row = 0; row < steps_->topLevelItemCount(); ++row) {
      QTreeWidgetItem* item = steps_->topLevelItem(row);
      if (item->data(kIndex, kIdRole).toInt() != at.step_id) continue;
      item->setText(kIndex, item->text(kIndex) + QStringLiteral(" !"));
      item->setToolTip(
          kIndex, tr("Check this step: %1 (%2)").arg(Text(AttentionReasonName(at.reason)), Text(at.why)));
      item->setForeground(kMargin, QColor(170, 90, 0));
    }
  }
  title_->setText(attention.empty() ? tr("Task review: %1 steps, %2 pending").arg(steps.size()).arg(pending)
                                    : tr("Task review: %1 steps, %2 pending, %3 to check (F8)")
                                          .arg(steps.size())
                                          .arg(pending)
                                          .arg(attention.size()));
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
  if (!reviewing()) {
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
  const auto& regs = draft().registrations();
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
  const TaskStep* s = reviewing() ? draft().Find(selected_step_id()) : nullptr;
  int at = -1;
  for (size_t i = 0; s && i < draft().steps().size(); ++i) {
    if (draft().steps()[i].id == s->id) at = static_cast<int>(i);
  }
  const int n = static_cast<int>(draft().steps().size());
  confirm_->setEnabled(s != nullptr);
  reject_->setEnabled(s != nullptr);
  delete_->setEnabled(s != nullptr);
  relabel_->setEnabled(s != nullptr);
  insert_->setEnabled(reviewing());
  up_->setEnabled(s != nullptr && at > 0);
  down_->setEnabled(s != nullptr && at >= 0 && at + 1 < n);
  primitive_->setEnabled(reviewing());
  block_a_->setEnabled(reviewing());
  OnPrimitiveChosen();
  const Registration* r = SelectedRegistration();
  confirm_registration_->setEnabled(r != nullptr && !r->undone);
  remove_registration_->setEnabled(r != nullptr && !r->undone);
  registration_block_->setEnabled(reviewing());
  registration_frame_->setEnabled(reviewing());
  add_registration_->setEnabled(reviewing() && registration_block_->count() > 0);
  const bool attention = reviewing() && !session_->NeedingAttention().empty();
  const bool pending =
      reviewing() && std::any_of(draft().steps().begin(), draft().steps().end(),
                                 [](const TaskStep& t) { return t.review == ReviewState::kPending; });
  next_attention_->setEnabled(attention);
  confirm_remaining_->setEnabled(!attention && pending);
}

}  // namespace heed::ui
