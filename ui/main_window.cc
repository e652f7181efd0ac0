#include "ui/main_window.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <QtGlobal>

#include "engine/consensus/consensus_export.h"
#include "engine/consensus/consensus_json.h"
#include "engine/consensus/demonstration_reader.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/review_recognition.h"
#include "engine/scenario_bridge/task_desk_from_scenario.h"
#include "engine/session/session.h"
#include "engine/session/session_recording.h"
#include "engine/sim/scenario.h"
#include "engine/task/task_export.h"
#include "engine/task/task_script.h"
#include "ui/camera_view.h"
#include "ui/confidence_plot.h"
#include "ui/parameters_panel.h"
#include "ui/review_panel.h"
#include "ui/robot_panel.h"
#include "ui/transport.h"
#include "ui/trv_bars.h"

namespace heed::ui {
namespace {

QString Q(const std::string& s) { return QString::fromStdString(s); }

// The recogniser's actions as the plot marks them once they are decided.
std::vector<LiveAction> Confirmed(const std::vector<RecognizedAction>& actions) {
  std::vector<LiveAction> out;
  for (const auto& a : actions) {
    LiveAction live;
    live.action = a;
    live.status = LiveActionStatus::kConfirmed;
    out.push_back(live);
  }
  return out;
}

}  // namespace

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)) {
  setWindowTitle(tr("Heed teaching station"));
  setObjectName("MainWindow");
  runner_ = new PipelineRunner(this);
  review_session_ = std::make_unique<ReviewSession>();
  BuildWidgets();
  BuildMenus();
  connect(runner_, &PipelineRunner::Opened, this, &MainWindow::OnOpened);
  connect(runner_, &PipelineRunner::FramesAvailable, this, &MainWindow::PullFrames);
  connect(runner_, &PipelineRunner::Finished, this, &MainWindow::OnFinished);
  connect(runner_, &PipelineRunner::Failed, this, &MainWindow::OnFailed);
  connect(runner_, &PipelineRunner::Stopped, this, [this] {
    PullFrames();
    // A frame whose views were skipped while behind is drawn now.
    if (shown_) ShowFrame(shown_->frame);
    UpdateStatus();
    UpdateDemonstrationControls();
    emit RunEnded();
  });
  // Sessions: said in the status bar and the log as they happen.
  connect(runner_, &PipelineRunner::Recording, this, [this](const QString& dir, const QString& storage) {
    session_dir_ = dir.toStdString();
    recording_ = true;
    qInfo("heed gui: recording the demonstration into the session %s (frames as %s)", qUtf8Printable(dir),
          qUtf8Printable(storage));
    statusBar()->showMessage(tr("recording into %1").arg(dir), 10000);
    UpdateStatus();
  });
  connect(runner_, &PipelineRunner::RecordingFailed, this, [this](const QString& message) {
    recording_problem_ = message;
    qWarning("heed gui: %s", qUtf8Printable(message));
    statusBar()->showMessage(message, 15000);
    UpdateStatus();
  });
  connect(runner_, &PipelineRunner::CameraEvent, this, [this](const QString& line) {
    qWarning("heed gui: %s", qUtf8Printable(line));
    statusBar()->showMessage(line, 15000);
    UpdateStatus();
  });
  connect(runner_, &PipelineRunner::BehindBound, this, [this](const QString& line) {
    qWarning("heed gui: %s", qUtf8Printable(line));
    behind_line_ = line;
    run_state_ =
        tr("ending the demonstration of %1: processing the queued frames ...").arg(Q(runner_->name()));
    UpdateStatus();
  });
  connect(transport_->demonstration_button(), &QPushButton::clicked, this, &MainWindow::ToggleDemonstration);
  connect(transport_->again_button(), &QPushButton::clicked, this, [this] { DemonstrateAgain(); });
  connect(transport_->combine_button(), &QPushButton::clicked, this, [this] { Combine(); });
  connect(review_, &ReviewPanel::SourceFramesRequested, this,
          [this](int demonstration, int frame) { ShowCombinedSource(demonstration, frame); });
  UpdateDemonstrationControls();
  RebuildDemonstrationsMenu();
  resize(1600, 900);
  if (options_.use_settings) {
    QSettings settings;
    restoreGeometry(settings.value("window/geometry").toByteArray());
    // Version 1: the robot panel is a tab beside the review; a layout saved
    // before, with it under the parameters, is not restored.
    restoreState(settings.value("window/state").toByteArray(), 1);
  }
}

MainWindow::~MainWindow() {
  // The worker publishes into the runner: stop it before the widgets go.
  runner_->Stop();
  // The panel observes the review: detach it before the review goes.
  review_->SetSession(nullptr);
}

