#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <QImage>
#include <QMainWindow>
#include <QSize>
#include <QString>

#include "engine/consensus/consensus.h"
#include "engine/core/status.h"
#include "engine/pipeline/pipeline.h"
#include "engine/session/session_review.h"
#include "engine/task/review_folder.h"
#include "engine/task/review_session.h"
#include "engine/task/task_script.h"
#include "ui/pipeline_runner.h"
#include "ui/review_panel.h"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QTimer;

namespace heed::ui {

class CameraView;
class ConfidencePlot;
class ParametersPanel;
class ReviewPanel;
class RobotPanel;
class Transport;
class TrvBars;

// Turns a SOURCE as `heed gui` takes it (scenario file, `heed simulate`
// folder, video:L,R, camera:L,R) into an opener; app/ provides the full one
// (app/source_spec.cc). Without one, the window opens scenario files only.
using SpecOpener = std::function<SourceOpener(const std::string& spec)>;

struct MainWindowOptions {
  // Where each demonstration's review folder is made when it has been
  // processed: ROOT/<name>-<UTC time>. Empty: the platform's data folder
  // (~/.local/share/heed/reviews).
  std::string reviews_root;
  // Restore and save the window layout and the last folder (QSettings).
  // Off for headless rendering and tests, so images do not depend on what
  // a person did before.
  bool use_settings = true;
  // Show errors in a message box (the desktop); off headless, where they
  // go to last_error() and the status bar only.
  bool message_boxes = true;
  // Record every demonstration processed into a session folder
  // (docs/session-format.md) under sessions_root, said in the status bar
  // and the log; the review's edits go into its edit log. `heed gui` turns
  // it on; off by default so headless renders and tests leave no sessions
  // behind. A reopened session (OpenSession) is never recorded again.
  bool record_sessions = false;
  // Where: ROOT/<name>-<UTC time>. Empty: the platform's data folder
  // ($XDG_DATA_HOME/heed/sessions, ~/.local/share/heed/sessions).
  std::string sessions_root;
  // A live demonstration (camera:L,R, which never ends by itself) ends by
  // itself once the desk has been still this long after the last set-down:
  // no recognised action waiting for confirmation for this many seconds of
  // frames since the last recognised action ended (a model that only leads
  // on the still desk does not hold it open). 0 (the default): only
  // the teacher ends it (End demonstration, F5).
  double end_when_still_s = 0;
  // How far processing may fall behind live cameras before the
  // demonstration ends by itself (RunnerOptions::max_behind_s, seconds).
  // While it is behind by more than a second the camera views (images and
  // saliency overlay) are redrawn at most four times a second, leaving the
  // cores to the pipeline (docs/teaching-station.md, "Falling behind").
  double max_behind_s = 10;
};

// One demonstration of the day in this window: its review and session.
struct DayDemonstration {
  std::string name;
  // The task it demonstrates: the scenario file it is a repetition of, or
  // the live source (what "Demonstrate again" opens again and "Combine"
  // groups by).
  std::string task;
  std::string review_dir;
  std::string session_dir;  // "" when not recorded
  std::string ended_utc;    // "14:32:07"
  int steps = 0;
};

// The teaching station's main window (issue 10): both camera views side by
// side, the TRV bars and the confidence plot (Fig. 5) under them, the task
// review and the parameters in docks on the right (beside a place for the
// robot panel), the transport under the views and the processing rate in
// the status bar. The pipeline runs on a PipelineRunner's worker; the
// window only takes its published snapshots. Each processed demonstration
// gets a review folder so a killed window reopens with every edit
// (OpenReview).
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  void SetSpecOpener(SpecOpener opener) { spec_opener_ = std::move(opener); }

