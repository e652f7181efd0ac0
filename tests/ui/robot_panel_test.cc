// The robot panel against Simon's stand-in in the same process (port 0),
// driven through its buttons under the offscreen platform (issue 12, "In
// the teaching station"): connect, dry run, approval gating Send, a send
// with every step and the final desk, a refused step, no server, cancel,
// and a window closed during a send.
#include "ui/robot_panel.h"

#include <gtest/gtest.h>

#include <tuple>

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSignalSpy>
#include <QTcpServer>
#include <QTest>

#include "engine/robot/simon_server.h"
#include "engine/task/task_export.h"
#include "tests/support/task1_approved.h"
#include "ui/main_window.h"
#include "ui/review_panel.h"

namespace heed::ui {
namespace {

// The first shared example's task on a desk with positions (the robot
// starts from the task's own desk).
ApprovedTask Task1() {
  ApprovedTask t = testing::Task1Approved();
  t.approved_by = "teacher";
  t.approved_at = "2026-12-15T02:00:00Z";
  return t;
}

std::unique_ptr<SimonServer> StartSimon(SimonFault fault = {}, double step_time_s = 0.01) {
  SimonServerOptions o;
  o.port = 0;
  o.step_time_s = step_time_s;
  o.fault = fault;
  // A goal thread per goal (rosbridge's send_action_goals_in_new_thread:=true):
  // the panel's cancel tests need the cancel read at once.
  o.bridge_threads = SimonServerOptions::BridgeThreads::kNew;
  auto server = std::make_unique<SimonServer>(o);
  const Status s = server->Listen();
  EXPECT_TRUE(s.ok()) << s.message();
  return server;
}

RobotPanelOptions Options() {
  RobotPanelOptions o;
  o.use_settings = false;
  o.link.reply_timeout_s = 3.0;
  o.link.connect_timeout_s = 1.0;
  o.link.connect_attempts = 2;
  o.link.retry_delay_s = 0.05;
  return o;
}

std::vector<std::string> Rows(const QListWidget* list) {
  std::vector<std::string> rows;
  for (int i = 0; i < list->count(); ++i) rows.push_back(list->item(i)->text().toStdString());
  return rows;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class RobotPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    panel_ = std::make_unique<RobotPanel>(Options());
    panel_->SetTaskProvider([this](ApprovedTask* task) {
      if (!provider_error_.empty()) return Status::Error(provider_error_);
      *task = task_;
      return Status::Ok();
    });
    panel_->SetDemonstratedDesk(Task1().desk);
    panel_->resize(460, 640);
    panel_->show();
  }

  void UseRobot(const SimonServer& simon) {
    panel_->url_edit()->setText(QString::fromStdString(simon.url()));
  }

  void Approve() {
    panel_->approve_box()->setChecked(true);
    ASSERT_TRUE(panel_->approved()) << panel_->message().toStdString();
  }