void MainWindow::BuildWidgets() {
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(4, 4, 4, 0);
  layout->setSpacing(2);

  auto* vertical = new QSplitter(Qt::Vertical, central);
  auto* cameras = new QSplitter(Qt::Horizontal, vertical);
  for (int c = 0; c < 2; ++c) {
    views_[c] = new CameraView(c, cameras);
    views_[c]->setToolTip(tr("What camera %1 saw: saliency overlay, tags, blocks coloured by TRV, "
                             "table axes")
                              .arg(c == 0 ? tr("left") : tr("right")));
  }
  auto* lower = new QWidget(vertical);
  auto* lower_layout = new QVBoxLayout(lower);
  lower_layout->setContentsMargins(0, 0, 0, 0);
  lower_layout->setSpacing(2);
  transport_ = new Transport(lower);
  lower_layout->addWidget(transport_);
  auto* charts = new QSplitter(Qt::Horizontal, lower);
  trv_bars_ = new TrvBars(charts);
  trv_bars_->setToolTip(tr("Each block's task relevance value (eq. 1); the line is the threshold"));
  ConfidencePlotOptions plot_options;
  plot_options.use_settings = options_.use_settings;  // the scale and legend switches
  plot_ = new ConfidencePlot(charts, plot_options);
  plot_->setToolTip(
      tr("Each inverse model's confidence (eq. 2) over time, actions marked at their "
         "peak (Fig. 5); wheel to zoom, drag to pan"));
  charts->setStretchFactor(0, 1);
  charts->setStretchFactor(1, 3);
  charts->setSizes({260, 800});
  lower_layout->addWidget(charts, 1);
  vertical->setStretchFactor(0, 1);
  vertical->setStretchFactor(1, 1);
  // The 4:3 camera images fill their half of the width at about this
  // height at 1600x900; more would only letterbox them.
  vertical->setSizes({405, 395});
  layout->addWidget(vertical, 1);
  setCentralWidget(central);

  review_ = new ReviewPanel(this);
  review_->SetSession(review_session_.get());
  review_dock_ = new QDockWidget(tr("Task review"), this);
  review_dock_->setObjectName("ReviewDock");
  review_dock_->setWidget(review_);
  addDockWidget(Qt::RightDockWidgetArea, review_dock_);

  parameters_ = new ParametersPanel(this);
  parameters_dock_ = new QDockWidget(tr("Parameters"), this);
  parameters_dock_->setObjectName("ParametersDock");
  parameters_dock_->setWidget(parameters_);
  addDockWidget(Qt::RightDockWidgetArea, parameters_dock_);

  // The robot panel (issue 12): it takes the reviewed task through
  // ApproveTask, and an approval lapses with any change to the review.
  RobotPanelOptions robot_options;
  robot_options.use_settings = options_.use_settings;
  robot_panel_ = new RobotPanel(robot_options, this);
  robot_panel_->SetTaskProvider([this](ApprovedTask* task) { return ApproveTask(task); });
  connect(review_, &ReviewPanel::DraftChanged, robot_panel_, &RobotPanel::ReviewChanged);
  robot_dock_ = new QDockWidget(tr("Robot"), this);
  robot_dock_->setObjectName("RobotDock");
  // A tab beside the review, with the review's height: every control and
  // the step list are on screen at 1280x800 without scrolling, and nothing
  // moves under the teacher's pointer. The tabs sit on top, where they are
  // seen.
  robot_dock_->setWidget(robot_panel_);
  addDockWidget(Qt::RightDockWidgetArea, robot_dock_);
  tabifyDockWidget(review_dock_, robot_dock_);
  setTabPosition(Qt::RightDockWidgetArea, QTabWidget::North);
  review_dock_->raise();
  resizeDocks({review_dock_}, {500}, Qt::Horizontal);
  resizeDocks({review_dock_, parameters_dock_}, {600, 200}, Qt::Vertical);

  rate_label_ = new QLabel(this);
  rate_label_->setToolTip(
      tr("Frames the pipeline processes per second, and the memory the kept frames take"));
  state_label_ = new QLabel(this);
  session_label_ = new QLabel(this);
  session_label_->setObjectName("SessionLabel");
  session_label_->setToolTip(
      tr("The session the demonstration is recorded into (or was reopened from), and any "
         "camera that stopped delivering"));
  lag_label_ = new QLabel(this);
  lag_label_->setObjectName("LagLabel");
  lag_label_->setToolTip(
      tr("How far processing is behind the live cameras. Every frame is kept and processed in "
         "order; while more than a second behind, the camera views are redrawn less often; at "
         "the bound the demonstration ends and its queued frames are processed "
         "(docs/teaching-station.md)"));
  lag_label_->setVisible(false);
  statusBar()->addWidget(state_label_, 1);
  statusBar()->addPermanentWidget(lag_label_);
  statusBar()->addPermanentWidget(session_label_);
  statusBar()->addPermanentWidget(rate_label_);
  // The window's parts fill their own background (the window's colour,
  // what showed behind them before), so they are opaque to Qt: a repaint of
  // the window draws again only the widgets that changed (a view with a new
  // frame, the bars, a label with new text), not every button, list and
  // frame of the docks at every frame (docs/teaching-station.md,
  // "Measurements").
  for (QWidget* part : std::initializer_list<QWidget*>{central, review_dock_, parameters_dock_, robot_dock_,
                                                       menuBar(), statusBar()}) {
    part->setAutoFillBackground(true);
  }
  status_timer_ = new QTimer(this);
  status_timer_->setInterval(500);
  connect(status_timer_, &QTimer::timeout, this, &MainWindow::UpdateStatus);
  status_timer_->start();

  connect(transport_, &Transport::FrameChanged, this, &MainWindow::ShowFrame);
  connect(review_, &ReviewPanel::SeekRequested, this, [this](int frame) {
    transport_->SetPlaying(false);
    transport_->Seek(frame);
  });
  connect(review_, &ReviewPanel::DraftChanged, this, [this] {
    std::vector<RecognizedAction> actions;
    for (const auto& step : review_->draft().steps()) {
      if (!step.provenance.recognized || step.review == ReviewState::kRejected) continue;
      RecognizedAction a;
      a.name = step.action.name;
      a.args = step.action.args;
      a.begin_frame = step.provenance.begin_frame;
      a.end_frame = step.provenance.end_frame;
      a.lead_frame = step.provenance.lead_frame;
      a.peak_confidence = step.provenance.peak_confidence;
      a.implied = step.provenance.implied;
      actions.push_back(a);
    }
    // A combined review's frames belong to several demonstrations: the
    // plot keeps the actions of the one on screen; the agreement follows
    // the draft (a relabelled step agrees with those that read it so).
    if (combined_) {
      review_->SetAgreement(CombinedAgreement());
    } else if (review_->reviewing()) {
      plot_->SetActions(Confirmed(actions));
    }
    // What the last export said belonged to the review as it was.
    if (!review_message_.isEmpty()) {
      review_message_.clear();
      review_error_.clear();
      UpdateStatus();
    }
  });
  review_session_->SetRecognizer(
      [this](const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
             std::vector<RecognizedAction>* actions) { return Redecide(removed, added, actions); });
  connect(parameters_, &ParametersPanel::ParametersChanged, this, &MainWindow::OnParametersChanged);
  UpdateStatus();
}

void MainWindow::BuildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open demonstration or review..."), this, &MainWindow::OpenDialog);
  open->setShortcut(QKeySequence::Open);
  open->setToolTip(tr("A scenario file, a `heed simulate` folder, or a review folder"));
  QAction* export_action = file->addAction(tr("&Export approved task..."), this, &MainWindow::ExportDialog);
  export_action->setShortcut(QKeySequence(Qt::CTRL + Qt::Key_E));
  file->addSeparator();
  demonstration_action_ =
      file->addAction(tr("Start / end demonstration"), this, &MainWindow::ToggleDemonstration);
  demonstration_action_->setShortcut(QKeySequence(Qt::Key_F5));
  demonstration_action_->setShortcutContext(Qt::WindowShortcut);
  demonstration_action_->setToolTip(
      tr("With live cameras: end the demonstration and review it, or start the next"));
  demonstrations_menu_ = file->addMenu(tr("Today's demonstrations"));
  demonstrations_menu_->setToolTip(
      tr("The demonstrations ended in this window: reopen one to review it again"));
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(review_->undo_action());
  edit->addAction(review_->redo_action());

  // Window-wide keys of the transport. The review's own keys (Enter,
  // Delete, Insert, Ctrl+R, Ctrl+Up/Down) live in its panel; the menu
  // lists them so they can be found.
  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  const auto add = [this, play](const QString& text, const QKeySequence& key, auto slot) {
    QAction* a = play->addAction(text);
    a->setShortcut(key);
    a->setShortcutContext(Qt::WindowShortcut);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  add(tr("Play / pause"), QKeySequence(Qt::Key_Space), [this] { transport_->TogglePlay(); });
  add(tr("One frame back"), QKeySequence(Qt::Key_Left), [this] { transport_->StepBack(); });
  add(tr("One frame forward"), QKeySequence(Qt::Key_Right), [this] { transport_->StepForward(); });
  add(tr("Ten frames back"), QKeySequence(Qt::SHIFT + Qt::Key_Left), [this] {
    transport_->SetPlaying(false);
    transport_->Seek(transport_->frame() - 10);
  });
  add(tr("Ten frames forward"), QKeySequence(Qt::SHIFT + Qt::Key_Right), [this] {
    transport_->SetPlaying(false);
    transport_->Seek(transport_->frame() + 10);
  });
  add(tr("First frame"), QKeySequence(Qt::Key_Home), [this] { transport_->ToFirst(); });
  add(tr("Newest frame"), QKeySequence(Qt::Key_End), [this] { transport_->ToNewest(); });
  add(tr("Slower"), QKeySequence(Qt::Key_BracketLeft),
      [this] { transport_->SetSpeed(transport_->speed() / 2); });
  add(tr("Faster"), QKeySequence(Qt::Key_BracketRight),
      [this] { transport_->SetSpeed(transport_->speed() * 2); });

  QMenu* review = menuBar()->addMenu(tr("&Review"));
  review->addAction(tr("Confirm step\tEnter"), review_, &ReviewPanel::ConfirmSelected);
  review->addAction(tr("Reject step\tDelete"), review_, &ReviewPanel::RejectOrDeleteSelected);
  review->addAction(tr("Delete step\tShift+Delete"), review_, &ReviewPanel::DeleteSelected);
  review->addAction(tr("Relabel step to the chosen action\tCtrl+R"), review_, &ReviewPanel::RelabelSelected);
  review->addAction(tr("Insert the chosen action after the step\tInsert"), review_,
                    &ReviewPanel::InsertAfterSelected);
  review->addAction(tr("Move step up\tCtrl+Up"), review_, [this] { review_->MoveSelected(-1); });
  review->addAction(tr("Move step down\tCtrl+Down"), review_, [this] { review_->MoveSelected(1); });
  review->addSeparator();
  review->addAction(tr("Next step to check\tF8"), review_, &ReviewPanel::SelectNextNeedingAttention);
  review->addAction(tr("Confirm the remaining steps\tCtrl+Enter"), review_, &ReviewPanel::ConfirmRemaining);
  review->addSeparator();
  review->addAction(tr("Remove registration"), review_, &ReviewPanel::RemoveSelectedRegistration);
  review->addAction(tr("Add registration"), review_, &ReviewPanel::AddRegistration);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  saliency_action_ = view->addAction(tr("Saliency overlay"));
  saliency_action_->setCheckable(true);
  saliency_action_->setChecked(true);
  saliency_action_->setShortcut(QKeySequence(Qt::CTRL + Qt::Key_M));
  saliency_action_->setToolTip(tr("Show the motion-saliency map over the camera images"));
  connect(saliency_action_, &QAction::toggled, this, [this](bool on) {
    for (CameraView* v : views_) v->SetSaliencyShown(on);
  });
  QMenu* opacity = view->addMenu(tr("Overlay opacity"));
  for (int percent : {30, 60, 90}) {
    opacity->addAction(tr("%1 %").arg(percent), this, [this, percent] {
      for (CameraView* v : views_) v->SetSaliencyOpacity(percent / 100.0);
    });
  }
  view->addSeparator();
  view->addAction(review_dock_->toggleViewAction());
  view->addAction(parameters_dock_->toggleViewAction());
  view->addAction(robot_dock_->toggleViewAction());
}