  // Processes SOURCE live (stopping at frame `last_frame` when >= 0: the
  // headless render). False, with last_error(), for a spec no opener takes;
  // a source that fails to open is reported when the worker finds out.
  bool OpenSource(const std::string& spec, int last_frame = -1);
  // Reopens a review folder: its draft with every journalled edit in the
  // review, and its source processed again for the views.
  bool OpenReview(const std::string& dir, int last_frame = -1);
  // Reopens a recorded session (`heed gui --session DIR`): its stored
  // frames processed again (with the parameters it was recorded with) for
  // the views, and its recognised task and teacher's edit log restored into
  // the review (a new review folder, the session's edits replayed into it);
  // edits made from here on go into the session's edit log too. False, with
  // last_error(), for a folder that is not a readable session.
  bool OpenSession(const std::string& dir, int last_frame = -1);
  // Writes the approved task: PATH.json and PATH.txt (the paper's
  // notation) through WriteTaskScriptFile. Fails while a step is pending.
  Status ExportTask(const std::string& path_without_extension);
  // File > Export: says in the status line, before anything is asked,
  // that the task cannot be exported while steps are pending; else asks
  // `choose_path` where (PATH.json or PATH without an extension; "" to
  // cancel) and exports there. What it said stays in the status line until
  // the review changes or the next export.
  Status ExportChosen(const std::function<std::string()>& choose_path);
  // The reviewed task through ExportDraft, on the source's desk (the
  // scenario's initial layout, else the desk layout), approved by $USER:
  // what File > Export writes and the robot panel sends.
  Status ApproveTask(ApprovedTask* task) const;

  // A teacher's day at the station (issue 26): with a live source on
  // screen, End demonstration finishes it and begins its review; Start
  // demonstration opens the same live source again for the next one, with
  // a new recording and review. Each finished demonstration joins
  // demonstrations() (File > Today's demonstrations), which reopens any of
  // them from its recorded session.
  void ToggleDemonstration();
  bool StartDemonstration();
  // MainWindowOptions::end_when_still_s from here on.
  void SetEndWhenStill(double seconds) { options_.end_when_still_s = seconds; }
  void EndDemonstration();
  const std::vector<DayDemonstration>& demonstrations() const { return demonstrations_; }
  // Reopens demonstration `index` of demonstrations() for review.
  bool ReopenDemonstration(int index);

  // Several demonstrations, one task (issue 27). After a review, the same
  // task once more, from the same kind of source: a scenario's next
  // repetition (the same file with another seed, written under the reviews
  // root as <name>-r<k>-<time>.json so its review reopens), or the next
  // demonstration in front of the live cameras. False, with last_error(),
  // for a source that cannot be shown again (a recorded session).
  bool DemonstrateAgain();
  // Votes the day's demonstrations of the task on screen into one
  // (engine/consensus, docs/consensus.md) and reviews that: each step's
  // agreement in a column with a colour, a question wherever the
  // demonstrations disagree, each step's rows leading to the frames of
  // every demonstration it came from (ShowCombinedSource). Its own review
  // folder (consensus.json beside the journal); its export carries each
  // step's agreement. False, with last_error(), with fewer than two
  // demonstrations of the task or a vote that refuses them.
  bool Combine();
  // Demonstrations of the task on screen ended today (what Combine takes).
  int DemonstrationsOfTask() const;
  // The combined review's vote (nullptr when the review is of one
  // demonstration).
  const Consensus* consensus() const { return combined_ ? &combined_->consensus : nullptr; }
  // In a combined review: demonstration `demonstration` (index into
  // consensus()->demonstrations) shown from frame `frame`, its recorded
  // frames processed again for the views; the combined review stays.
  bool ShowCombinedSource(int demonstration, int frame);
  // The combined demonstration whose frames are on screen, or -1.
  int combined_source_on_screen() const { return combined_ ? combined_->on_screen : -1; }

  // Takes every frame the runner published since last time into the plot
  // and the lists, and refreshes the frame on screen.
  void PullFrames();
  // Shows frame `frame` in every view and puts the plot's cursor there.
  void ShowFrame(int frame);

