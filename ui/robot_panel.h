#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <QString>
#include <QWidget>

#include "engine/core/status.h"
#include "engine/robot/robot_link.h"
#include "engine/task/task_script.h"

class QCheckBox;
class QColor;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;

namespace heed::ui {

// The reviewed task as the robot gets it: the window runs ExportDraft on the
// review's draft (engine/task/task_export.h) and fills *task, or says why
// it cannot (a step still pending, a block not on the desk).
using TaskProvider = std::function<Status(ApprovedTask* task)>;

struct RobotPanelOptions {
  // The robot link's timeouts and retries (engine/robot/robot_link.h);
  // `link.url` is the URL shown when none is remembered (default
  // ws://127.0.0.1:9090, rosbridge's port on this machine).
  RobotLinkOptions link = DefaultLink();
  // Remember the robot URL between sessions (QSettings key "robot/url").
  // Off for tests and headless rendering, so they do not depend on what a
  // person typed before.
  bool use_settings = true;

  bool Check(std::string* error) const;
  static RobotLinkOptions DefaultLink();
};

// A top-down drawing of two desks side by side: the desk the demonstration
// ended on and the robot's final desk, blocks as squares of their size
// labelled with their id (the same colour for a block on both desks, so
// the teacher matches them at a glance).
class DeskView : public QWidget {
  Q_OBJECT

 public:
  explicit DeskView(QWidget* parent = nullptr);

  void SetDemonstrated(const TaskDesk& desk);
  // No robot desk yet: the right half says so.
  void SetRobot(const TaskDesk* desk);
  bool has_robot() const { return has_robot_; }
  const TaskDesk& robot() const { return robot_; }
  const TaskDesk& demonstrated() const { return demonstrated_; }

  QSize sizeHint() const override { return {420, 170}; }
  QSize minimumSizeHint() const override { return {240, 90}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  TaskDesk demonstrated_;
  bool has_demonstrated_ = false;
  TaskDesk robot_;
  bool has_robot_ = false;
};

// The robot panel of the teaching station (issue 12, "In the teaching
// station"): the robot's URL, Connect, a dry run whose verdict is listed
// step by step, Send (enabled only once the teacher has ticked "I approve
// this task for the robot" for the task as reviewed now; any change to the
// review clears the tick), per-step progress, Cancel, and the robot's final
// desk beside the demonstrated one. Every failure of the link (LinkStatus)
// is shown with its class and the link's message.
//
// The link's calls block while running a local event loop (RobotLink), so
// the window stays live and Cancel works during a send; a window closing
// while busy() should Cancel() and close when Finished() arrives.
class RobotPanel : public QWidget {
  Q_OBJECT

 public:
  // Throws std::invalid_argument when the options do not Check.
  explicit RobotPanel(RobotPanelOptions options = {}, QWidget* parent = nullptr);
  ~RobotPanel() override;

  void SetTaskProvider(TaskProvider provider) { provider_ = std::move(provider); }
  // Where the demonstration left the blocks (drawn on the left).
  void SetDemonstratedDesk(const TaskDesk& desk);

  // True while a connect, dry run or send runs.
  bool busy() const { return busy_; }
  bool approved() const { return has_approved_; }
  // The task the teacher approved (valid when approved()).
  const ApprovedTask& approved_task() const { return approved_task_; }
  // How the last connect, dry run or send ended, and its message.
  LinkStatus last_status() const { return last_status_; }
  const QString& message() const { return message_text_; }
  DeskView* desk_view() const { return desk_view_; }

  QLineEdit* url_edit() const { return url_edit_; }
  QPushButton* connect_button() const { return connect_button_; }
  QPushButton* dry_run_button() const { return dry_run_button_; }
  QCheckBox* approve_box() const { return approve_box_; }
  QPushButton* send_button() const { return send_button_; }
  QPushButton* cancel_button() const { return cancel_button_; }
  QListWidget* step_list() const { return steps_; }
  QProgressBar* progress_bar() const { return progress_; }

  // A heading for each way a link call ends ("Robot unreachable", ...).
  static QString StatusHeading(LinkStatus status);

 public slots:
  // The review changed: an approval given before no longer holds.
  void ReviewChanged();
  void ConnectToRobot();
  void DryRun();
  void Send();
  // Asks the robot to stop the running task (between steps).
  void Cancel();

 signals:
  // A feedback message of the running send (1-based step, "started"/"done").
  void StepProgressed(int step, QString state);
  // A connect, dry run or send has returned (busy() is false again).
  void Finished();

 private:
  void OnApproveToggled(bool on);
  // The link for the URL in the field (made again when the URL changed);
  // nullptr with the reason shown when the URL is not one.
  RobotLink* Link();
  void SetBusy(bool busy);
  void UpdateButtons();
  void ShowOutcome(LinkStatus status, const std::string& message);
  // One row per step of `task`, each saying `state`.
  void ListSteps(const ApprovedTask& task, const QString& state);
  void SetRow(int step, const QString& text, const QColor& colour);

  RobotPanelOptions options_;
  TaskProvider provider_;
  std::unique_ptr<RobotLink> link_;
  bool busy_ = false;
  bool has_approved_ = false;
  ApprovedTask approved_task_;
  // The task of the list's rows (dry run or send).
  ApprovedTask listed_;
  LinkStatus last_status_ = LinkStatus::kOk;
  QString message_text_;

  QLineEdit* url_edit_ = nullptr;
  QPushButton* connect_button_ = nullptr;
  QLabel* connection_ = nullptr;
  QPushButton* dry_run_button_ = nullptr;
  QCheckBox* approve_box_ = nullptr;
  QLabel* approval_ = nullptr;
  QPushButton* send_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* list_title_ = nullptr;
  QListWidget* steps_ = nullptr;
  QLabel* message_ = nullptr;
  DeskView* desk_view_ = nullptr;
};

}  // namespace heed::ui