std::string MainWindow::ReviewsRoot() const {
  if (!options_.reviews_root.empty()) return options_.reviews_root;
  const QString data = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  return (data.isEmpty() ? QDir::homePath() + "/.local/share" : data).toStdString() + "/heed/reviews";
}

bool MainWindow::OpenSource(const std::string& spec, int last_frame) {
  if (IsSessionFolder(spec)) return OpenSession(spec, last_frame);
  SourceOpener opener = spec_opener_ ? spec_opener_(spec) : ScenarioOpener(spec);
  if (!opener) {
    ShowError(tr("Cannot open the demonstration"), Q(spec + ": not a source Heed can open"));
    return false;
  }
  pending_review_.clear();
  reopened_.reset();
  combined_.reset();
  view_only_ = false;
  review_session_->End();
  current_task_ = again_task_.empty() ? spec : again_task_;
  again_task_.clear();
  StartRun(std::move(opener), spec, last_frame);
  return true;
}

void MainWindow::ToggleDemonstration() {
  if (runner_->running() && runner_->live()) {
    EndDemonstration();
  } else {
    StartDemonstration();
  }
}

bool MainWindow::StartDemonstration() {
  if (live_spec_.empty() || runner_->running()) return false;
  const std::string spec = live_spec_;
  return OpenSource(spec);
}

void MainWindow::EndDemonstration() {
  if (!runner_->running() || !runner_->live()) return;
  end_asked_ = true;
  runner_->EndDemonstration();
  run_state_ = tr("ending the demonstration of %1 ...").arg(Q(runner_->name()));
  UpdateStatus();
}

bool MainWindow::ReopenDemonstration(int index) {
  if (index < 0 || index >= static_cast<int>(demonstrations_.size())) return false;
  if (runner_->running()) {
    ShowError(tr("Cannot reopen the demonstration"), tr("end the demonstration under way first (F5)"));
    return false;
  }
  return OpenReview(demonstrations_[index].review_dir);
}

void MainWindow::UpdateDemonstrationControls() {
  QPushButton* button = transport_->demonstration_button();
  const bool live_now = runner_->running() && runner_->live();
  const bool can_start = !live_spec_.empty() && !runner_->running();
  button->setVisible(!live_spec_.empty());
  button->setText(live_now ? tr("End demonstration") : tr("Start demonstration"));
  button->setEnabled(live_now || can_start);
  demonstration_action_->setText(live_now ? tr("End demonstration") : tr("Start demonstration"));
  demonstration_action_->setEnabled(live_now || can_start);
  UpdateAgainControls();
}

void MainWindow::UpdateAgainControls() {
  // After a review of a demonstration that can be given again (a scenario
  // file, the live cameras), or of a combination of them.
  const QFileInfo file(Q(current_task_));
  const bool repeatable =
      (!live_spec_.empty() && current_task_ == live_spec_) || (file.isFile() && file.suffix() == "json");
  const bool idle = !runner_->running() && review_session_->reviewing();
  QPushButton* again = transport_->again_button();
  again->setVisible(idle && repeatable && !combined_);
  QPushButton* combine = transport_->combine_button();
  const int of_task = DemonstrationsOfTask();
  combine->setVisible(idle && of_task >= 2 && !combined_);
  combine->setText(tr("Combine %1").arg(of_task));
}

int MainWindow::DemonstrationsOfTask() const {
  int n = 0;
  for (const DayDemonstration& d : demonstrations_)
    n += !current_task_.empty() && d.task == current_task_ ? 1 : 0;
  return n;
}

bool MainWindow::DemonstrateAgain() {
  if (runner_->running()) {
    ShowError(tr("Cannot demonstrate again"), tr("the demonstration on screen is still being processed"));
    return false;
  }
  if (!live_spec_.empty() && current_task_ == live_spec_) return StartDemonstration();
  const QFileInfo file(Q(current_task_));
  if (!file.isFile() || file.suffix() != "json") {
    ShowError(
        tr("Cannot demonstrate again"),
        Q(current_task_.empty() ? std::string("nothing has been demonstrated yet")
                                : current_task_ + ": a recording cannot be demonstrated again; open its "
                                                  "scenario or the cameras"));
    return false;
  }
  // The scenario's next repetition: the same task, desk and demonstrator,
  // another seed (the demonstrator's hesitations, wobble and the imaging
  // noise are drawn from it), written where its review can open it again.
  nlohmann::json j;
  try {
    std::ifstream in(current_task_);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    ShowError(tr("Cannot demonstrate again"), Q(current_task_ + ": " + e.what()));
    return false;
  }
  const int repetition = DemonstrationsOfTask() + 1;
  const std::string name =
      j.value("name", file.completeBaseName().toStdString()) + "-r" + std::to_string(repetition);
  j["name"] = name;
  j["seed"] = j.value("seed", 0) + repetition - 1;
  const std::string dir = ReviewsRoot() + "/repetitions";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string path = NewReviewDir(name, "-").replace(0, ReviewsRoot().size(), dir) + ".json";
  const std::string temporary = path + ".part";
  {
    std::ofstream out(temporary);
    out << j.dump(2) << "\n";
    out.close();
    if (!out || ec) {
      ShowError(tr("Cannot demonstrate again"),
                Q(path + ": cannot be written" + (ec ? ": " + ec.message() : "")));
      std::filesystem::remove(temporary, ec);
      return false;
    }
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    ShowError(tr("Cannot demonstrate again"), Q(path + ": " + ec.message()));
    return false;
  }
  again_task_ = current_task_;
  qInfo("heed gui: demonstrating %s again: repetition %d in %s", current_task_.c_str(), repetition,
        path.c_str());
  return OpenSource(path);
}