  std::unique_ptr<RobotPanel> panel_;
  ApprovedTask task_ = Task1();
  std::string provider_error_;
};

TEST_F(RobotPanelTest, ConnectsAndDryRunsShowingTheVerdictStepByStep) {
  auto simon = StartSimon();
  UseRobot(*simon);
  QTest::mouseClick(panel_->connect_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kOk) << panel_->message().toStdString();

  QTest::mouseClick(panel_->dry_run_button(), Qt::LeftButton);
  ASSERT_EQ(panel_->last_status(), LinkStatus::kOk) << panel_->message().toStdString();
  const auto ok_rows = Rows(panel_->step_list());
  ASSERT_EQ(ok_rows.size(), 8u);
  for (const auto& row : ok_rows) EXPECT_TRUE(Contains(row, "can do")) << row;
  EXPECT_TRUE(Contains(ok_rows[3], "placeRightOf(1,4)")) << ok_rows[3];
  // A dry run moves nothing: no final desk.
  EXPECT_FALSE(panel_->desk_view()->has_robot());

  // A task the robot cannot do: step 3 lowers a block it does not hold.
  task_.steps[2] = TaskAction{"moveDown", {3}};
  QTest::mouseClick(panel_->dry_run_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kRefused);
  const auto rows = Rows(panel_->step_list());
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_TRUE(Contains(rows[0], "can do")) << rows[0];
  EXPECT_TRUE(Contains(rows[1], "can do")) << rows[1];
  EXPECT_TRUE(Contains(rows[2], "cannot: block 3 is not held")) << rows[2];
  EXPECT_TRUE(Contains(rows[3], "not checked")) << rows[3];
  EXPECT_TRUE(Contains(panel_->message().toStdString(), "step 3 (moveDown(3))"))
      << panel_->message().toStdString();
}

TEST_F(RobotPanelTest, SendIsEnabledOnlyAfterApprovalAndAReviewChangeWithdrawsIt) {
  EXPECT_FALSE(panel_->send_button()->isEnabled());
  EXPECT_FALSE(panel_->cancel_button()->isEnabled());
  Approve();
  EXPECT_TRUE(panel_->send_button()->isEnabled());
  EXPECT_EQ(panel_->approved_task().steps.size(), 8u);

  panel_->ReviewChanged();
  EXPECT_FALSE(panel_->approve_box()->isChecked());
  EXPECT_FALSE(panel_->approved());
  EXPECT_FALSE(panel_->send_button()->isEnabled());

  // A review that cannot be approved (a step still pending) keeps Send off
  // and says why.
  provider_error_ = "step 3 (moveDown(1)) is still pending";
  panel_->approve_box()->setChecked(true);
  EXPECT_FALSE(panel_->approve_box()->isChecked());
  EXPECT_FALSE(panel_->send_button()->isEnabled());
  EXPECT_TRUE(Contains(panel_->message().toStdString(), "step 3 (moveDown(1)) is still pending"))
      << panel_->message().toStdString();
}

TEST_F(RobotPanelTest, SendsAndShowsEveryStepDoneAndTheFinalDesk) {
  auto simon = StartSimon();
  UseRobot(*simon);
  Approve();
  const QImage before = panel_->desk_view()->grab().toImage();
  QSignalSpy steps(panel_.get(), &RobotPanel::StepProgressed);
  QTest::mouseClick(panel_->send_button(), Qt::LeftButton);
  ASSERT_EQ(panel_->last_status(), LinkStatus::kOk) << panel_->message().toStdString();
  EXPECT_EQ(steps.count(), 16);  // started and done for each of 8 steps
  const auto rows = Rows(panel_->step_list());
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& row : rows) EXPECT_TRUE(Contains(row, "done")) << row;
  EXPECT_EQ(panel_->progress_bar()->value(), 8);
  EXPECT_EQ(panel_->progress_bar()->maximum(), 8);
  EXPECT_TRUE(Contains(panel_->message().toStdString(), "carried out all 8 steps"))
      << panel_->message().toStdString();
  // The robot's final desk is the one it reported: 1 set right of 4, then 4
  // right of 1 (the link test's figures for this desk).
  ASSERT_TRUE(panel_->desk_view()->has_robot());
  const DeskBlock* one = panel_->desk_view()->robot().FindBlock(1);
  ASSERT_NE(one, nullptr);
  EXPECT_NEAR(one->x_m, -0.22, 1e-9);
  // ... and it is drawn: the picture changed where it had said "not sent".
  const QImage after = panel_->desk_view()->grab().toImage();
  EXPECT_NE(before, after);
  const QString png = QDir(QString::fromStdString(::testing::TempDir())).filePath("robot_panel.png");
  panel_->grab().save(png);
  std::printf("robot panel drawn to %s\n", png.toStdString().c_str());
  EXPECT_FALSE(panel_->cancel_button()->isEnabled());
  EXPECT_TRUE(panel_->send_button()->isEnabled());  // still approved: may be sent again
}

TEST_F(RobotPanelTest, ARefusedStepShowsTheRobotsReason) {
  SimonFault fault;
  fault.kind = SimonFault::Kind::kRefuse;
  fault.step = 3;
  auto simon = StartSimon(fault);
  UseRobot(*simon);
  Approve();
  QTest::mouseClick(panel_->send_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kRefused);
  const std::string message = panel_->message().toStdString();
  EXPECT_TRUE(Contains(message, "Refused by the robot")) << message;
  EXPECT_TRUE(Contains(message, "injected fault: Simon refuses step 3")) << message;
  const auto rows = Rows(panel_->step_list());
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_TRUE(Contains(rows[1], "done")) << rows[1];
  EXPECT_TRUE(Contains(rows[2], "refused")) << rows[2];
  EXPECT_EQ(panel_->progress_bar()->value(), 2);
}