  PipelineRunner* runner() const { return runner_; }
  ReviewPanel* review_panel() const { return review_; }
  Transport* transport() const { return transport_; }
  ParametersPanel* parameters_panel() const { return parameters_; }
  RobotPanel* robot_panel() const { return robot_panel_; }
  // The review of the demonstration on screen (ReviewSession: the draft,
  // its history, its journals); not reviewing before one.
  ReviewSession* review_session() const { return review_session_.get(); }
  // The review folder of the demonstration on screen (nullptr before one).
  const ReviewFolder* review_folder() const { return review_session_->folder(); }
  // The frame on screen (-1 before the first).
  int frame_on_screen() const;
  // The error on the status line now, without its heading: the run's (a
  // source that did not open, a review that could not be made) until the
  // next run, else the review's (an export refused) until the review
  // changes; "" when none.
  QString last_error() const;
  // The status line's state text (what is on screen, an export done or
  // refused).
  QString state_text() const;
  // The session of the demonstration on screen: being recorded, or
  // reopened ("" when none).
  const std::string& session_dir() const { return session_dir_; }
  // The status bar's session field ("recording into DIR: N frames", a
  // camera that stopped delivering).
  QString session_status() const;
  // Review edits written to the session's edit log so far.
  int session_edits_written() const;
  // The status bar's lag field: how far processing is behind live cameras
  // ("2.4 s behind the cameras, 72 frames queued"), or where the
  // demonstration ended at the bound; "" while it keeps up.
  QString lag_status() const;
  // Camera-view redraws skipped while processing was behind (the views are
  // redrawn less often then).
  int views_skipped() const { return views_skipped_; }

 signals:
  // The review folder of the demonstration was made or reopened.
  void ReviewReady(QString dir);
  // The run ended: finished, failed or stopped at its last frame.
  void RunEnded();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void BuildWidgets();
  void BuildMenus();
  void OnOpened();
  void OnFinished();
  void OnFailed(const QString& message);
  void OnParametersChanged();
  // Re-decides the recorded demonstration with the panel's parameters and
  // the review's registration corrections (RecognizeAgain).
  Status Redecide(const std::vector<int>& removed, const std::vector<RegistrationEvent>& added,
                  std::vector<RecognizedAction>* actions) const;
  // A failure of the run on screen: on the status line until the next run.
  void ShowError(const QString& title, const QString& message);
  // What the review's last export said ("TITLE: MESSAGE", or MESSAGE alone
  // when there is no title): on the status line until the review changes
  // or the next export.
  void SayReview(const QString& title, const QString& message, bool error);
  // Keeps the review's edits in the session `dir` too (its edit log).
  void AddSessionSink(const std::string& dir);
  void UpdateStatus();
  // `fixed` (a reopened session's own parameters) replaces the parameters
  // panel's and turns recording off.
  void StartRun(SourceOpener opener, const std::string& spec, int last_frame,
                std::optional<PipelineOptions> fixed = std::nullopt);
  std::string SessionsRoot() const;
  // The review of a reopened session, at its end: its task and edit log.
  void RestoreSessionReview(const RecognitionSummary& replayed);
  void OpenDialog();
  void ExportDialog();
  std::string ReviewsRoot() const;
  // A new review's header (source, name, the parameters the run used) and
  // its folder under ReviewsRoot().
  ReviewInfo NewReviewInfo(const std::string& source_spec) const;
  std::string NewReviewDir(const std::string& name, const char* separator) const;
  // The desk of the source on screen (a scenario's table and layout, else
  // the source's desk layout) with the blocks where perception saw them in
  // `perceived`.
  TaskDesk PerceivedSourceDesk(const PerceivedDesk& perceived) const;