bool MainWindow::Combine() {
  if (runner_->running()) {
    ShowError(tr("Cannot combine"), tr("the demonstration on screen is still being processed"));
    return false;
  }
  std::vector<int> day;
  for (size_t i = 0; i < demonstrations_.size(); ++i) {
    if (!current_task_.empty() && demonstrations_[i].task == current_task_)
      day.push_back(static_cast<int>(i));
  }
  if (day.size() < 2) {
    ShowError(tr("Cannot combine"),
              tr("%1 demonstration(s) of this task today; demonstrate it again first").arg(day.size()));
    return false;
  }
  // Each as its review left it (engine/consensus/demonstration_reader.h).
  std::vector<Demonstration> demonstrations;
  for (int i : day) {
    Demonstration d;
    const Status read = ReadDemonstration(demonstrations_[i].review_dir, &d);
    if (!read.ok()) {
      ShowError(tr("Cannot combine"), Q(read.message()));
      return false;
    }
    demonstrations.push_back(std::move(d));
  }
  CombinedReview combined;
  const Status voted = BuildConsensus(demonstrations, ConsensusOptions{}, &combined.consensus);
  if (!voted.ok()) {
    ShowError(tr("Cannot combine"), Q(voted.message()));
    return false;
  }
  const Consensus& c = combined.consensus;
  // The vote as a recognition: the draft's origin in a review folder of its
  // own. Each step's frames are its strongest source's (ExportConsensus's
  // rule); its questions are the vote's.
  const RecognitionRead as_read = ConsensusAsRecognition(c);
  RecognitionSummary voted_task = SummarizeRecognition(as_read.actions, as_read.registrations, 0);
  for (const ConsensusQuestion& q : c.questions) {
    if (q.step < 0) continue;  // a registration's question: said in the status line
    Question asked;
    asked.kind = q.kind;
    asked.step = q.step;
    asked.begin_frame = voted_task.actions[q.step].begin_frame;
    asked.end_frame = voted_task.actions[q.step].end_frame;
    asked.readings = q.readings;
    std::string votes;
    for (size_t i = 0; i < q.readings.size() && i < q.votes.size(); ++i) {
      votes += (votes.empty() ? "" : ", ") + q.readings[i] + " " + std::to_string(q.votes[i]);
    }
    asked.why = q.why + (votes.empty() ? "" : " (" + votes + ")");
    voted_task.questions.push_back(asked);
  }
  const DayDemonstration& first = demonstrations_[day.front()];
  ReviewInfo info =
      NewReviewInfo(first.session_dir.empty() ? demonstrations.front().source : first.session_dir);
  info.name = (first.task.empty() ? first.name : QFileInfo(Q(first.task)).completeBaseName().toStdString()) +
              "-combined";
  const std::string dir = NewReviewDir(info.name, "-");
  review_session_->End();
  const ReviewResult created = review_session_->Create(dir, info, RecognitionSummaryToJson(voted_task));
  if (!created.ok()) {
    review_session_->Begin(
        TaskDraft::FromRecognition(info.name, voted_task.actions, voted_task.registrations));
  }
  review_->SetQuestions(voted_task.questions);
  const std::vector<TaskStep>& steps = review_session_->draft().steps();
  for (size_t i = 0; i < steps.size() && i < c.steps.size(); ++i)
    combined.step_of[steps[i].id] = static_cast<int>(i);
  combined.day = day;
  // The combined demonstration on screen, if it is one of them.
  combined_ = std::move(combined);
  if (created.ok()) {
    // The vote beside the journal, for the record.
    std::ofstream out(dir + "/consensus.json");
    out << ConsensusToJson(combined_->consensus);
  }
  review_->SetAgreement(CombinedAgreement());
  int registration_questions = 0;
  for (const ConsensusQuestion& q : c.questions) registration_questions += q.step < 0 ? 1 : 0;
  SayReview(QString(),
            tr("combined %1 demonstrations of %2: %3 steps, %4 questions%5")
                .arg(day.size())
                .arg(QFileInfo(Q(current_task_)).fileName())
                .arg(c.steps.size())
                .arg(c.questions.size())
                .arg(registration_questions > 0
                         ? tr(" (%1 about registrations: see consensus.json)").arg(registration_questions)
                         : QString()),
            false);
  if (!created.ok()) ShowError(tr("The review is not kept on disk"), Q(created.status.message));
  UpdateDemonstrationControls();
  if (created.ok()) emit ReviewReady(Q(dir));
  return true;
}

std::map<int, StepAgreement> MainWindow::CombinedAgreement() const {
  std::map<int, StepAgreement> out;
  if (!combined_) return out;
  const Consensus& c = combined_->consensus;
  for (const TaskStep& step : review_session_->draft().steps()) {
    const auto column = combined_->step_of.find(step.id);
    if (column == combined_->step_of.end()) continue;
    const ConsensusStep& voted = c.steps[column->second];
    StepAgreement a;
    a.of = voted.of;
    std::vector<ConsensusSource> readings = voted.sources;
    readings.insert(readings.end(), voted.others.begin(), voted.others.end());
    std::sort(readings.begin(), readings.end(), [](const ConsensusSource& x, const ConsensusSource& y) {
      return x.demonstration < y.demonstration;
    });
    for (const ConsensusSource& r : readings) {
      if (r.step < 0) continue;
      const bool same = r.action == step.action;
      a.agreement += same ? 1 : 0;
      StepSource source;
      source.demonstration = r.demonstration;
      source.frame = r.begin_frame;
      source.end_frame = r.end_frame;
      source.label = tr("demonstration %1: step %2%3")
                         .arg(r.demonstration + 1)
                         .arg(r.step + 1)
                         .arg(same ? QString() : tr(", read %1").arg(Q(r.action.ToString())));
      a.sources.push_back(source);
    }
    out[step.id] = a;
  }
  return out;
}

bool MainWindow::ShowCombinedSource(int demonstration, int frame) {
  if (!combined_ || demonstration < 0 || demonstration >= static_cast<int>(combined_->day.size()))
    return false;
  if (combined_->on_screen == demonstration && frame >= 0 && frame <= newest_) {
    transport_->SetPlaying(false);
    transport_->Seek(frame);
    return true;
  }
  const DayDemonstration& d = demonstrations_[combined_->day[demonstration]];
  // Its recorded frames (a live demonstration's only ones), else its source.
  const std::string spec = !d.session_dir.empty() ? d.session_dir : d.task;
  SourceOpener opener = IsSessionFolder(spec) ? SessionOpener(spec)
                                              : (spec_opener_ ? spec_opener_(spec) : ScenarioOpener(spec));
  if (!opener) {
    ShowError(tr("Cannot show the demonstration"), Q(spec + ": not a source Heed can open"));
    return false;
  }
  runner_->Stop();
  view_only_ = true;
  combined_->on_screen = demonstration;
  pending_seek_ = std::max(frame, 0);
  StartRun(std::move(opener), spec, -1, parameters_->Apply(PipelineOptions{}));
  run_state_ = tr("showing demonstration %1 of the combined task (%2) from frame %3")
                   .arg(demonstration + 1)
                   .arg(Q(d.name))
                   .arg(pending_seek_);
  UpdateStatus();
  return true;
}

