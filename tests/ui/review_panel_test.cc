#include "ui/review_panel.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <QTreeWidget>

#include "engine/pipeline/review_recognition.h"
#include "tests/engine/hammer/synthetic_demo.h"
#include "tests/support/temp_dir.h"

namespace heed::ui {
namespace {

// The step list's columns: #, action, review, frames, confidence, margin,
// provenance.
constexpr int kReviewColumn = 2;
constexpr int kFramesColumn = 3;
constexpr int kProvenanceColumn = 6;

RecognizedAction Rec(const std::string& name, std::vector<int> args, int begin) {
  RecognizedAction a;
  a.name = name;
  a.args = std::move(args);
  a.begin_frame = begin;
  a.lead_frame = begin + 5;
  a.end_frame = begin + 20;
  a.peak_confidence = 57;
  a.conf_ratio = 5;
  return a;
}

// The second shared example's shape: block 1 carried and placed beside
// block 4, which the teacher registered by shaking it.
TaskDraft Task2Draft() {
  return TaskDraft::FromRecognition("task2",
                                    {Rec("moveUp", {1}, 10), Rec("moveRight", {1}, 40),
                                     Rec("moveDown", {1}, 80), Rec("placeRightOf", {1, 4}, 100)},
                                    {RegistrationEvent{4, 30, 1.0}});
}

std::vector<std::string> Actions(const TaskDraft& d) {
  std::vector<std::string> out;
  for (const TaskStep& s : d.steps()) out.push_back(s.action.ToString());
  return out;
}

class ReviewPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    panel_.resize(900, 600);
    panel_.SetBlocks({1, 2, 3, 4});
    session_.Begin(Task2Draft());
    panel_.SetSession(&session_);
    panel_.show();
    QApplication::setActiveWindow(&panel_);
    ASSERT_TRUE(QTest::qWaitForWindowActive(&panel_));
    steps_ = panel_.findChild<QTreeWidget*>("review_steps");
    registrations_ = panel_.findChild<QTreeWidget*>("review_registrations");
    ASSERT_NE(steps_, nullptr);
    ASSERT_NE(registrations_, nullptr);
  }

  // Selects row `row` of the step list by clicking it, as the teacher does.
  void ClickStep(int row) {
    QTreeWidgetItem* item = steps_->topLevelItem(row);
    ASSERT_NE(item, nullptr);
    const QRect rect = steps_->visualItemRect(item);
    QTest::mouseClick(steps_->viewport(), Qt::LeftButton, Qt::NoModifier, rect.center());
    steps_->setFocus();
  }

  void Click(const char* name) {
    auto* button = panel_.findChild<QPushButton*>(name);
    ASSERT_NE(button, nullptr) << name;
    ASSERT_TRUE(button->isEnabled()) << name;
    QTest::mouseClick(button, Qt::LeftButton);
  }

  void Choose(const char* combo_name, const QString& text) {
    auto* combo = panel_.findChild<QComboBox*>(combo_name);
    ASSERT_NE(combo, nullptr) << combo_name;
    const int at = combo->findText(text);
    ASSERT_GE(at, 0) << text.toStdString();
    combo->setCurrentIndex(at);
  }

  // Declared first: the panel observes it to the end.
  ReviewSession session_;
  ReviewPanel panel_;
  QTreeWidget* steps_ = nullptr;
  QTreeWidget* registrations_ = nullptr;
};