TEST_F(RobotPanelTest, NoServerShowsUnreachableWithoutHanging) {
  // A port nobody listens on: bind one, note it, close it.
  QTcpServer probe;
  ASSERT_TRUE(probe.listen(QHostAddress::LocalHost, 0));
  const int port = probe.serverPort();
  probe.close();
  panel_->url_edit()->setText(QString("ws://127.0.0.1:%1").arg(port));
  QTest::mouseClick(panel_->connect_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kUnreachable);
  EXPECT_TRUE(Contains(panel_->message().toStdString(), "Robot unreachable"))
      << panel_->message().toStdString();
  Approve();
  QTest::mouseClick(panel_->send_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kUnreachable);
  EXPECT_FALSE(panel_->busy());
  EXPECT_TRUE(panel_->send_button()->isEnabled());  // it can be tried again
}

TEST_F(RobotPanelTest, ABadUrlIsNamed) {
  panel_->url_edit()->setText("http://127.0.0.1:9090");
  QTest::mouseClick(panel_->connect_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kBadRequest);
  EXPECT_TRUE(Contains(panel_->message().toStdString(), "http://127.0.0.1:9090"))
      << panel_->message().toStdString();
}

TEST_F(RobotPanelTest, CancelStopsTheTaskBetweenSteps) {
  auto simon = StartSimon({}, 0.05);
  UseRobot(*simon);
  Approve();
  // The teacher presses Cancel while step 2 runs (the send's local event
  // loop keeps the button live).
  QObject::connect(panel_.get(), &RobotPanel::StepProgressed, panel_.get(),
                   [this](int step, const QString& state) {
                     if (step == 2 && state == "started")
                       QTest::mouseClick(panel_->cancel_button(), Qt::LeftButton);
                   });
  QTest::mouseClick(panel_->send_button(), Qt::LeftButton);
  EXPECT_EQ(panel_->last_status(), LinkStatus::kCanceled) << panel_->message().toStdString();
  const auto rows = Rows(panel_->step_list());
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_TRUE(Contains(rows[0], "done")) << rows[0];
  EXPECT_TRUE(Contains(rows[7], "not done")) << rows[7];
  EXPECT_LT(panel_->progress_bar()->value(), 8);
}

TEST(RobotPanelSettings, TheRobotUrlIsRemembered) {
  // Settings in a folder of the test's own, never the user's.
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope,
                     QString::fromStdString(::testing::TempDir()) + "/robot_panel_settings");
  QCoreApplication::setOrganizationName("heed-robot-panel-test");
  QSettings().remove("robot/url");
  RobotPanelOptions options = Options();
  options.use_settings = true;
  {
    RobotPanel first(options);
    EXPECT_EQ(first.url_edit()->text().toStdString(), "ws://127.0.0.1:9090");  // the default
    auto simon = StartSimon();
    first.url_edit()->setText(QString::fromStdString(simon->url()));
    QTest::mouseClick(first.connect_button(), Qt::LeftButton);
    ASSERT_EQ(first.last_status(), LinkStatus::kOk) << first.message().toStdString();
    RobotPanel second(options);
    EXPECT_EQ(second.url_edit()->text().toStdString(), simon->url());
  }
  QSettings().remove("robot/url");
}

TEST(RobotPanelInWindow, TheRobotDockHoldsThePanel) {
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  MainWindow window(options);
  window.resize(1280, 800);
  window.show();
  auto* dock = window.findChild<QDockWidget*>("RobotDock");
  ASSERT_NE(dock, nullptr);
  ASSERT_NE(window.robot_panel(), nullptr);
  EXPECT_TRUE(dock->isAncestorOf(window.robot_panel()));
  // No placeholder left behind.
  for (const QLabel* label : dock->findChildren<QLabel*>()) {
    EXPECT_FALSE(label->text().contains("not connected.\nSending")) << label->text().toStdString();
  }
  dock->raise();
  QApplication::processEvents();
  const QString png = QDir(QString::fromStdString(::testing::TempDir())).filePath("robot_dock.png");
  window.grab().save(png);
  std::printf("window with the robot dock drawn to %s\n", png.toStdString().c_str());
}