void MainWindow::RebuildDemonstrationsMenu() {
  demonstrations_menu_->clear();
  for (size_t i = 0; i < demonstrations_.size(); ++i) {
    const DayDemonstration& d = demonstrations_[i];
    const int index = static_cast<int>(i);
    demonstrations_menu_->addAction(
        tr("%1. %2, ended %3 UTC, %4 steps").arg(index + 1).arg(Q(d.name), Q(d.ended_utc)).arg(d.steps), this,
        [this, index] { ReopenDemonstration(index); });
  }
  demonstrations_menu_->setEnabled(!demonstrations_.empty());
}

std::string MainWindow::SessionsRoot() const {
  if (!options_.sessions_root.empty()) return options_.sessions_root;
  // GenericDataLocation is $XDG_DATA_HOME (else ~/.local/share) on Linux.
  const QString data = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  return (data.isEmpty() ? QDir::homePath() + "/.local/share" : data).toStdString() + "/heed/sessions";
}

bool MainWindow::OpenSession(const std::string& dir, int last_frame) {
  // Read on this thread first, so a folder that is not a session is said
  // at once; the worker opens its own reader for the frames.
  ReopenedSession session;
  session.dir = dir;
  if (const Status read = ReadSessionReview(dir, &session.review); !read.ok()) {
    ShowError(tr("Cannot open the session"), Q(read.message()));
    return false;
  }
  const PipelineOptions options = session.review.options;
  const QString message = Q(session.review.message);
  pending_review_.clear();
  combined_.reset();
  view_only_ = false;
  current_task_ = dir;
  review_session_->End();
  reopened_ = std::move(session);
  statusBar()->showMessage(message, 10000);
  qInfo("heed gui: reopening %s", qUtf8Printable(message));
  SourceOpener opener = SessionOpener(dir);
  StartRun(std::move(opener), dir, last_frame, options);
  session_dir_ = dir;
  return true;
}

void MainWindow::AddSessionSink(const std::string& dir) {
  auto sink = std::make_unique<SessionEditSink>();
  const Status opened = sink->Open(dir);
  if (!opened.ok()) {
    const QString message = tr("the review's edits are not kept in the session: %1").arg(Q(opened.message()));
    qWarning("heed gui: %s", qUtf8Printable(message));
    statusBar()->showMessage(message, 15000);
    return;
  }
  review_session_->AddSink(std::move(sink));
}

int MainWindow::session_edits_written() const {
  int written = 0;
  for (int i = 0; i < review_session_->sink_count(); ++i) {
    if (const auto* sink = dynamic_cast<const SessionEditSink*>(review_session_->sink(i)))
      written += sink->written();
  }
  return written;
}

ReviewInfo MainWindow::NewReviewInfo(const std::string& source_spec) const {
  ReviewInfo info;
  // A live source cannot be opened again for the same frames: its review
  // names the session they were recorded into.
  info.source_spec = runner_->live() && recording_ && !session_dir_.empty() ? session_dir_ : source_spec;
  info.name = runner_->name();
  const PipelineOptions used = runner_->pipeline_options();
  info.options = {{"alpha", used.relevance.alpha},
                  {"gamma", used.relevance.gamma},
                  {"threshold", used.relevance.threshold},
                  {"epsilon", used.hammer.epsilon}};
  return info;
}

std::string MainWindow::NewReviewDir(const std::string& name, const char* separator) const {
  // The demonstration's name made safe for a folder name, and the time, so
  // two reviews of one demonstration never share a folder.
  std::string safe = name;
  for (char& c : safe) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return ReviewsRoot() + "/" + safe + separator +
         QDateTime::currentDateTimeUtc().toString("yyyyMMdd-HHmmss-zzz").toStdString();
}

void MainWindow::RestoreSessionReview(const RecognitionSummary& replayed) {
  const ReopenedSession& session = *reopened_;
  // The task as recorded is the draft's origin (the frames processed again
  // give the same one, heed replay checks that); a session cut off by a
  // crash has none, so the re-run's stands in.
  const nlohmann::json origin =
      session.review.summary.is_null() ? RecognitionSummaryToJson(replayed) : session.review.summary;
  const ReviewInfo info = NewReviewInfo(session.dir);
  const std::string dir = NewReviewDir(info.name, "-reopened-");
  const std::vector<std::string>& where = session.review.where;
  const ReviewResult restored =
      review_session_->Restore(dir, info, origin, session.review.edits,
                               [&where](size_t i) { return i < where.size() ? where[i] : ""; });
  if (!review_session_->reviewing()) {
    ShowError(tr("The session's review cannot be restored"), Q(restored.status.message));
    return;
  }
  if (!restored.ok()) ShowError(tr("The session's edit log does not replay"), Q(restored.status.message));
  session_dir_ = session.dir;
  // What is replayed is in the session's log already; edits from here on
  // go there too.
  AddSessionSink(session.dir);
  statusBar()->showMessage(
      tr("session %1 reopened with %2 edits").arg(Q(session.dir)).arg(session.review.edits.size()), 10000);
  emit ReviewReady(Q(dir));
}

bool MainWindow::OpenReview(const std::string& dir, int last_frame) {
  const ReviewResult opened = review_session_->Open(dir);
  if (!opened.ok()) {
    ShowError(tr("Cannot open the review"), Q(opened.status.message));
    return false;
  }
  for (const auto& w : review_folder()->warnings()) statusBar()->showMessage(Q(w), 10000);
  const std::string spec = review_folder()->info().source_spec;
  // The review of a reopened session names the session as its source.
  SourceOpener opener = IsSessionFolder(spec) ? SessionOpener(spec)
                                              : (spec_opener_ ? spec_opener_(spec) : ScenarioOpener(spec));
  reopened_.reset();
  combined_.reset();
  view_only_ = false;
  pending_review_ = dir;
  // A demonstration of the day keeps its task; another review is its own.
  current_task_ = spec;
  for (const DayDemonstration& d : demonstrations_) {
    if (d.review_dir == dir) current_task_ = d.task;
  }
  // A review of a recorded session keeps its edits in the session too.
  if (IsSessionFolder(spec)) AddSessionSink(spec);
  // The review shows the teacher's draft at once; the frames come back as
  // the source is processed again.
  emit ReviewReady(Q(dir));
  if (!opener) {
    ShowError(tr("Cannot open the demonstration of the review"), Q(spec + ": not a source Heed can open"));
    return true;
  }
  StartRun(std::move(opener), spec, last_frame);
  return true;
}

void MainWindow::StartRun(SourceOpener opener, const std::string& spec, int last_frame,
                          std::optional<PipelineOptions> fixed) {
  spec_ = spec;
  session_dir_.clear();
  recording_ = false;
  recording_problem_.clear();
  behind_line_.clear();
  end_asked_ = false;
  views_drawn_ms_ = -1;
  run_error_.clear();
  run_error_line_.clear();
  review_message_.clear();
  review_error_.clear();
  perceived_start_ = {};
  perceived_end_ = {};
  shown_.reset();
  newest_ = -1;
  first_ = 0;
  plot_->Clear();
  live_registrations_.clear();
  for (CameraView* v : views_) v->SetFrame(nullptr);
  transport_->SetAvailable(0, -1);
  transport_->SetPlaying(true);
  RunnerOptions run;
  run.pipeline = fixed ? *fixed : parameters_->Apply(PipelineOptions{});
  run.last_frame = last_frame;
  run.max_behind_s = options_.max_behind_s;
  if (options_.record_sessions && !fixed) {
    std::string safe = QFileInfo(Q(spec)).completeBaseName().toStdString();
    for (char& c : safe) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    }
    if (safe.empty()) safe = "demonstration";
    run.session_dir = SessionsRoot() + "/" + safe + "-" +
                      QDateTime::currentDateTimeUtc().toString("yyyyMMdd-HHmmss-zzz").toStdString();
  }
  setWindowTitle(tr("Heed teaching station — %1").arg(QFileInfo(Q(spec)).fileName()));
  run_state_ = tr("opening %1 ...").arg(Q(spec));
  state_label_->setText(run_state_);
  runner_->Start(std::move(opener), run);
}