  MainWindowOptions options_;
  SpecOpener spec_opener_;
  PipelineRunner* runner_ = nullptr;
  CameraView* views_[2] = {nullptr, nullptr};
  TrvBars* trv_bars_ = nullptr;
  ConfidencePlot* plot_ = nullptr;
  Transport* transport_ = nullptr;
  ReviewPanel* review_ = nullptr;
  ParametersPanel* parameters_ = nullptr;
  QDockWidget* review_dock_ = nullptr;
  QDockWidget* parameters_dock_ = nullptr;
  QDockWidget* robot_dock_ = nullptr;
  RobotPanel* robot_panel_ = nullptr;
  QLabel* rate_label_ = nullptr;
  QLabel* state_label_ = nullptr;
  QLabel* session_label_ = nullptr;
  QLabel* lag_label_ = nullptr;
  QString session_text_;  // the session field unelided (session_status())
  // Issue 27: the task on screen (DayDemonstration::task), what a repetition
  // about to open belongs to, and the combined review.
  std::string current_task_;
  std::string again_task_;
  struct CombinedReview {
    Consensus consensus;
    std::vector<int> day;        // demonstrations_ index of each combined one
    std::map<int, int> step_of;  // draft step id -> consensus step
    int on_screen = -1;          // the combined demonstration whose frames are shown
  };
  std::optional<CombinedReview> combined_;
  // A combined review's source being shown: the run only feeds the views.
  bool view_only_ = false;
  int pending_seek_ = -1;
  // Each step's agreement as the draft now reads it (ReviewPanel::SetAgreement).
  std::map<int, StepAgreement> CombinedAgreement() const;
  void UpdateAgainControls();
  // What BehindBound said, until the next run.
  QString behind_line_;
  bool end_asked_ = false;  // EndDemonstration asked in this run
  int views_skipped_ = 0;
  qint64 views_drawn_ms_ = -1;
  void UpdateLag();
  QTimer* status_timer_ = nullptr;
  QAction* saliency_action_ = nullptr;
  QAction* demonstration_action_ = nullptr;
  QMenu* demonstrations_menu_ = nullptr;
  // The live source of the day: what Start demonstration opens again.
  std::string live_spec_;
  std::vector<DayDemonstration> demonstrations_;
  void UpdateDemonstrationControls();
  void RebuildDemonstrationsMenu();

  std::string spec_;            // what is on screen, as opened
  std::string pending_review_;  // a review being reopened: its folder
  std::unique_ptr<ReviewSession> review_session_;
  std::shared_ptr<const FrameResult> shown_;
  int newest_ = -1;
  // Registrations the relevance stage made while the source is processed
  // live (listed in the review before it begins).
  std::vector<RegistrationEvent> live_registrations_;
  int first_ = 0;
  // The status line: what the run is doing, a failure of the run (until
  // the next run), and what the review's export said (until the review
  // changes).
  QString run_state_;
  QString run_error_;       // the message alone (last_error())
  QString run_error_line_;  // "TITLE: MESSAGE" as the status line shows it
  QString review_message_;  // the line as shown
  QString review_error_;    // the message alone when it is an error, else ""
  // Sessions (issue 13).
  struct ReopenedSession {
    std::string dir;
    SessionReview review;
  };
  std::optional<ReopenedSession> reopened_;
  // The desk perception saw when the demonstration on screen started and
  // ended (RecognitionSummary): an approved task's desk and the robot
  // panel's "end of demonstration". Empty until the run has finished.
  PerceivedDesk perceived_start_;
  PerceivedDesk perceived_end_;
  std::string session_dir_;
  bool recording_ = false;
  QString recording_problem_;
};

// What `heed render` (and `heed run` without a display, and the screenshot
// tests) draw: the whole main window at one frame.
struct RenderRequest {
  // SOURCE as `heed gui` takes it; ignored when review_dir is set.
  std::string spec;
  // A review folder to show (its draft and edits; its source is processed).
  std::string review_dir;
  // The frame to show; the source is processed up to it and no further.
  // -1: the whole demonstration, shown at its last frame with the
  // recognised task in the review (a review folder is made under
  // reviews_root).
  int frame = -1;
  // The window's size in pixels (default 1600x900).
  QSize size{1600, 900};
  std::string reviews_root;
  SpecOpener opener;
  // Called once the frame is on screen, before the grab (tests, hidden
  // options drive edits through it).
  std::function<void(MainWindow*)> before_grab;
  bool Check(std::string* error) const;
};

// Renders the main window for `request` into *image with QWidget::grab().
// Needs a QApplication (under QT_QPA_PLATFORM=offscreen headless); the
// camera images come from the engine's own EGL context, so no Qt GL is
// involved. Fails with the source's message when it does not open or
// breaks before the frame.
Status RenderMainWindow(const RenderRequest& request, QImage* image);

}  // namespace heed::ui