TEST(RobotPanelInWindow, ClosingTheWindowDuringASendCancelsIt) {
  auto simon = StartSimon({}, 0.05);
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  MainWindow window(options);
  window.show();
  RobotPanel* panel = window.robot_panel();
  ASSERT_NE(panel, nullptr);
  panel->SetTaskProvider([](ApprovedTask* task) {
    *task = Task1();
    return Status::Ok();
  });
  panel->url_edit()->setText(QString::fromStdString(simon->url()));
  panel->approve_box()->setChecked(true);
  ASSERT_TRUE(panel->approved());
  bool closed_during_send = false;
  QObject::connect(panel, &RobotPanel::StepProgressed, &window, [&](int step, const QString& state) {
    if (step == 2 && state == "started" && !closed_during_send) {
      closed_during_send = true;
      window.close();
      // The window waits for the robot to stop.
      EXPECT_TRUE(window.isVisible());
    }
  });
  panel->Send();
  ASSERT_TRUE(closed_during_send);
  EXPECT_EQ(panel->last_status(), LinkStatus::kCanceled) << panel->message().toStdString();
  // Once the send has returned the window closes.
  for (int i = 0; i < 250 && window.isVisible(); ++i) QTest::qWait(20);
  EXPECT_FALSE(window.isVisible());
  // The window's own approval path: nothing recognised yet, so nothing to
  // approve, with the reason.
  ApprovedTask none;
  const Status st = window.ApproveTask(&none);
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(Contains(st.message(), "not been recognised")) << st.message();
}

// File > Export and the panel take the same approved task: the review's
// draft through ExportDraft, written as a heed-task/1 script with its
// registrations; and a new draft withdraws the panel's approval.
TEST(RobotPanelInWindow, ExportAndThePanelTakeTheReviewThroughExportDraft) {
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  MainWindow window(options);
  RecognitionRead recognition;
  for (auto [name, args, begin] :
       std::vector<std::tuple<std::string, std::vector<int>, int>>{{"moveUp", {1}, 10},
                                                                   {"moveRight", {1}, 40},
                                                                   {"moveDown", {1}, 80},
                                                                   {"placeRightOf", {1, 4}, 100}}) {
    RecognizedAction a;
    a.name = name;
    a.args = args;
    a.begin_frame = begin;
    a.lead_frame = begin + 5;
    a.end_frame = begin + 20;
    a.peak_confidence = 57;
    a.conf_ratio = 1.6;
    recognition.actions.push_back(a);
  }
  recognition.registrations.push_back(RegistrationEvent{4, 30, 1.0});
  window.review_panel()->SetBlocks({1, 2, 3, 4});
  window.review_session()->Begin(DraftApprovedAsRecognized("task2", recognition));

  const std::string base = ::testing::TempDir() + "/robot_panel_export_task2";
  const Status exported = window.ExportTask(base);
  ASSERT_TRUE(exported.ok()) << exported.message();
  const TaskScriptResult read = ReadTaskScriptFile(base + ".json");
  ASSERT_TRUE(read.status.ok()) << read.status.message();
  EXPECT_EQ(read.task.name, "task2");
  ASSERT_EQ(read.task.steps.size(), 4u);
  EXPECT_EQ(read.task.steps[3].ToString(), "placeRightOf(1,4)");
  ASSERT_EQ(read.task.registrations.size(), 1u);
  EXPECT_EQ(read.task.registrations[0].block, 4);
  EXPECT_EQ(read.task.registrations[0].frame, 30);
  EXPECT_FALSE(read.task.approved_by.empty());
  ASSERT_EQ(read.task.records.size(), 4u);
  EXPECT_EQ(read.task.records[0].begin_frame, 10);
  const TaskScriptResult text = ReadTaskScriptFile(base + ".txt");
  ASSERT_TRUE(text.status.ok()) << text.status.message();
  EXPECT_EQ(text.task.registered, std::vector<int>{4});

  RobotPanel* panel = window.robot_panel();
  panel->approve_box()->setChecked(true);
  ASSERT_TRUE(panel->approved()) << panel->message().toStdString();
  EXPECT_EQ(panel->approved_task().steps, read.task.steps);
  // The review moves on: the approval is withdrawn.
  window.review_session()->Begin(DraftApprovedAsRecognized("task2", recognition));
  EXPECT_FALSE(panel->approved());
  EXPECT_FALSE(panel->approve_box()->isChecked());
  EXPECT_FALSE(panel->send_button()->isEnabled());
}