void MainWindow::OnOpened() {
  ViewStyle style = ViewStyleForLayout(runner_->layout());
  style.trv_threshold = parameters_->threshold();
  style.show_saliency = saliency_action_->isChecked();
  for (CameraView* v : views_) v->SetStyle(style);
  transport_->SetFps(runner_->source_fps());
  std::vector<int> blocks;
  for (const auto& b : runner_->layout().blocks) blocks.push_back(b.id);
  review_->SetBlocks(blocks);
  robot_panel_->SetDemonstratedDesk(PerceivedSourceDesk(perceived_end_));
  if (!view_only_) run_state_ = tr("processing %1 live").arg(Q(runner_->name()));
  // A live source is the day's: Start demonstration opens it again.
  if (runner_->live()) live_spec_ = spec_;
  UpdateStatus();
  UpdateDemonstrationControls();
}

void MainWindow::PullFrames() {
  const auto frames = runner_->TakeNewFrames();
  if (frames.empty()) return;
  if (newest_ < 0) first_ = frames.front()->frame;
  for (const auto& f : frames) {
    plot_->AddFrame(*f);
    for (const RegistrationEvent& e : f->relevance.new_registrations) live_registrations_.push_back(e);
  }
  const FrameResult& last = *frames.back();
  newest_ = last.frame;
  if (options_.end_when_still_s > 0 && runner_->running() && runner_->live() && !end_asked_) {
    // Still after the last set-down: an action recognised, none under way
    // (recorded by the zero-lag recogniser and waiting for the lagged one's
    // confirmation), and the frames since it ended span the option's time.
    // A candidate that only leads (LiveAction::pending) is not motion: on a
    // still desk a place model can lead for as long as the desk stays still.
    const auto& live = last.live.actions;
    const bool under_way = std::any_of(live.begin(), live.end(), [](const LiveAction& a) {
      return a.status == LiveActionStatus::kProvisional && !a.pending;
    });
    if (!live.empty() && !under_way) {
      int ended = -1;
      for (const LiveAction& a : live) {
        if (!a.pending) ended = std::max(ended, a.action.end_frame);
      }
      const double still_s = (newest_ - ended) / std::max(runner_->source_fps(), 1.0);
      if (ended >= 0 && still_s >= options_.end_when_still_s) {
        qInfo(
            "heed gui: the desk has been still for %.1f s since the last set-down: ending the demonstration",
            still_s);
        EndDemonstration();
      }
    }
  }
  if (!review_->reviewing()) {
    review_->SetLiveActions(last.live.actions);
    review_->SetLiveRegistrations(live_registrations_);
    plot_->SetActions(last.live.actions);
  }
  transport_->SetAvailable(first_, newest_);
  if (pending_seek_ >= 0 && newest_ >= pending_seek_) {
    // A combined step's source: its frames, once they are processed.
    transport_->SetPlaying(false);
    transport_->Seek(pending_seek_);
    ShowFrame(pending_seek_);
    pending_seek_ = -1;
  }
  UpdateLag();
}

int MainWindow::frame_on_screen() const { return shown_ ? shown_->frame : -1; }

void MainWindow::ShowFrame(int frame) {
  std::shared_ptr<const FrameResult> result = runner_->At(frame);
  if (!result) return;
  shown_ = result;
  // The transport says the frame on screen however it was chosen, and its
  // playback goes on from it: otherwise its clock, still at an older frame,
  // would show that one at its next tick (decoded again) in place of this.
  if (transport_->frame() != frame) {
    const QSignalBlocker block(transport_);
    transport_->Seek(frame);
  }
  // Following live cameras while processing is behind: the views (their
  // images and the saliency overlay, the UI thread's dearest drawing) at
  // most four times a second, the bars, plot and lists on every frame.
  static const QElapsedTimer clock = [] {
    QElapsedTimer t;
    t.start();
    return t;
  }();
  const qint64 now_ms = clock.elapsed();
  constexpr qint64 kBehindViewPeriodMs = 250;
  const bool following_behind =
      runner_->running() && runner_->live() && frame == newest_ && runner_->behind_s() > 1.0;
  if (following_behind && views_drawn_ms_ >= 0 && now_ms - views_drawn_ms_ < kBehindViewPeriodMs) {
    ++views_skipped_;
  } else {
    views_drawn_ms_ = now_ms;
    for (CameraView* v : views_) v->SetFrame(shown_);
  }
  trv_bars_->SetFrame(*shown_, parameters_->threshold());
  plot_->SetCursorFrame(frame);
  review_->SetCurrentFrame(frame);
}

void MainWindow::OnFinished() {
  PullFrames();
  // A frame whose views were skipped while behind is drawn now.
  if (shown_) ShowFrame(shown_->frame);
  const std::optional<RecognitionSummary> summary = runner_->summary();
  if (!summary) return;
  perceived_start_ = summary->start_desk;
  perceived_end_ = summary->end_desk;
  robot_panel_->SetDemonstratedDesk(PerceivedSourceDesk(perceived_end_));
  plot_->SetActions(Confirmed(summary->actions));
  if (view_only_) {
    // A combined review's source, processed again for the views only.
    UpdateStatus();
    UpdateDemonstrationControls();
    emit RunEnded();
    return;
  }
  if (reopened_) {
    RestoreSessionReview(*summary);
  } else if (pending_review_.empty()) {
    // A new demonstration gets its review folder now, with the
    // recogniser's output as the draft's origin: from here on every edit is
    // journalled before it shows, and kept in the session being recorded.
    const ReviewInfo info = NewReviewInfo(spec_);
    const std::string dir = NewReviewDir(info.name, "-");
    const ReviewResult created = review_session_->Create(dir, info, RecognitionSummaryToJson(*summary));
    if (!created.ok()) {
      // The review still works; it is just not kept on disk.
      review_session_->Begin(TaskDraft::FromRecognition(info.name, summary->actions, summary->registrations));
    }
    if (recording_ && !session_dir_.empty()) AddSessionSink(session_dir_);
    review_->SetQuestions(summary->questions);
    if (created.ok()) {
      statusBar()->showMessage(tr("review kept in %1").arg(Q(dir)), 10000);
      {
        DayDemonstration day;
        day.name = info.name;
        day.task = current_task_;
        day.review_dir = dir;
        day.session_dir = recording_ ? session_dir_ : std::string();
        day.ended_utc = QDateTime::currentDateTimeUtc().toString("HH:mm:ss").toStdString();
        day.steps = static_cast<int>(review_session_->draft().steps().size());
        demonstrations_.push_back(day);
        RebuildDemonstrationsMenu();
      }
      emit ReviewReady(Q(dir));
    } else {
      ShowError(tr("The review is not kept on disk"), Q(created.status.message));
    }
  }
  UpdateStatus();
  UpdateDemonstrationControls();
  emit RunEnded();
}

void MainWindow::OnFailed(const QString& message) {
  PullFrames();
  UpdateDemonstrationControls();
  ShowError(tr("The demonstration cannot be processed"), message);
  UpdateStatus();
  emit RunEnded();
}