TEST_F(ReviewPanelTest, EnterConfirmsAndWalksDownToAnApprovedTask) {
  ClickStep(0);
  for (int i = 0; i < 4; ++i) QTest::keyClick(steps_, Qt::Key_Return);
  for (const TaskStep& s : panel_.draft().steps()) EXPECT_EQ(s.review, ReviewState::kConfirmed);
  ApprovedTask task;
  ASSERT_TRUE(panel_.draft().Approve(&task).ok());
  ASSERT_EQ(task.steps.size(), 4u);
  EXPECT_EQ(task.steps[3].ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(task.registered, std::vector<int>({4}));
  EXPECT_EQ(steps_->topLevelItem(2)->text(kReviewColumn), "confirmed");
}

TEST_F(ReviewPanelTest, RelabelFromTheListsChangesTheTask) {
  ClickStep(3);
  Choose("review_primitive", "placeLeftOf");
  Choose("review_block_a", "block 1");
  Choose("review_block_b", "block 3");
  Click("review_relabel");
  const TaskStep& s = panel_.draft().steps()[3];
  EXPECT_EQ(s.action.ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(s.recognized_action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(s.review, ReviewState::kEdited);
  EXPECT_TRUE(steps_->topLevelItem(3)->text(kProvenanceColumn).contains("relabelled"));
  // A move takes one block: the second list is off.
  Choose("review_primitive", "moveUp");
  EXPECT_FALSE(panel_.findChild<QComboBox*>("review_block_b")->isEnabled());
}

TEST_F(ReviewPanelTest, InsertDeleteAndRejectByKey) {
  ClickStep(1);
  Choose("review_primitive", "moveUp");
  Choose("review_block_a", "block 2");
  QTest::keyClick(steps_, Qt::Key_Insert);
  ASSERT_EQ(panel_.draft().steps().size(), 5u);
  const TaskStep inserted = panel_.draft().steps()[2];
  EXPECT_EQ(inserted.action.ToString(), "moveUp(2)");
  EXPECT_FALSE(inserted.provenance.recognized);
  EXPECT_EQ(panel_.selected_step_id(), inserted.id);
  EXPECT_EQ(steps_->topLevelItem(2)->text(kProvenanceColumn), "inserted by the teacher");

  // Delete on a recognised step rejects it; on an inserted one deletes it.
  const int right = panel_.draft().steps()[1].id;
  ClickStep(1);
  QTest::keyClick(steps_, Qt::Key_Delete);
  EXPECT_EQ(panel_.draft().Find(right)->review, ReviewState::kRejected);
  panel_.SelectStep(inserted.id);
  QTest::keyClick(steps_, Qt::Key_Delete);
  EXPECT_EQ(panel_.draft().Find(inserted.id), nullptr);
  ClickStep(0);
  QTest::keyClick(steps_, Qt::Key_Delete, Qt::ShiftModifier);
  EXPECT_EQ(Actions(panel_.draft()),
            std::vector<std::string>({"moveRight(1)", "moveDown(1)", "placeRightOf(1,4)"}));

  TaskDraft d = panel_.draft();
  ASSERT_TRUE(d.Confirm(d.steps()[1].id).ok());
  ASSERT_TRUE(d.Confirm(d.steps()[2].id).ok());
  ApprovedTask task;
  ASSERT_TRUE(d.Approve(&task).ok());
  ASSERT_EQ(task.steps.size(), 2u) << "the rejected step is left out";
  EXPECT_EQ(task.steps[0].ToString(), "moveDown(1)");
}

TEST_F(ReviewPanelTest, ReorderByButtonAndKey) {
  ClickStep(2);
  Click("review_up");
  EXPECT_EQ(Actions(panel_.draft()),
            std::vector<std::string>({"moveUp(1)", "moveDown(1)", "moveRight(1)", "placeRightOf(1,4)"}));
  QTest::keyClick(steps_, Qt::Key_Up, Qt::ControlModifier);
  EXPECT_EQ(panel_.draft().steps()[0].action.ToString(), "moveDown(1)");
  EXPECT_FALSE(panel_.findChild<QPushButton*>("review_up")->isEnabled());
  QTest::keyClick(steps_, Qt::Key_Down, Qt::ControlModifier);
  EXPECT_EQ(Actions(panel_.draft()),
            std::vector<std::string>({"moveUp(1)", "moveDown(1)", "moveRight(1)", "placeRightOf(1,4)"}));
}

TEST_F(ReviewPanelTest, UndoAndRedoWalkTheDraftAndItsJournal) {
  const std::string dir = testing::FreshTempDir("review_panel");
  ReviewInfo info;
  info.source_spec = "task2.json";
  nlohmann::json recognition = {{"actions", nlohmann::json::array()},
                                {"registrations", {{{"block", 4}, {"frame", 30}}}}};
  const TaskDraft recognised = Task2Draft();
  for (const TaskStep& s : recognised.steps()) {
    RecognizedAction a = Rec(s.action.name, s.action.args, s.provenance.begin_frame);
    recognition["actions"].push_back(RecognizedActionToJson(a));
  }
  ASSERT_TRUE(session_.Create(dir, info, recognition).ok());

  ClickStep(0);
  QTest::keyClick(steps_, Qt::Key_Return);  // confirm moveUp(1)
  ClickStep(1);
  QTest::keyClick(steps_, Qt::Key_Delete);  // reject moveRight(1)
  EXPECT_EQ(session_.history_size(), 2);
  EXPECT_EQ(panel_.undo_action()->text(), "&Undo Reject moveRight(1)");
  QTest::keyClick(steps_, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(panel_.draft().steps()[1].review, ReviewState::kPending);
  EXPECT_EQ(panel_.draft().steps()[0].review, ReviewState::kConfirmed);
  panel_.undo_action()->trigger();
  EXPECT_EQ(panel_.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_FALSE(panel_.draft().CanUndo());
  QTest::keyClick(steps_, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(panel_.draft().steps()[0].review, ReviewState::kConfirmed);
  EXPECT_EQ(panel_.draft().steps()[1].review, ReviewState::kPending);
  EXPECT_TRUE(panel_.draft().CanRedo());
  EXPECT_EQ(session_.folder()->journal_lines(), 5);  // confirm, reject, undo, undo, redo

  // The window closed here: the folder reopens to the same draft, and the
  // history holds the journalled edits, redo included.
  ReviewSession reopened;
  ASSERT_TRUE(reopened.Open(dir).ok());
  ReviewPanel again;
  again.SetSession(&reopened);
  EXPECT_EQ(again.draft().steps()[0].review, ReviewState::kConfirmed);
  EXPECT_EQ(reopened.history_index(), 1);
  EXPECT_TRUE(again.redo_action()->isEnabled());
  again.redo_action()->trigger();
  EXPECT_EQ(again.draft().steps()[1].review, ReviewState::kRejected);
  again.undo_action()->trigger();
  again.undo_action()->trigger();
  EXPECT_EQ(again.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(reopened.folder()->journal_lines(), 8);
  again.SetSession(nullptr);
  std::filesystem::remove_all(dir);
}

TEST_F(ReviewPanelTest, RemovingARegistrationReDecidesThePlace) {
  // LIVE's RecognizeAgain in miniature: with block 4 registered the
  // eq. (3) tie-break reads placeRightOf(1,4), without it placeLeftOf(1,3).
  int calls = 0;
  session_.SetRecognizer([&calls](const std::vector<int>& removed,
                                  const std::vector<RegistrationEvent>& added,
                                  std::vector<RecognizedAction>* actions) {
    ++calls;
    bool four = std::find(removed.begin(), removed.end(), 4) == removed.end();
    for (const RegistrationEvent& r : added) four = four || r.block == 4;
    *actions = {Rec("moveUp", {1}, 10), Rec("moveRight", {1}, 40), Rec("moveDown", {1}, 80),
                four ? Rec("placeRightOf", {1, 4}, 100) : Rec("placeLeftOf", {1, 3}, 101)};
    return Status::Ok();
  });
  QSignalSpy changed(&panel_, &ReviewPanel::RegistrationsChanged);
  QSignalSpy seeks(&panel_, &ReviewPanel::SeekRequested);
  const QRect row = registrations_->visualItemRect(registrations_->topLevelItem(0));
  QTest::mouseClick(registrations_->viewport(), Qt::LeftButton, Qt::NoModifier, row.center());
  ASSERT_EQ(seeks.count(), 1);
  EXPECT_EQ(seeks.back().at(0).toInt(), 30) << "a registration seeks to its frame";
  Click("review_remove_registration");

  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(panel_.draft().registered().empty());
  EXPECT_TRUE(panel_.draft().registrations()[0].undone);
  const TaskStep& place = panel_.draft().steps()[3];
  EXPECT_EQ(place.action.ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(place.revised_from.ToString(), "placeRightOf(1,4)");
  EXPECT_TRUE(steps_->topLevelItem(3)->text(kProvenanceColumn).contains("was placeRightOf(1,4)"));
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.back().at(0).value<std::vector<int>>(), std::vector<int>({4}));
  EXPECT_EQ(registrations_->topLevelItem(0)->text(3), "removed");

  // One undo step takes back the removal and the re-decision together.
  panel_.undo_action()->trigger();
  EXPECT_EQ(panel_.draft().registered(), std::vector<int>({4}));
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(calls, 1) << "undo replays, it does not re-decide";

  // Adding a registration back (block 4 at frame 35) re-decides again.
  panel_.undo_action()->trigger();  // nothing left: harmless
  Click("review_remove_registration");
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeLeftOf(1,3)");
  Choose("review_registration_block", "block 4");
  panel_.findChild<QSpinBox*>("review_registration_frame")->setValue(35);
  Click("review_add_registration");
  EXPECT_EQ(panel_.draft().registered(), std::vector<int>({4}));
  EXPECT_EQ(panel_.draft().registrations().back().frame, 35);
  EXPECT_TRUE(panel_.draft().registrations().back().by_teacher);
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  ApprovedTask task;
  TaskDraft d = panel_.draft();
  for (const TaskStep& s : panel_.draft().steps()) ASSERT_TRUE(d.Confirm(s.id).ok());
  ASSERT_TRUE(d.Approve(&task).ok());
  EXPECT_EQ(task.registered, std::vector<int>({4}));
  EXPECT_EQ(task.steps.back().ToString(), "placeRightOf(1,4)");
}

TEST_F(ReviewPanelTest, SelectingAStepSeeksToItsBeginFrame) {
  QSignalSpy seeks(&panel_, &ReviewPanel::SeekRequested);
  ClickStep(2);
  ASSERT_EQ(seeks.count(), 1);
  EXPECT_EQ(seeks.back().at(0).toInt(), 80);
  ClickStep(3);
  EXPECT_EQ(seeks.back().at(0).toInt(), 100);
  EXPECT_EQ(steps_->topLevelItem(3)->text(kFramesColumn), QString::fromUtf8("100–120"));
}

TEST_F(ReviewPanelTest, ARefusedEditSaysWhyAndPushesNothing) {
  ClickStep(3);
  Choose("review_primitive", "placeLeftOf");
  Choose("review_block_a", "block 1");
  Choose("review_block_b", "block 1");
  Click("review_relabel");
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");
  EXPECT_EQ(session_.history_size(), 0);
  EXPECT_TRUE(panel_.message().contains("two different blocks")) << panel_.message().toStdString();
}

// The real re-decision (LIVE's RecognizeAgain) behind the panel, on the
// hand-made Fig. 5(d) demonstration: block 1 comes to rest between block 4
// (registered by its shake) and block 3. The teacher removes the
// registration in the list; the place is decided again, the other way.
TEST(ReviewPanelRedecide, RemovingTheShakenRegistrationDecidesFig5dAgain) {
  synthetic::SyntheticDemo demo = synthetic::Task2Desk();
  demo.SetAlwaysRelevant({3});
  demo.SetTrv(3, 80);
  demo.SetTrv(4, 15);
  synthetic::ScriptTask2(demo, 0.012);
  std::vector<RecordedFrame> frames;
  for (const synthetic::DemoFrame& f : demo.Render(16)) {
    RecordedFrame r;
    r.world = f.world;
    r.relevance = f.relevance;
    frames.push_back(r);
  }
  const PipelineOptions options;
  const RecognitionSummary recorded = RecognizeAgain(frames, options, {});
  ASSERT_FALSE(recorded.actions.empty());
  ASSERT_EQ(recorded.actions.back().ToString(), "placeRightOf(1,4)");

  ReviewSession session;
  ReviewPanel panel;
  session.Begin(TaskDraft::FromRecognition("task2", recorded.actions, recorded.registrations));
  panel.SetSession(&session);
  session.SetRecognizer([&](const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
                            std::vector<RecognizedAction>* actions) {
    *actions = RecognizeAgain(frames, options, RegistrationOverride{removed, added}).actions;
    return Status::Ok();
  });
  const std::vector<std::string> before = Actions(panel.draft());
  auto* registrations = panel.findChild<QTreeWidget*>("review_registrations");
  ASSERT_EQ(registrations->topLevelItemCount(), 1);
  registrations->setCurrentItem(registrations->topLevelItem(0));
  QTest::mouseClick(panel.findChild<QPushButton*>("review_remove_registration"), Qt::LeftButton);

  const std::vector<std::string> after = Actions(panel.draft());
  ASSERT_EQ(after.size(), before.size());
  EXPECT_EQ(after.back(), "placeLeftOf(1,3)");
  EXPECT_EQ(std::vector<std::string>(after.begin(), after.end() - 1),
            std::vector<std::string>(before.begin(), before.end() - 1))
      << "only the tie changed";
  EXPECT_EQ(panel.draft().steps().back().revised_from.ToString(), "placeRightOf(1,4)");
  TaskDraft reviewed = panel.draft();
  for (const TaskStep& s : panel.draft().steps()) ASSERT_TRUE(reviewed.Confirm(s.id).ok());
  ApprovedTask task;
  ASSERT_TRUE(reviewed.Approve(&task).ok());
  EXPECT_TRUE(task.registered.empty());
  EXPECT_EQ(task.steps.back().ToString(), "placeLeftOf(1,3)");

  panel.undo_action()->trigger();
  EXPECT_EQ(Actions(panel.draft()), before);
  EXPECT_EQ(panel.draft().registered(), std::vector<int>({4}));
}

TEST(ReviewPanelLive, LiveActionsAreGreyedAndNotEditable) {
  ReviewSession session;
  ReviewPanel panel;
  panel.SetSession(&session);
  LiveAction confirmed{Rec("moveUp", {1}, 10), LiveActionStatus::kConfirmed, false};
  LiveAction provisional{Rec("moveRight", {1}, 40), LiveActionStatus::kProvisional, true};
  panel.SetLiveActions({confirmed, provisional});
  auto* steps = panel.findChild<QTreeWidget*>("review_steps");
  ASSERT_EQ(steps->topLevelItemCount(), 2);
  EXPECT_TRUE(steps->topLevelItem(1)->text(kReviewColumn).startsWith("provisional"));
  EXPECT_TRUE(steps->topLevelItem(1)->font(1).italic());
  EXPECT_FALSE(steps->topLevelItem(0)->font(1).italic());
  EXPECT_FALSE(panel.reviewing());
  QSignalSpy seeks(&panel, &ReviewPanel::SeekRequested);
  steps->setCurrentItem(steps->topLevelItem(1));
  EXPECT_EQ(seeks.count(), 1) << "a live action still shows its frames";
  // The next frames bring another action; the selection stays.
  LiveAction later{Rec("moveDown", {1}, 80), LiveActionStatus::kProvisional, false};
  panel.SetLiveActions({confirmed, provisional, later});
  ASSERT_EQ(steps->topLevelItemCount(), 3);
  ASSERT_NE(steps->currentItem(), nullptr);
  EXPECT_EQ(steps->currentItem()->text(1), "moveRight(1)");
  EXPECT_EQ(seeks.count(), 1) << "keeping the selection does not seek again";
  EXPECT_FALSE(panel.findChild<QPushButton*>("review_confirm")->isEnabled());
  panel.ConfirmSelected();
  EXPECT_FALSE(panel.ApplyRecognition({Rec("moveUp", {1}, 10)}));

  // The review begins: the draft replaces the live list.
  session.Begin(Task2Draft());
  EXPECT_EQ(steps->topLevelItemCount(), 4);
  panel.SetLiveActions({confirmed});
  EXPECT_EQ(steps->topLevelItemCount(), 4);
}

TEST(ReviewPanelLive, RecognisedShakesAreListedBeforeTheReviewBegins) {
  ReviewSession session;
  ReviewPanel panel;
  panel.SetSession(&session);
  auto* registrations = panel.findChild<QTreeWidget*>("review_registrations");
  ASSERT_NE(registrations, nullptr);
  EXPECT_EQ(registrations->topLevelItemCount(), 0);
  RegistrationEvent shaken;
  shaken.block = 4;
  shaken.frame = 134;
  panel.SetLiveRegistrations({shaken});
  ASSERT_EQ(registrations->topLevelItemCount(), 1);
  EXPECT_EQ(registrations->topLevelItem(0)->text(0), "4");
  EXPECT_EQ(registrations->topLevelItem(0)->text(1), "134");
  EXPECT_EQ(registrations->topLevelItem(0)->text(3), "live");
  EXPECT_FALSE(panel.findChild<QPushButton*>("review_remove_registration")->isEnabled());
  // The review begins: the draft's registrations replace the live ones.
  session.Begin(TaskDraft::FromRecognition("t", {}, {}));
  EXPECT_EQ(registrations->topLevelItemCount(), 0);
  panel.SetLiveRegistrations({shaken, shaken});
  EXPECT_EQ(registrations->topLevelItemCount(), 0);
}

TEST(ReviewPanelTooltips, EveryControlHasOne) {
  ReviewPanel panel;
  for (QWidget* w : panel.findChildren<QWidget*>()) {
    if (qobject_cast<QPushButton*>(w) || qobject_cast<QComboBox*>(w) || qobject_cast<QSpinBox*>(w) ||
        qobject_cast<QTreeWidget*>(w)) {
      EXPECT_FALSE(w->toolTip().isEmpty()) << w->objectName().toStdString();
    }
  }
}

// Review navigation (issue 26, "Eleven Enters"): F8 goes to the steps that
// need a look, questions first, then small margins and a place tie a rule
// settled; Ctrl+Enter confirms the rest as one undo step, but only once
// nothing needs a look.
TEST(ReviewPanelNavigation, F8GoesToWhatNeedsALookAndCtrlEnterConfirmsTheRest) {
  auto with = [](RecognizedAction a, const std::string& runner_up, double margin) {
    a.runner_up = runner_up;
    a.margin = margin;
    return a;
  };
  // moveRight(1) led by 12 of 57, the place by 0.0 (Fig. 5(d)'s tie).
  ReviewSession session;
  session.Begin(TaskDraft::FromRecognition(
      "task2",
      {with(Rec("moveUp", {1}, 10), "moveRight(1)", 50), with(Rec("moveRight", {1}, 40), "moveUp(1)", 12),
       with(Rec("moveDown", {1}, 80), "moveLeft(1)", 50),
       with(Rec("placeRightOf", {1, 4}, 100), "placeLeftOf(1,3)", 0)},
      {RegistrationEvent{4, 30, 1.0}}));
  ReviewPanel panel;
  panel.SetSession(&session);
  Question question;
  question.kind = "action";
  question.step = 2;
  question.begin_frame = 80;
  question.end_frame = 100;
  question.readings = {"moveDown(1)", "moveLeft(1)", "none"};
  question.why = "its model barely led";
  panel.SetQuestions({question});
  panel.resize(900, 600);
  panel.show();
  QApplication::setActiveWindow(&panel);
  ASSERT_TRUE(QTest::qWaitForWindowActive(&panel));
  auto* steps = panel.findChild<QTreeWidget*>("review_steps");
  auto* confirm_rest = panel.findChild<QPushButton*>("review_confirm_remaining");
  auto* next = panel.findChild<QPushButton*>("review_next_attention");
  ASSERT_NE(confirm_rest, nullptr);
  ASSERT_NE(next, nullptr);
  steps->setFocus();
  EXPECT_TRUE(panel.findChild<QLabel*>("review_title")->text().contains("3 to check"));
  EXPECT_TRUE(steps->topLevelItem(1)->text(0).endsWith("!"));
  EXPECT_TRUE(steps->topLevelItem(3)->text(0).endsWith("!"));
  EXPECT_TRUE(next->isEnabled());
  EXPECT_FALSE(confirm_rest->isEnabled());

  QSignalSpy seeks(&panel, &ReviewPanel::SeekRequested);
  QTest::keyClick(steps, Qt::Key_F8);
  EXPECT_EQ(panel.selected_step_id(), session.draft().steps()[2].id) << "the question first";
  ASSERT_GE(seeks.count(), 1);
  EXPECT_EQ(seeks.back().at(0).toInt(), 80);
  QTest::keyClick(steps, Qt::Key_F8);
  EXPECT_EQ(panel.selected_step_id(), session.draft().steps()[1].id) << "then the small margin";
  QTest::keyClick(steps, Qt::Key_F8);
  EXPECT_EQ(panel.selected_step_id(), session.draft().steps()[3].id) << "then the tie";
  EXPECT_TRUE(panel.message().contains("+0.0 over placeLeftOf(1,3)")) << panel.message().toStdString();

  // Not yet: three steps need a look.
  QTest::keyClick(steps, Qt::Key_Return, Qt::ControlModifier);
  EXPECT_EQ(session.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_TRUE(panel.message().contains("need a look first")) << panel.message().toStdString();

  // Each looked at: the question answered, the others confirmed by Enter.
  QTest::mouseClick(panel.findChild<QPushButton*>("review_answer_0_0"), Qt::LeftButton);
  steps->setFocus();
  panel.SelectStep(session.draft().steps()[1].id);
  QTest::keyClick(steps, Qt::Key_Return);
  panel.SelectStep(session.draft().steps()[3].id);
  QTest::keyClick(steps, Qt::Key_Return);
  EXPECT_FALSE(next->isEnabled());
  EXPECT_TRUE(confirm_rest->isEnabled());
  const int before = session.history_index();
  QTest::keyClick(steps, Qt::Key_Return, Qt::ControlModifier);
  for (const TaskStep& s : session.draft().steps()) EXPECT_EQ(s.review, ReviewState::kConfirmed);
  EXPECT_EQ(session.history_index(), before + 1) << "one undo step";
  EXPECT_FALSE(confirm_rest->isEnabled());
  ApprovedTask task;
  EXPECT_TRUE(session.draft().Approve(&task).ok());
  panel.undo_action()->trigger();
  EXPECT_EQ(session.draft().steps()[0].review, ReviewState::kPending);
  EXPECT_EQ(session.draft().steps()[3].review, ReviewState::kConfirmed);
}

// A combined review (issue 27): each step's agreement in its own column,
// coloured by how many demonstrations read it so, with a row per
// demonstration it came from that asks for that demonstration's frames.
TEST_F(ReviewPanelTest, ACombinedReviewShowsEachStepsAgreementAndLeadsToItsSources) {
  constexpr int kAgreementColumn = 7;
  EXPECT_TRUE(steps_->isColumnHidden(kAgreementColumn)) << "a review of one demonstration has no agreement";
  const std::vector<TaskStep>& steps = panel_.draft().steps();
  std::map<int, StepAgreement> agreement;
  agreement[steps[0].id] = {3,
                            3,
                            {{0, "demonstration 1: step 1", 10},
                             {1, "demonstration 2: step 1", 14},
                             {2, "demonstration 3: step 1", 9}}};
  agreement[steps[1].id] = {2, 3, {{0, "demonstration 1: step 2", 40}, {2, "demonstration 3: step 2", 38}}};
  agreement[steps[2].id] = {1, 3, {{1, "demonstration 2: step 3", 85}}};
  panel_.SetAgreement(agreement);
  ASSERT_FALSE(steps_->isColumnHidden(kAgreementColumn));
  // Beside the action, where it is read with it.
  EXPECT_EQ(steps_->header()->visualIndex(kAgreementColumn), 2);
  EXPECT_EQ(steps_->topLevelItem(0)->text(kAgreementColumn), "3 of 3");
  EXPECT_EQ(steps_->topLevelItem(1)->text(kAgreementColumn), "2 of 3");
  EXPECT_EQ(steps_->topLevelItem(2)->text(kAgreementColumn), "1 of 3");
  EXPECT_EQ(steps_->topLevelItem(3)->text(kAgreementColumn), "none");
  // Green for all, amber for a majority, red for none: three colours.
  const QColor all = steps_->topLevelItem(0)->background(kAgreementColumn).color();
  const QColor majority = steps_->topLevelItem(1)->background(kAgreementColumn).color();
  const QColor split = steps_->topLevelItem(2)->background(kAgreementColumn).color();
  EXPECT_GT(all.green(), all.red());
  EXPECT_GT(majority.red(), majority.blue());
  EXPECT_GT(split.red(), split.green() + 40);
  EXPECT_NE(all, majority);
  EXPECT_NE(majority, split);
  // Each source a row under its step; choosing one asks for its frames.
  ASSERT_EQ(steps_->topLevelItem(0)->childCount(), 3);
  ASSERT_EQ(steps_->topLevelItem(1)->childCount(), 2);
  EXPECT_EQ(steps_->topLevelItem(1)->child(1)->text(1), "demonstration 3: step 2");
  QSignalSpy sources(&panel_, &ReviewPanel::SourceFramesRequested);
  QSignalSpy seeks(&panel_, &ReviewPanel::SeekRequested);
  steps_->setCurrentItem(steps_->topLevelItem(1)->child(1));
  ASSERT_EQ(sources.count(), 1);
  EXPECT_EQ(sources.front().at(0).toInt(), 2);
  EXPECT_EQ(sources.front().at(1).toInt(), 38);
  EXPECT_EQ(seeks.count(), 0) << "a source row is another demonstration's frames, not this timeline's";
  EXPECT_EQ(panel_.selected_step_id(), -1) << "a source row is not a step to edit";
  // The agreement survives edits and goes with a new review.
  ClickStep(0);
  Click("review_confirm");
  EXPECT_EQ(steps_->topLevelItem(0)->text(kAgreementColumn), "3 of 3");
  session_.Begin(Task2Draft());
  EXPECT_TRUE(panel_.agreement().empty());
  EXPECT_TRUE(steps_->isColumnHidden(kAgreementColumn));
}

}  // namespace
}  // namespace heed::ui

int main(int argc, char** argv) {
  // Headless: no display needed, for CTest's discovery run too.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

namespace heed::ui {
namespace {

// The recogniser's questions are listed with one button per reading, their
// steps marked "?", and one click answers each: the other place reading
// relabels the step (Fig. 5(d)), "bump" agrees and changes nothing, an
// action read from a bump is inserted where the bump was; undo takes an
// answer's edit back.
TEST_F(ReviewPanelTest, QuestionsAreAnsweredWithOneClick) {
  Question place;
  place.kind = "place";
  place.step = 3;
  place.begin_frame = 100;
  place.end_frame = 120;
  place.readings = {"placeRightOf(1,4)", "placeLeftOf(1,3)"};
  place.why = "close";
  Question bump;
  bump.kind = "bump";
  bump.block = 2;
  bump.begin_frame = 60;
  bump.end_frame = 70;
  bump.readings = {"bump", "moveLeft(2)"};
  bump.why = "slid";
  panel_.SetQuestions({bump, place});
  auto* view = panel_.findChild<QTreeWidget*>("review_questions");
  ASSERT_NE(view, nullptr);
  ASSERT_EQ(view->topLevelItemCount(), 2);
  EXPECT_EQ(panel_.open_questions(), 2);
  EXPECT_TRUE(steps_->topLevelItem(3)->text(0).endsWith("?"));

  Click("review_answer_1_1");  // placeLeftOf(1,3)
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeLeftOf(1,3)");
  EXPECT_EQ(panel_.open_questions(), 1);
  EXPECT_FALSE(steps_->topLevelItem(3)->text(0).endsWith("?"));
  EXPECT_EQ(panel_.findChild<QPushButton*>("review_answer_1_0"), nullptr);  // answered: no buttons

  Click("review_answer_0_0");  // it was a bump: nothing changes
  EXPECT_EQ(Actions(panel_.draft()).size(), 4u);
  EXPECT_EQ(panel_.open_questions(), 0);

  panel_.undo_action()->trigger();
  EXPECT_EQ(panel_.draft().steps()[3].action.ToString(), "placeRightOf(1,4)");

  // A fresh question set: the bump's action goes in after the steps that
  // began before frame 60 (moveUp(1) at 10, moveRight(1) at 40).
  panel_.SetQuestions({bump});
  Click("review_answer_0_1");
  const auto actions = Actions(panel_.draft());
  ASSERT_EQ(actions.size(), 5u);
  EXPECT_EQ(actions[2], "moveLeft(2)");
  EXPECT_FALSE(panel_.AnswerQuestion(0, 0));  // answered already
  EXPECT_FALSE(panel_.AnswerQuestion(5, 0));
}

// A carry that turned back (engine/hammer/questions.h, "reversal"): one
// click on "none" rejects the weaker move, so the approved task leaves it
// out; undo brings it back.
TEST_F(ReviewPanelTest, AReversalQuestionsNoneRejectsTheMove) {
  Question reversal;
  reversal.kind = "reversal";
  reversal.step = 1;
  reversal.block = 1;
  reversal.begin_frame = 40;
  reversal.end_frame = 60;
  reversal.readings = {"moveRight(1)", "none"};
  reversal.why = "moveRight(1) then moveLeft(1) with no lowering between";
  panel_.SetQuestions({reversal});
  EXPECT_TRUE(steps_->topLevelItem(1)->text(0).endsWith("?"));
  Click("review_answer_0_1");  // none
  EXPECT_EQ(panel_.draft().steps()[1].review, ReviewState::kRejected);
  EXPECT_EQ(panel_.open_questions(), 0);
  panel_.undo_action()->trigger();
  EXPECT_NE(panel_.draft().steps()[1].review, ReviewState::kRejected);
}

}  // namespace
}  // namespace heed::ui