// The panel's place in the window (issue 26): a tab beside the review with
// the review's height, never scrolled, every control and the step list on
// screen at 1600x900 and 1280x800; an outcome appearing after Connect moves
// no button, so the next click lands on Dry run.
void ExpectRobotPanelFits(QSize size) {
  SCOPED_TRACE(std::to_string(size.width()) + "x" + std::to_string(size.height()));
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  MainWindow window(options);
  window.resize(size);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  RobotPanel* panel = window.robot_panel();
  auto* dock = window.findChild<QDockWidget*>("RobotDock");
  auto* review = window.findChild<QDockWidget*>("ReviewDock");
  ASSERT_NE(dock, nullptr);
  ASSERT_NE(review, nullptr);
  // Tabbed with the review, not with the parameters.
  const auto beside = window.tabifiedDockWidgets(dock);
  EXPECT_TRUE(beside.contains(review));
  EXPECT_FALSE(beside.contains(window.findChild<QDockWidget*>("ParametersDock")));
  EXPECT_EQ(dock->widget(), panel) << "the panel sits in its dock unscrolled";
  for (QWidget* w = panel; w != nullptr; w = w->parentWidget())
    EXPECT_EQ(qobject_cast<QScrollArea*>(w), nullptr);
  dock->raise();
  QApplication::processEvents();
  ASSERT_TRUE(panel->isVisible());
  const QRect shown = panel->rect();
  auto expect_on_screen = [&](QWidget* w, const char* what) {
    ASSERT_TRUE(w->isVisible()) << what;
    const QRect r(w->mapTo(panel, QPoint(0, 0)), w->size());
    EXPECT_TRUE(shown.contains(r)) << what << " at " << r.x() << "," << r.y() << " " << r.width() << "x"
                                   << r.height() << " outside the panel's " << shown.width() << "x"
                                   << shown.height();
    const QRect in_window(w->mapTo(&window, QPoint(0, 0)), w->size());
    EXPECT_TRUE(window.rect().contains(in_window)) << what;
    EXPECT_GE(w->height(), w->minimumSizeHint().height()) << what << " squeezed";
  };
  expect_on_screen(panel->url_edit(), "URL");
  expect_on_screen(panel->connect_button(), "Connect");
  expect_on_screen(panel->dry_run_button(), "Dry run");
  expect_on_screen(panel->approve_box(), "approval");
  expect_on_screen(panel->send_button(), "Send");
  expect_on_screen(panel->cancel_button(), "Cancel");
  expect_on_screen(panel->progress_bar(), "progress");
  expect_on_screen(panel->step_list(), "steps");
  expect_on_screen(panel->desk_view(), "desks");
  // Room for a task's steps: eight rows of the list at once.
  EXPECT_GE(panel->step_list()->viewport()->height(), 8 * panel->step_list()->fontMetrics().height())
      << "the step list is " << panel->step_list()->viewport()->height() << " px";

  // Connect to nobody: the outcome appears, and Dry run stays where it was.
  const QPoint dry_run_before = panel->dry_run_button()->mapTo(&window, QPoint(0, 0));
  QTcpServer probe;
  ASSERT_TRUE(probe.listen(QHostAddress::LocalHost, 0));
  const int port = probe.serverPort();
  probe.close();
  panel->url_edit()->setText(QString("ws://127.0.0.1:%1").arg(port));
  QTest::mouseClick(panel->connect_button(), Qt::LeftButton);
  QApplication::processEvents();
  ASSERT_EQ(panel->last_status(), LinkStatus::kUnreachable);
  EXPECT_EQ(panel->dry_run_button()->mapTo(&window, QPoint(0, 0)), dry_run_before);
  // The click meant for Dry run lands on it: nothing to check yet, said so.
  const QPoint aim = dry_run_before + panel->dry_run_button()->rect().center();
  QWidget* under = window.childAt(aim);
  ASSERT_EQ(under, panel->dry_run_button());
  QTest::mouseClick(under, Qt::LeftButton, Qt::NoModifier, under->mapFrom(&window, aim));
  EXPECT_EQ(panel->last_status(), LinkStatus::kBadRequest);
  EXPECT_TRUE(Contains(panel->message().toStdString(), "no task to check")) << panel->message().toStdString();
}

TEST(RobotPanelInWindow, FitsBesideTheReviewAt1600x900) { ExpectRobotPanelFits(QSize(1600, 900)); }

TEST(RobotPanelInWindow, FitsBesideTheReviewAt1280x800) { ExpectRobotPanelFits(QSize(1280, 800)); }

}  // namespace
}  // namespace heed::ui

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  return RUN_ALL_TESTS();
}