Status MainWindow::Redecide(const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
                            std::vector<RecognizedAction>* actions) const {
  // Only a demonstration processed to its end: deciding a part of it again
  // would drop every step after the part.
  if (combined_) {
    return Status::Error(
        "a combined task is voted from several demonstrations; it is not decided again from "
        "the frames of one");
  }
  if (!runner_->finished()) {
    return Status::Error(runner_->running()
                             ? "the demonstration is still being processed; try again when it has ended"
                             : "the demonstration was not processed to its end");
  }
  const std::vector<RecordedFrame> frames = runner_->Recorded();
  if (frames.empty()) return Status::Error("no recorded frames to decide again");
  const PipelineOptions options = parameters_->Apply(runner_->pipeline_options());
  std::string why;
  if (!options.Check(&why)) return Status::Error("parameters: " + why);
  try {
    RegistrationOverride corrections;
    corrections.removed = removed;
    corrections.added = added;
    *actions = RecognizeAgain(frames, options, corrections).actions;
    return Status::Ok();
  } catch (const std::exception& e) {
    return Status::Error(e.what());
  }
}

void MainWindow::OnParametersChanged() {
  for (CameraView* v : views_) v->SetTrvThreshold(parameters_->threshold());
  if (shown_) trv_bars_->SetFrame(*shown_, parameters_->threshold());
  if (!review_session_->reviewing()) {
    parameters_->SetResult(
        tr("The task is decided again with these values once the demonstration has "
           "been processed."));
    return;
  }
  const ReviewResult r = review_session_->Redecide();
  if (r.status.code == ReviewCode::kNotRedecided) {
    parameters_->SetResult(tr("Not decided again: %1").arg(Q(r.status.message)));
    return;
  }
  if (!r.ok()) {
    parameters_->SetResult(tr("Not applied: %1").arg(Q(r.status.message)));
    return;
  }
  const std::string& was = r.change.recognized_before;
  const std::string& now = r.change.recognized_after;
  parameters_->SetResult(was == now ? tr("Decided again: the same task (%1).").arg(Q(now))
                                    : tr("Decided again: now %1 (was %2).").arg(Q(now), Q(was)));
}

TaskDesk MainWindow::PerceivedSourceDesk(const PerceivedDesk& perceived) const {
  // A scenario also says how big the table is; any other source has its
  // desk layout (blocks, tags and markers). Where the blocks stand is what
  // perception saw, for every source.
  const QFileInfo file(Q(spec_));
  if (file.isFile() && file.suffix() == "json") {
    const ScenarioLoadResult loaded = LoadScenarioFile(spec_);
    if (loaded.status.ok()) return PerceivedTaskDesk(DeskDescriptionFromScenario(loaded.scenario), perceived);
  }
  return PerceivedTaskDesk(TaskDeskFromLayout(runner_->layout()), perceived);
}

Status MainWindow::ApproveTask(ApprovedTask* task) const {
  if (!review_session_->reviewing()) {
    return Status::Error("nothing to approve: the demonstration has not been recognised yet");
  }
  const char* user = std::getenv("USER");
  const Approval approval{user && *user ? user : "teacher", ""};
  const Status exported =
      ExportDraft(review_session_->draft(), PerceivedSourceDesk(perceived_start_), approval, task);
  if (!exported.ok() || !combined_) return exported;
  // A combined task: each step says how many demonstrations read it so
  // (heed-task/1's optional agreement; a step added in the review, none of
  // them). The records are the steps not rejected, in order.
  const std::map<int, StepAgreement> agreement = CombinedAgreement();
  const int of = static_cast<int>(combined_->consensus.demonstrations.size());
  size_t record = 0;
  for (const TaskStep& step : review_session_->draft().steps()) {
    if (step.review == ReviewState::kRejected) continue;
    if (record >= task->records.size()) break;
    const auto found = agreement.find(step.id);
    task->records[record].agreement = found == agreement.end() ? 0 : found->second.agreement;
    task->records[record].agreement_of = of;
    ++record;
  }
  return Status::Ok();
}

Status MainWindow::ExportTask(const std::string& path_without_extension) {
  ApprovedTask task;
  const Status approved = ApproveTask(&task);
  if (!approved.ok()) return approved;
  for (const char* ext : {".json", ".txt"}) {
    const Status written = WriteTaskScriptFile(path_without_extension + ext, task);
    if (!written.ok()) return written;
  }
  return Status::Ok();
}

void MainWindow::OpenDialog() {
  QSettings settings;
  const QString start = options_.use_settings
                            ? settings.value("files/last_folder", QDir::homePath()).toString()
                            : QDir::homePath();
  QFileDialog dialog(this, tr("Open a scenario file, or choose a demonstration or review folder"), start,
                     tr("Scenarios (*.json);;All files (*)"));
  dialog.setFileMode(QFileDialog::AnyFile);
  dialog.setOption(QFileDialog::DontUseNativeDialog, true);
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) return;
  QString path = dialog.selectedFiles().front();
  const QFileInfo info(path);
  if (options_.use_settings)
    settings.setValue("files/last_folder", info.isDir() ? path : info.absolutePath());
  // A review.json picked inside a review folder opens that review, a
  // session.sqlite its session.
  if (info.fileName() == "review.json" || info.fileName() == kSessionDatabaseName) path = info.absolutePath();
  if (ReviewFolder::IsReviewFolder(path.toStdString())) {
    OpenReview(path.toStdString());
  } else {
    OpenSource(path.toStdString());
  }
}

Status MainWindow::ExportChosen(const std::function<std::string()>& choose_path) {
  // Pending steps are said before a file is asked for.
  ApprovedTask task;
  const Status approved = ApproveTask(&task);
  if (!approved.ok()) {
    SayReview(tr("The task is not exported"), Q(approved.message()), true);
    return approved;
  }
  std::string base = choose_path ? choose_path() : std::string();
  if (base.empty()) return Status::Ok();  // cancelled
  for (const char* ext : {".json", ".txt"}) {
    const size_t n = std::char_traits<char>::length(ext);
    if (base.size() > n && base.compare(base.size() - n, n, ext) == 0) {
      base.resize(base.size() - n);
      break;
    }
  }
  const Status st = ExportTask(base);
  if (!st.ok()) {
    SayReview(tr("The task is not exported"), Q(st.message()), true);
  } else {
    SayReview(QString(), tr("exported %1.json and %1.txt").arg(Q(base)), false);
  }
  return st;
}

void MainWindow::ExportDialog() {
  ExportChosen([this]() -> std::string {
    QSettings settings;
    const QString start = options_.use_settings
                              ? settings.value("files/last_folder", QDir::homePath()).toString()
                              : QDir::homePath();
    const QString name = Q(review_session_->draft().name());
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export the approved task (writes NAME.json and NAME.txt)"), start + "/" + name + ".json",
        tr("Task script (*.json)"), nullptr, QFileDialog::DontUseNativeDialog);
    if (path.isEmpty()) return std::string();
    if (options_.use_settings) settings.setValue("files/last_folder", QFileInfo(path).absolutePath());
    return path.toStdString();
  });
}

void MainWindow::ShowError(const QString& title, const QString& message) {
  run_error_ = message;
  run_error_line_ = title + ": " + message;
  UpdateStatus();
  if (options_.message_boxes) QMessageBox::warning(this, title, message);
}

void MainWindow::SayReview(const QString& title, const QString& message, bool error) {
  review_message_ = title.isEmpty() ? message : title + ": " + message;
  review_error_ = error ? message : QString();
  UpdateStatus();
  if (error && options_.message_boxes) QMessageBox::warning(this, title, message);
}

