// The teaching station and sessions (issue 13): every demonstration it
// processes is recorded into a session folder named in the status bar, the
// review's edits go into the session's edit log, and `heed gui --session`
// reopens one with its frames, its task and its edits; a live camera that
// stops is reported and stored as a gap. Short clips (20 frames) on the
// offscreen platform.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <QAction>
#include <QSignalSpy>
#include <nlohmann/json.hpp>

#include <QApplication>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QTest>

#include "engine/robot/simon_server.h"
#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/session/session.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"
#include "tests/engine/io/fake_capture_pair.h"
#include "tests/engine/session/session_test_util.h"
#include "tests/support/quick_lift.h"
#include "tests/support/temp_dir.h"
#include "ui/main_window.h"
#include "ui/review_panel.h"
#include "ui/robot_panel.h"
#include "ui/transport.h"

namespace heed::ui {
namespace {

namespace fs = std::filesystem;

const std::string kTask1 = std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json";

// Long enough for the slowest shared machine; every wait ends on its
// condition, never on the time.
constexpr int kPatienceMs = 20 * 60 * 1000;

// The first `limit` frames of an owned source.
class FirstFrames : public FrameSource {
 public:
  FirstFrames(std::unique_ptr<FrameSource> source, int limit) : source_(std::move(source)), limit_(limit) {}
  bool Next(StereoFrame* frame) override {
    return delivered_ < limit_ && source_->Next(frame) && ++delivered_;
  }
  SourceStatus status() const override {
    return delivered_ >= limit_ ? SourceStatus{SourceState::kEndOfStream, "cut"} : source_->status();
  }
  std::string description() const override { return source_->description() + " (first frames)"; }
  double fps() const override { return source_->fps(); }

 private:
  std::unique_ptr<FrameSource> source_;
  int limit_;
  int delivered_ = 0;
};

SpecOpener FirstFramesOpener(int frames) {
  return [frames](const std::string& spec) -> SourceOpener {
    return [spec, frames](RunnerSource* out) {
      if (Status s = ScenarioOpener(spec)(out); !s.ok()) return s;
      out->source = std::make_unique<FirstFrames>(std::move(out->source), frames);
      return Status::Ok();
    };
  };
}

// A fresh folder for one test, removed again at its end.
class TempRoot {
 public:
  explicit TempRoot(const std::string& name) : path_(testing::FreshTempDir("session_window_" + name)) {}
  ~TempRoot() { fs::remove_all(path_); }
  std::string operator/(const std::string& sub) const { return (path_ / sub).string(); }

