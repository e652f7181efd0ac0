// The teaching station and sessions (issue 13): every demonstration it
// processes is recorded into a session folder named in the status bar, the
// review's edits go into the session's edit log, and `heed gui --session`
// reopens one with its frames, its task and its edits; a live camera that
// stops is reported and stored as a gap. Short clips (20 frames) on the
// offscreen platform.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include <QAction>
#include <QSignalSpy>
#include <gtest/gtest.h>

#include "engine/scenario_bridge/desk_layout_from_scenario.h"
#include "engine/scenario_bridge/simulator_source.h"
#include "engine/session/session.h"
#include "engine/sim/scenario.h"
#include "tests/engine/io/fake_capture_pair.h"
#include "tests/support/temp_dir.h"
#include "ui/main_window.h"
#include "ui/review_panel.h"

namespace heed::ui {
namespace {

namespace fs = std::filesystem;

const std::string kTask1 = std::string(HEED_RESOURCE_DIR) + "/scenarios/task1-example.json";

// The first `limit` frames of an owned source.
class FirstFrames : public FrameSource {
 public:
  FirstFrames(std::unique_ptr<FrameSource> source, int limit) : source_(std::move(source)), limit_(limit) {}
  bool Next(StereoFrame* frame) override { return delivered_ < limit_ && source_->Next(frame) && ++delivered_; }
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
  explicit TempRoot(const std::string& name)
      : path_(testing::FreshTempDir("session_window_" + name)) {}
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
    ASSERT_TRUE(ended.wait(300000)) << "the run did not end";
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
  ASSERT_TRUE(ended.wait(300000)) << "the reopened session did not end";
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
  for (const auto& entry : fs::directory_iterator(root / "sessions")) sessions += entry.is_directory() ? 1 : 0;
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
  EXPECT_TRUE(window.last_error().contains(QString::fromStdString(root / "reviews"))) << window.last_error().toStdString();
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
          [simulator](int i, StereoFrame* f) { return i < kGapClipFrames && simulator->Next(f); }, kGapStop, 1000);
      return Status::Ok();
    };
  });
  QSignalSpy events(window.runner(), &PipelineRunner::CameraEvent);
  QSignalSpy ended(&window, &MainWindow::RunEnded);
  ASSERT_TRUE(window.OpenSource(kTask1));
  ASSERT_TRUE(ended.wait(300000));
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

}  // namespace
}  // namespace heed::ui