QString MainWindow::last_error() const { return !run_error_.isEmpty() ? run_error_ : review_error_; }

QString MainWindow::state_text() const { return state_label_->text(); }

QString MainWindow::session_status() const { return session_text_; }

QString MainWindow::lag_status() const { return lag_label_->text(); }

void MainWindow::UpdateLag() {
  QString text;
  QString colour;
  const QString bound = QString::number(options_.max_behind_s, 'g', 3);
  if (!behind_line_.isEmpty()) {
    // Said until the next run: why the demonstration ended where it did.
    text = runner_->running()
               ? tr("%1 s behind the cameras, the bound: the demonstration ended; %2 frames queued")
                     .arg(bound)
                     .arg(runner_->frames_queued())
               : tr("ended at the bound, %1 s behind the cameras; every frame read was processed").arg(bound);
    colour = "#b00020";
  } else if (runner_->running() && runner_->live()) {
    const int queued = runner_->frames_queued();
    if (queued > 0) {
      const double behind = runner_->behind_s();
      text = tr("%1 s behind the cameras, %2 frames queued").arg(behind, 0, 'f', 1).arg(queued);
      // Amber while within half the bound, red beyond.
      colour = behind > options_.max_behind_s / 2 ? "#b00020" : "#a05a00";
    }
  }
  if (text != lag_label_->text()) {
    lag_label_->setText(text);
    // Set off from a passing message on its left by a margin.
    lag_label_->setStyleSheet(
        colour.isEmpty() ? "" : "padding-left: 16px; font-weight: bold; color: " + colour + ";");
  }
  // Hidden while it keeps up, so the status bar of a window that is not
  // behind (heed render, the golden screenshots) is laid out as before.
  lag_label_->setVisible(!text.isEmpty());
}

void MainWindow::UpdateStatus() {
  UpdateLag();
  {
    QString text;
    if (!session_dir_.empty()) {
      if (reopened_) {
        text = tr("session %1 (reopened)").arg(Q(session_dir_));
      } else if (runner_->running()) {
        text =
            tr("recording into %1: %2 frames committed").arg(Q(session_dir_)).arg(runner_->session_frames());
      } else {
        text = tr("recorded into %1: %2 frames").arg(Q(session_dir_)).arg(runner_->session_frames());
      }
    }
    if (!recording_problem_.isEmpty()) text += (text.isEmpty() ? "" : "   ") + recording_problem_;
    const std::string cameras = runner_->camera_status();
    if (!cameras.empty()) text += (text.isEmpty() ? "" : "   ") + Q(cameras);
    // Long folder names are cut in the middle, so the state line and the
    // lag beside it stay readable; the whole line is in the tooltip.
    session_text_ = text;
    session_label_->setText(session_label_->fontMetrics().elidedText(text, Qt::ElideMiddle, 560));
    session_label_->setToolTip(text.isEmpty() ? tr("The session the demonstration is recorded into") : text);
    // Hidden while empty, so a window that records nothing (heed render,
    // the golden screenshots) lays its status bar out as before.
    session_label_->setVisible(!text.isEmpty());
    // Only when it changes: a style sheet set again polishes the label again.
    const QString sheet = cameras.empty() && recording_problem_.isEmpty() ? "" : "color: #b00020;";
    if (session_label_->styleSheet() != sheet) session_label_->setStyleSheet(sheet);
  }
  const double rate = runner_->processing_rate();
  const double mb = runner_->memory_bytes() / (1024.0 * 1024.0);
  rate_label_->setText((runner_->running() ? tr("%1 frames kept (%2 MB)   processing %3 frames/s")
                                           : tr("%1 frames kept (%2 MB)   processed at %3 frames/s"))
                           .arg(runner_->frame_count())
                           .arg(mb, 0, 'f', 1)
                           .arg(rate, 0, 'f', 1));
  // One state line: a failure of the run while it stands, else what the
  // review's export said while the review is as it was, else what the run
  // is doing.
  if (!run_error_.isEmpty()) {
    state_label_->setText(run_error_line_);
  } else if (!review_message_.isEmpty()) {
    state_label_->setText(review_message_);
  } else if (runner_->running()) {
    state_label_->setText(run_state_);
  } else if (runner_->finished()) {
    const ReviewFolder* folder = review_folder();
    state_label_->setText(
        review_session_->reviewing() && folder
            ? tr("%1 processed; review kept in %2").arg(Q(runner_->name()), Q(folder->dir()))
            : tr("%1 processed").arg(Q(runner_->name())));
  } else if (runner_->frame_count() > 0) {
    state_label_->setText(tr("%1: stopped at frame %2").arg(Q(runner_->name())).arg(newest_));
  } else {
    state_label_->setText(run_state_);
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (robot_panel_->busy()) {
    // A send runs in a local event loop below this call: ask the robot to
    // stop, and close once the send has returned (RobotPanel::Finished).
    robot_panel_->Cancel();
    auto once = std::make_shared<QMetaObject::Connection>();
    *once = connect(robot_panel_, &RobotPanel::Finished, this, [this, once] {
      disconnect(*once);
      QTimer::singleShot(0, this, &QWidget::close);
    });
    statusBar()->showMessage(tr("stopping the robot's task before closing ..."));
    event->ignore();
    return;
  }
  if (options_.use_settings) {
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState(1));
  }
  runner_->Stop();
  QMainWindow::closeEvent(event);
}

}  // namespace heed::ui

namespace heed::ui {

bool RenderRequest::Check(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (spec.empty() && review_dir.empty()) return fail("spec: give a SOURCE or a review folder");
  if (frame < -1) return fail("frame: must be -1 (the last) or a frame number >= 0");
  if (size.width() < 320 || size.height() < 240 || size.width() > 8192 || size.height() > 8192) {
    return fail("size: must be between 320x240 and 8192x8192");
  }
  return true;
}

Status RenderMainWindow(const RenderRequest& request, QImage* image) {
  std::string why;
  if (!request.Check(&why)) return Status::Error("render: " + why);
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  options.reviews_root = request.reviews_root;
  MainWindow window(options);
  if (request.opener) window.SetSpecOpener(request.opener);
  window.resize(request.size);
  window.show();
  QEventLoop loop;
  bool ended = false;
  QObject::connect(&window, &MainWindow::RunEnded, &loop, [&] {
    ended = true;
    loop.quit();
  });
  const bool started = request.review_dir.empty() ? window.OpenSource(request.spec, request.frame)
                                                  : window.OpenReview(request.review_dir, request.frame);
  if (!started) return Status::Error(window.last_error().toStdString());
  if (!window.last_error().isEmpty()) return Status::Error(window.last_error().toStdString());
  if (!ended) loop.exec();
  if (!window.last_error().isEmpty()) return Status::Error(window.last_error().toStdString());
  window.PullFrames();
  const int newest = window.transport()->newest();
  if (newest < 0) return Status::Error(request.spec + ": the source gave no frames");
  if (request.frame > newest) {
    return Status::Error("frame " + std::to_string(request.frame) + ": the demonstration ends at frame " +
                         std::to_string(newest));
  }
  window.transport()->SetPlaying(false);
  window.transport()->Seek(request.frame >= 0 ? request.frame : newest);
  window.ShowFrame(request.frame >= 0 ? request.frame : newest);
  if (request.before_grab) request.before_grab(&window);
  // Let layouts and deferred paints settle before the grab.
  for (int i = 0; i < 3; ++i) QApplication::processEvents();
  *image = window.grab().toImage();
  if (image->isNull()) return Status::Error("render: the window could not be grabbed");
  return Status::Ok();
}

}  // namespace heed::ui