 private:
  fs::path path_;
};

MainWindowOptions Options(const TempRoot& root) {
  MainWindowOptions o;
  o.use_settings = false;
  o.message_boxes = false;
  o.reviews_root = root / "reviews";
  o.sessions_root = root / "sessions";
  o.record_sessions = true;
  return o;
}

std::vector<SessionEdit> EditsOf(const std::string& dir) {
  SessionReader reader;
  EXPECT_TRUE(reader.Open(dir).ok());
  std::vector<SessionEdit> edits;
  EXPECT_TRUE(reader.ReadEdits(&edits).ok());
  return edits;
}

TEST(SessionWindow, RecordsEachDemonstrationAndReopensItWithItsTaskAndEdits) {
  constexpr int kFrames = 20;
  TempRoot root("reopen");
  std::string session;
  std::vector<int> registered;
  size_t steps = 0;
  int journal_lines = 0;
  {
    MainWindow window(Options(root));
    window.SetSpecOpener(FirstFramesOpener(kFrames));
    QSignalSpy ended(&window, &MainWindow::RunEnded);
    ASSERT_TRUE(window.OpenSource(kTask1));
    ASSERT_TRUE(ended.wait(kPatienceMs)) << "the run did not end";
    ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
    session = window.session_dir();
    ASSERT_FALSE(session.empty()) << "no session recorded";
    EXPECT_EQ(fs::path(session).parent_path().string(), root / "sessions");
    EXPECT_TRUE(window.session_status().contains(QString::fromStdString(session)))
        << window.session_status().toStdString();
    {
      SessionReader reader;
      const Status opened = reader.Open(session);
      ASSERT_TRUE(opened.ok()) << opened.message();
      EXPECT_TRUE(reader.finished());
      EXPECT_EQ(reader.frames().size(), static_cast<size_t>(kFrames));
      EXPECT_FALSE(reader.summary().is_null());
    }
    // Edits of the review: a registration added (re-deciding the task in
    // the same step), undone and redone; each goes into the session's log
    // as the review folder journals it.
    ReviewPanel* review = window.review_panel();
    ASSERT_TRUE(review->reviewing());
    review->SetCurrentFrame(10);
    review->AddRegistration();
    ASSERT_FALSE(review->draft().registered().empty()) << review->message().toStdString();
    review->undo_action()->trigger();
    EXPECT_TRUE(review->draft().registered().empty());
    review->redo_action()->trigger();
    registered = review->draft().registered();
    steps = review->draft().steps().size();
    ASSERT_FALSE(registered.empty());
    journal_lines = window.review_folder()->journal_lines();
    const std::vector<SessionEdit> edits = EditsOf(session);
    ASSERT_EQ(static_cast<int>(edits.size()), journal_lines);
    EXPECT_EQ(window.session_edits_written(), journal_lines);
    // The step is the registration and the re-decision it causes: its
    // edits, then their undo and their redo, one line each.
    EXPECT_EQ(edits.front().kind, "register");
    EXPECT_EQ(edits.back().kind, "redo");
    bool undone = false;
    for (const SessionEdit& e : edits) undone = undone || e.kind == "undo";
    EXPECT_TRUE(undone);
  }

  // Reopened in a new window: the stored frames, the task, the edits.
  MainWindow window(Options(root));
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  ASSERT_TRUE(window.OpenSession(session));
  ASSERT_TRUE(ended.wait(kPatienceMs)) << "the reopened session did not end";
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(window.runner()->frame_count(), kFrames);
  EXPECT_EQ(window.session_dir(), session);
  EXPECT_TRUE(window.session_status().contains("reopened")) << window.session_status().toStdString();
  ReviewPanel* review = window.review_panel();
  ASSERT_TRUE(review->reviewing());
  EXPECT_EQ(review->draft().registered(), registered);
  EXPECT_EQ(review->draft().steps().size(), steps);
  // Reopening records nothing new.
  int sessions = 0;
  for (const auto& entry : fs::directory_iterator(root / "sessions"))
    sessions += entry.is_directory() ? 1 : 0;
  EXPECT_EQ(sessions, 1);
  // The restored edits are not written twice; a new one is appended.
  EXPECT_EQ(static_cast<int>(EditsOf(session).size()), journal_lines);
  EXPECT_EQ(window.review_folder()->journal_lines(), journal_lines);
  // Undone again edit by edit (a reopened draft's undo stack holds one
  // step per edit) until the registration is gone: every undo is logged.
  int undos = 0;
  while (!review->draft().registered().empty() && undos < 5) {
    review->undo_action()->trigger();
    ++undos;
  }
  EXPECT_TRUE(review->draft().registered().empty());
  const std::vector<SessionEdit> edits = EditsOf(session);
  ASSERT_EQ(static_cast<int>(edits.size()), journal_lines + undos);
  EXPECT_EQ(static_cast<int>(edits.size()), window.review_folder()->journal_lines());
  EXPECT_EQ(edits.back().kind, "undo");
}

TEST(SessionWindow, AFolderThatIsNotASessionIsAMessage) {
  TempRoot root("notasession");
  MainWindow window(Options(root));
  EXPECT_FALSE(window.OpenSession(root / "reviews"));
  EXPECT_TRUE(window.last_error().contains(QString::fromStdString(root / "reviews")))
      << window.last_error().toStdString();
}

// A live pair whose right camera stops at frame 5 and does not come back:
// the window says so in its status bar, the run goes on with the left
// camera, and the session stores the frames after it as a gap.
constexpr int kGapClipFrames = 15, kGapStop = 5;

TEST(SessionWindow, ACameraThatStopsIsReportedAndRecordedAsAGap) {
  constexpr int kFrames = kGapClipFrames, kStop = kGapStop;
  TempRoot root("gap");
  MainWindow window(Options(root));
  window.SetSpecOpener([](const std::string& spec) -> SourceOpener {
    return [spec](RunnerSource* out) {
      const ScenarioLoadResult loaded = LoadScenarioFile(spec);
      if (!loaded.status.ok()) return loaded.status;
      auto simulator = std::make_shared<SimulatorSource>(loaded.scenario);
      out->layout = DeskLayoutFromScenario(loaded.scenario);
      out->name = "live";
      out->source = std::make_unique<testing::FakeCapturePair>(
          [simulator](int i, StereoFrame* f) { return i < kGapClipFrames && simulator->Next(f); }, kGapStop,
          1000);
      return Status::Ok();
    };
  });
  QSignalSpy events(window.runner(), &PipelineRunner::CameraEvent);
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  ASSERT_TRUE(window.OpenSource(kTask1));
  ASSERT_TRUE(ended.wait(kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(window.runner()->frame_count(), kFrames);
  ASSERT_EQ(events.count(), 1);
  EXPECT_TRUE(events.front().front().toString().startsWith("right camera stopped delivering at frame 5"))
      << events.front().front().toString().toStdString();
  EXPECT_TRUE(window.session_status().contains("right camera: no frames since frame 5"))
      << window.session_status().toStdString();
  SessionReader reader;
  ASSERT_TRUE(reader.Open(window.session_dir()).ok());
  EXPECT_EQ(reader.gap_frames(), kFrames - kStop);
  EXPECT_TRUE(reader.frames().back().missing[1]);
}

// The first `count` frames of the short demonstration, rendered before the
// run, so a fake camera can deliver them faster than any pipeline.
std::vector<StereoFrame> RenderedFrames(int count) {
  SimulatorSource simulator(testing::ShortScenario());
  std::vector<StereoFrame> frames;
  StereoFrame f;
  while (static_cast<int>(frames.size()) < count && simulator.Next(&f)) frames.push_back(f);
  return frames;
}

// An opener of a fake live pair delivering `frames` as fast as it is read,
// counting the frames read from it in *delivered.
SpecOpener FastCamerasOpener(std::shared_ptr<const std::vector<StereoFrame>> frames,
                             std::shared_ptr<std::atomic<int>> delivered) {
  return [frames, delivered](const std::string&) -> SourceOpener {
    return [frames, delivered](RunnerSource* out) {
      out->layout = DeskLayoutFromScenario(testing::ShortScenario());
      out->name = "live";
      out->source = std::make_unique<testing::FakeCapturePair>(
          [frames, delivered](int i, StereoFrame* f) {
            if (i >= static_cast<int>(frames->size())) return false;
            *f = (*frames)[i];
            *delivered = i + 1;
            return true;
          },
          1 << 30, 1 << 30);
      return Status::Ok();
    };
  };
}

// Cameras faster than processing (issue 26): the window says how far
// behind it is, and every frame the cameras gave is processed, in order,
// and recorded; none is dropped to catch up.
TEST(SessionWindow, ProcessingBehindLiveCamerasShowsTheLagAndLosesNoFrame) {
  constexpr int kFrames = 45;
  TempRoot root("behind");
  auto frames = std::make_shared<const std::vector<StereoFrame>>(RenderedFrames(kFrames));
  ASSERT_EQ(static_cast<int>(frames->size()), kFrames);
  auto delivered = std::make_shared<std::atomic<int>>(0);
  MainWindow window(Options(root));
  window.SetSpecOpener(FastCamerasOpener(frames, delivered));
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  QSignalSpy bound(window.runner(), &PipelineRunner::BehindBound);
  ASSERT_TRUE(window.OpenSource(kTask1));
  // HEED_SCREENSHOT_DIR: the window as the teacher sees it while behind
  // (docs/teaching-station.md's picture of the lag).
  const char* screenshots = std::getenv("HEED_SCREENSHOT_DIR");
  if (screenshots) {
    window.resize(1600, 900);
    window.show();
  }
  QString shown;
  bool grabbed = false;
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        if (shown.isEmpty() && window.lag_status().contains("behind the cameras"))
          shown = window.lag_status();
        // A few frames on screen first, so the picture shows the views too.
        if (screenshots && !grabbed && window.lag_status().contains("behind") &&
            window.runner()->frame_count() >= 8) {
          grabbed = window.grab().save(QString::fromUtf8(screenshots) + "/lag.png");
        }
        return ended.count() > 0;
      },
      kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_TRUE(shown.contains(QRegularExpression("^[0-9.]+ s behind the cameras, [0-9]+ frames queued$")))
      << "the lag was not shown: '" << shown.toStdString() << "'";
  EXPECT_GT(window.runner()->peak_frames_queued(), 1);
  EXPECT_EQ(bound.count(), 0);
  EXPECT_FALSE(window.runner()->ended_behind());
  // Every frame read, processed in order, recorded.
  EXPECT_EQ(delivered->load(), kFrames);
  EXPECT_EQ(window.runner()->frames_read(), kFrames);
  ASSERT_EQ(window.runner()->frame_count(), kFrames);
  const std::vector<RecordedFrame> recorded = window.runner()->Recorded();
  ASSERT_EQ(static_cast<int>(recorded.size()), kFrames);
  for (int i = 0; i < kFrames; ++i) EXPECT_EQ(recorded[i].relevance.frame, i);
  SessionReader reader;
  ASSERT_TRUE(reader.Open(window.session_dir()).ok());
  ASSERT_EQ(static_cast<int>(reader.frames().size()), kFrames);
  for (int i = 0; i < kFrames; ++i) EXPECT_EQ(reader.frames()[i].frame, i);
  // Caught up and ended: nothing behind any more.
  EXPECT_TRUE(window.lag_status().isEmpty()) << window.lag_status().toStdString();
  EXPECT_TRUE(window.review_panel()->reviewing());
}

// At the bound (RunnerOptions::max_behind_s) the cameras are read no
// further and the demonstration ends there: said, and every frame read
// still processed and recorded before the review begins.
TEST(SessionWindow, AtTheLagBoundTheDemonstrationEndsWithEveryFrameReadProcessed) {
  constexpr int kFrames = 45;
  TempRoot root("bound");
  auto frames = std::make_shared<const std::vector<StereoFrame>>(RenderedFrames(kFrames));
  auto delivered = std::make_shared<std::atomic<int>>(0);
  MainWindowOptions options = Options(root);
  options.max_behind_s = 0.3;  // 9 frames at 30 frames/s
  MainWindow window(options);
  window.SetSpecOpener(FastCamerasOpener(frames, delivered));
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  QSignalSpy bound(window.runner(), &PipelineRunner::BehindBound);
  ASSERT_TRUE(window.OpenSource(kTask1));
  ASSERT_TRUE(ended.wait(kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  ASSERT_EQ(bound.count(), 1);
  EXPECT_TRUE(
      bound.front().front().toString().startsWith("processing fell 0.3 s (9 frames) behind the cameras"))
      << bound.front().front().toString().toStdString();
  EXPECT_TRUE(window.runner()->ended_behind());
  EXPECT_TRUE(window.runner()->finished());
  // Why it ended is said until the next run.
  EXPECT_TRUE(window.lag_status().startsWith("ended at the bound, 0.3 s behind the cameras"))
      << window.lag_status().toStdString();
  // The cameras were read no further ...
  const int read = delivered->load();
  EXPECT_LT(read, kFrames);
  EXPECT_GE(read, 9);
  // ... and what they gave was processed and recorded in full.
  EXPECT_EQ(window.runner()->frames_read(), read);
  EXPECT_EQ(window.runner()->frame_count(), read);
  SessionReader reader;
  ASSERT_TRUE(reader.Open(window.session_dir()).ok());
  EXPECT_TRUE(reader.finished());
  EXPECT_EQ(static_cast<int>(reader.frames().size()), read);
  EXPECT_TRUE(window.review_panel()->reviewing());
}

}  // namespace
}  // namespace heed::ui

namespace heed::ui {
namespace {

// The quick lift of block 1 (tests/support/quick_lift.h).
Scenario QuickLiftScenario() {
  const nlohmann::json j = testing::QuickLiftScenarioJson();
  const ScenarioLoadResult loaded = ParseScenario(j.dump(), "task1-lift");
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  return loaded.scenario;
}

// A teacher's day (issue 26): a fake live camera pair that never ends by
// itself (a quick lift and set-down, then the desk still), two
// demonstrations in one window: the first ended with the button, the
// second by itself once the desk has been still; each reviewed (what needs
// a look looked at, the rest confirmed in one step), exported and dry-run
// against Simon's stand-in, then the first reopened from the day's list.
// The cameras run at most half a second ahead of processing (a camera
// paced by the pipeline rather than the clock), so the test waits only on
// what the window does, however loaded the machine.
TEST(SessionWindow, TwoLiveDemonstrationsAreEachReviewedExportedAndDryRun) {
  constexpr int kAhead = 15;
  TempRoot root("day");
  MainWindow window(Options(root));
  window.show();
  QApplication::setActiveWindow(&window);
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  // Set when the test ends, before the window goes: a camera waiting for
  // the pipeline gives up.
  auto quit = std::make_shared<std::atomic<bool>>(false);
  struct Quit {
    std::shared_ptr<std::atomic<bool>> flag;
    ~Quit() { *flag = true; }
  } quit_at_end{quit};
  int openings = 0;
  PipelineRunner* runner = window.runner();
  window.SetSpecOpener([&openings, runner, quit](const std::string& spec) -> SourceOpener {
    return [spec, &openings, runner, quit](RunnerSource* out) {
      ++openings;
      const Scenario scenario = QuickLiftScenario();
      auto simulator = std::make_shared<SimulatorSource>(scenario);
      auto last = std::make_shared<StereoFrame>();
      out->layout = DeskLayoutFromScenario(scenario);
      out->name = "live";
      out->source = std::make_unique<testing::FakeCapturePair>(
          [simulator, last, runner, quit](int i, StereoFrame* f) {
            while (i - runner->frame_count() > kAhead && !runner->stopping() && !*quit) {
              std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            if (simulator->Next(f)) {
              *last = *f;
              return true;
            }
            // The demonstration is over; the cameras go on seeing the desk.
            *f = *last;
            for (double& t : f->t_s) t += (i - last->index) / 30.0;
            f->index = i;
            return true;
          },
          1 << 30, 1 << 30);
      return Status::Ok();
    };
  });
  auto simon = [] {
    SimonServerOptions o;
    o.port = 0;
    o.step_time_s = 0.01;
    auto server = std::make_unique<SimonServer>(o);
    EXPECT_TRUE(server->Listen().ok());
    return server;
  }();
  window.robot_panel()->url_edit()->setText(QString::fromStdString(simon->url()));
  const int demo_frames = Demonstrator(QuickLiftScenario()).frame_count();
  ASSERT_GT(demo_frames, 0);

  const auto review_export_and_dry_run = [&](int n) {
    ReviewSession* review = window.review_session();
    ASSERT_TRUE(review->reviewing());
    ASSERT_FALSE(review->draft().steps().empty()) << "nothing recognised in demonstration " << n;
    // One at a time, as a teacher does: an answer can change the task (a
    // reading that drops a step), and what needs a look is asked again.
    for (int looked_at = 0;; ++looked_at) {
      const std::vector<Attention> needing = review->NeedingAttention();
      if (needing.empty()) break;
      ASSERT_LT(looked_at, 50) << "the steps needing attention never run out in demonstration " << n;
      const Attention& at = needing.front();
      const ReviewResult r =
          at.question >= 0 ? review->Answer(at.question, 0) : review->Apply("Confirm", {[&] {
                                                                              TaskEdit e;
                                                                              e.kind = EditKind::kConfirm;
                                                                              e.step_id = at.step_id;
                                                                              return e;
                                                                            }()});
      ASSERT_TRUE(r.ok()) << r.status.message;
    }
    const ReviewResult rest = review->ConfirmRemaining();
    ASSERT_TRUE(rest.ok() || rest.status.code == ReviewCode::kNothingPending) << rest.status.message;
    const std::string path = root / ("demonstration" + std::to_string(n) + ".json");
    const Status exported = window.ExportChosen([&] { return path; });
    ASSERT_TRUE(exported.ok()) << exported.message();
    EXPECT_TRUE(fs::exists(root / ("demonstration" + std::to_string(n) + ".txt")));
    RobotPanel* robot = window.robot_panel();
    // The panel's own slots: its dock is a tab behind the parameters.
    robot->ConnectToRobot();
    ASSERT_EQ(robot->last_status(), LinkStatus::kOk) << robot->message().toStdString();
    robot->DryRun();
    EXPECT_EQ(robot->last_status(), LinkStatus::kOk) << robot->message().toStdString();
  };

  // The first: ended with the button once the task has been shown.
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  ASSERT_TRUE(window.OpenSource(kTask1));
  QPushButton* button = window.transport()->demonstration_button();
  ASSERT_TRUE(
      QTest::qWaitFor([&] { return window.runner()->frame_count() >= demo_frames + 10; }, kPatienceMs));
  ASSERT_TRUE(button->isVisible());
  EXPECT_EQ(button->text(), "End demonstration");
  QTest::mouseClick(button, Qt::LeftButton);
  ASSERT_TRUE(ended.wait(kPatienceMs)) << "the first demonstration did not end";
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(button->text(), "Start demonstration");
  review_export_and_dry_run(1);
  const std::vector<TaskStep> first_steps = window.review_session()->draft().steps();

  // The second: started with the key, ended by itself when the desk has
  // been still for a second after the last set-down.
  window.SetEndWhenStill(1.0);
  ended.clear();
  QTest::keyClick(&window, Qt::Key_F5);
  ASSERT_TRUE(window.runner()->running() || ended.count() > 0);
  ASSERT_TRUE(ended.wait(kPatienceMs)) << "the second demonstration did not end by itself";
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  EXPECT_EQ(openings, 2);
  review_export_and_dry_run(2);

  // The day's list: both, each with its own recording and review.
  const std::vector<DayDemonstration>& day = window.demonstrations();
  ASSERT_EQ(day.size(), 2u);
  EXPECT_NE(day[0].review_dir, day[1].review_dir);
  ASSERT_FALSE(day[0].session_dir.empty());
  EXPECT_NE(day[0].session_dir, day[1].session_dir);
  for (const DayDemonstration& d : day) {
    SessionReader reader;
    ASSERT_TRUE(reader.Open(d.session_dir).ok());
    EXPECT_TRUE(reader.finished());
    EXPECT_GE(static_cast<int>(reader.frames().size()), demo_frames);
    // The review's edits are in the session's log as in the folder.
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Open(d.review_dir, &folder, &draft).ok());
    EXPECT_EQ(static_cast<int>(EditsOf(d.session_dir).size()), folder.journal_lines());
  }

  // The first reopened from the list: its recorded frames, its review as left.
  ended.clear();
  ASSERT_TRUE(window.ReopenDemonstration(0));
  ASSERT_TRUE(ended.wait(kPatienceMs));
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();
  ASSERT_EQ(window.review_session()->draft().steps().size(), first_steps.size());
  for (const TaskStep& s : window.review_session()->draft().steps())
    EXPECT_EQ(s.review, ReviewState::kConfirmed);
  EXPECT_EQ(openings, 2) << "reopening reads the session, not the cameras";
}

}  // namespace
}  // namespace heed::ui
