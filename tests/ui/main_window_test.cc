// Screenshot tests of the teaching-station window (issue 10, Headless
// mode): the whole window rendered offscreen at chosen frames of both
// shared examples against golden PNGs (tests/data/ui/README.md), the real
// window under Xvfb against the same golden, and a review process killed
// mid-review that reopens with every edit.
#include "ui/main_window.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <QImage>
#include <QTest>

#include "engine/pipeline/recognition_json.h"
#include "engine/task/review_folder.h"
#include "engine/task/review_session.h"
#include "ui/confidence_plot.h"
#include "ui/parameters_panel.h"
#include "ui/review_panel.h"
#include "ui/transport.h"

namespace heed::ui {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = std::string(HEED_RESOURCE_DIR) + "/scenarios/";
const std::string kGoldens = std::string(HEED_TEST_DATA_DIR) + "/ui/";
const std::string kOut = HEED_TEST_OUTPUT_DIR;

// Goldens are kept and compared at half the window's size: small files, and
// the halving averages away single-pixel antialiasing and sensor-noise
// differences between Mesa or FreeType versions.
QImage Half(const QImage& image) {
  return image.convertToFormat(QImage::Format_RGB32)
      .scaled(image.width() / 2, image.height() / 2, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
}

struct Difference {
  double mean_abs = 0;       // mean over pixels and channels, 0..255
  double over_fraction = 0;  // pixels with a channel off by more than the threshold
};

// Compares two images of one size, writing a diff image (the actual image
// darkened, pixels over the threshold in red) to `diff_path`.
Difference Compare(const QImage& actual, const QImage& golden, int threshold, const std::string& diff_path) {
  Difference d;
  QImage diff = actual.convertToFormat(QImage::Format_RGB32);
  long long over = 0;
  double sum = 0;
  for (int y = 0; y < actual.height(); ++y) {
    const QRgb* a = reinterpret_cast<const QRgb*>(actual.constScanLine(y));
    const QRgb* g = reinterpret_cast<const QRgb*>(golden.constScanLine(y));
    QRgb* out = reinterpret_cast<QRgb*>(diff.scanLine(y));
    for (int x = 0; x < actual.width(); ++x) {
      const int dr = std::abs(qRed(a[x]) - qRed(g[x]));
      const int dg = std::abs(qGreen(a[x]) - qGreen(g[x]));
      const int db = std::abs(qBlue(a[x]) - qBlue(g[x]));
      sum += dr + dg + db;
      if (std::max({dr, dg, db}) > threshold) {
        ++over;
        out[x] = qRgb(255, 0, 0);
      } else {
        out[x] = qRgb(qRed(a[x]) / 3, qGreen(a[x]) / 3, qBlue(a[x]) / 3);
      }
    }
  }
  const double n = static_cast<double>(actual.width()) * actual.height();
  d.mean_abs = sum / (3 * n);
  d.over_fraction = over / n;
  if (d.over_fraction > 0) diff.save(QString::fromStdString(diff_path));
  return d;
}

// Checks `image` against tests/data/ui/NAME.png; HEED_UPDATE_GOLDENS=1
// writes the golden instead (see tests/data/ui/README.md).
void ExpectMatchesGolden(const QImage& image, const std::string& name, double max_mean_abs,
                         double max_over_fraction) {
  const QImage half = Half(image);
  const std::string golden_path = kGoldens + name + ".png";
  const char* update = std::getenv("HEED_UPDATE_GOLDENS");
  if (update && std::string(update) == "1") {
    ASSERT_TRUE(half.save(QString::fromStdString(golden_path))) << golden_path;
    std::printf("updated %s\n", golden_path.c_str());
    return;
  }
  QImage golden(QString::fromStdString(golden_path));
  ASSERT_FALSE(golden.isNull()) << golden_path << ": no golden; make it with HEED_UPDATE_GOLDENS=1";
  golden = golden.convertToFormat(QImage::Format_RGB32);
  ASSERT_EQ(half.size(), golden.size()) << name;
  fs::create_directories(kOut);
  const std::string actual_path = kOut + "/" + name + "-actual.png";
  const std::string diff_path = kOut + "/" + name + "-diff.png";
  const Difference d = Compare(half, golden, 48, diff_path);
  if (d.mean_abs > max_mean_abs || d.over_fraction > max_over_fraction) {
    half.save(QString::fromStdString(actual_path));
    ADD_FAILURE() << name << ": mean abs diff " << d.mean_abs << " (max " << max_mean_abs << "), "
                  << 100 * d.over_fraction << "% of pixels off by more than 48 (max "
                  << 100 * max_over_fraction << "%); see " << actual_path << " and " << diff_path;
  }
}

QImage Render(const std::string& scenario, int frame) {
  RenderRequest request;
  request.spec = kScenarios + scenario;
  request.frame = frame;
  request.reviews_root = kOut + "/reviews";
  QImage image;
  const Status st = RenderMainWindow(request, &image);
  EXPECT_TRUE(st.ok()) << st.message();
  return image;
}

// The first task at frame 170: block 1 grasped and lifted, its saliency on
// both views and its TRV rising.
TEST(MainWindowScreenshot, Task1AtFrame170MatchesItsGolden) {
  const QImage image = Render("task1-example.json", 170);
  ASSERT_EQ(image.size(), QSize(1600, 900));
  ExpectMatchesGolden(image, "task1-frame170", 6.0, 0.03);
}

// The second task at frame 150: block 4 shaken and registered (the R badge
// in the views and the bars), the saliency of the shake, the first rises of
// block 4's models in the plot.
TEST(MainWindowScreenshot, Task2AtFrame150MatchesItsGolden) {
  const QImage image = Render("task2-example.json", 150);
  ASSERT_EQ(image.size(), QSize(1600, 900));
  ExpectMatchesGolden(image, "task2-frame150", 6.0, 0.03);
}

TEST(MainWindowScreenshot, ASourceThatCannotBeOpenedIsAMessage) {
  RenderRequest request;
  request.spec = "/nonexistent/demo.json";
  request.frame = 3;
  QImage image;
  const Status st = RenderMainWindow(request, &image);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/nonexistent/demo.json"), std::string::npos) << st.message();
}

TEST(MainWindowScreenshot, ANegativeFrameOtherThanMinusOneIsRefused) {
  RenderRequest request;
  request.spec = kScenarios + "task1-example.json";
  request.frame = -7;
  QImage image;
  const Status st = RenderMainWindow(request, &image);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("frame"), std::string::npos) << st.message();
}

// A frame shown by the window's own call (not through the transport) is
// the transport's frame too: its position says it, and its playback goes
// on from there instead of bringing back the older frame it was at.
TEST(MainWindowFrame, TheTransportFollowsAFrameShownDirectly) {
  RenderRequest request;
  request.spec = kScenarios + "task1-example.json";
  request.frame = 30;
  request.reviews_root = kOut + "/reviews";
  int transport_frame = -1, on_screen = -1, cursor = -1;
  request.before_grab = [&](MainWindow* window) {
    window->ShowFrame(12);
    transport_frame = window->transport()->frame();
    on_screen = window->frame_on_screen();
    cursor = window->findChild<ConfidencePlot*>()->cursor_frame();
  };
  QImage image;
  const Status st = RenderMainWindow(request, &image);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(on_screen, 12);
  EXPECT_EQ(cursor, 12);
  EXPECT_EQ(transport_frame, 12);
}

// Counts the paint events a widget gets.
struct PaintCounter : QObject {
  int paints = 0;
  bool eventFilter(QObject*, QEvent* event) override {
    if (event->type() == QEvent::Paint) ++paints;
    return false;
  }
};

// A repaint of the window draws again what changed, not every panel: the
// docks, the views and the rest fill their own background, so Qt keeps
// what they showed until one of their widgets changes.
TEST(MainWindowFrame, ARepaintDrawsOnlyWhatChanged) {
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  MainWindow window(options);
  window.resize(1600, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QTest::qWait(50);
  PaintCounter review, parameters, transport;
  window.review_panel()->installEventFilter(&review);
  window.parameters_panel()->installEventFilter(&parameters);
  window.transport()->installEventFilter(&transport);
  for (int i = 0; i < 3; ++i) window.repaint();
  EXPECT_EQ(review.paints, 0);
  EXPECT_EQ(parameters.paints, 0);
  EXPECT_EQ(transport.paints, 0);
  window.review_panel()->update();
  window.repaint();
  EXPECT_EQ(review.paints, 1);
  EXPECT_EQ(parameters.paints, 0);
}

// Runs `command` through the shell; its exit status.
int Shell(const std::string& command) {
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The real window under Xvfb (xcb platform, a real X server) shows the
// same views as the offscreen render: the same golden, a looser tolerance
// for the platform's own differences.
TEST(MainWindowXvfb, TheRealWindowShowsTheSameViews) {
  if (Shell("command -v xvfb-run > /dev/null") != 0)
    GTEST_SKIP() << "xvfb-run is not installed (scripts/setup.sh)";
  fs::create_directories(kOut);
  const std::string shot = kOut + "/xvfb-task2-frame150.png";
  fs::remove(shot);
  const std::string command =
      "env -u QT_QPA_PLATFORM xvfb-run -a -s '-screen 0 1920x1080x24' " + std::string(HEED_BINARY) + " gui " +
      kScenarios + "task2-example.json --reviews-root " + kOut + "/reviews --screenshot-after 150 " + shot;
  ASSERT_EQ(Shell(command), 0) << command;
  const QImage image(QString::fromStdString(shot));
  ASSERT_FALSE(image.isNull()) << shot;
  ASSERT_EQ(image.size(), QSize(1600, 900));
  ExpectMatchesGolden(image, "task2-frame150", 10.0, 0.08);
}

// Starts `heed render --review DIR ... --test-confirm 2 --test-hang`, waits
// until it says the two confirmations are journalled, and SIGKILLs it.
void ConfirmTwoAndKill(const std::string& dir, const std::string& png) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    execl(HEED_BINARY, HEED_BINARY, "render", "--review", dir.c_str(), "--frame", "2", "--out", png.c_str(),
          "--test-confirm", "2", "--test-hang", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string said;
  char buffer[256];
  ssize_t n;
  while (said.find("confirmed 2 steps") == std::string::npos &&
         (n = read(out[0], buffer, sizeof buffer)) > 0) {
    said.append(buffer, n);
  }
  close(out[0]);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_NE(said.find("confirmed 2 steps"), std::string::npos) << "the review process said: " << said;
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

TEST(MainWindowReview, AKilledReviewReopensWithEveryEdit) {
  const std::string dir = kOut + "/killed-review";
  fs::remove_all(dir);
  std::vector<RecognizedAction> actions(3);
  actions[0].name = "moveUp";
  actions[0].args = {1};
  actions[0].begin_frame = 40, actions[0].end_frame = 70, actions[0].lead_frame = 60;
  actions[1].name = "placeRightOf";
  actions[1].args = {1, 4};
  actions[1].begin_frame = 70, actions[1].end_frame = 130, actions[1].lead_frame = 110;
  actions[2].name = "moveDown";
  actions[2].args = {1};
  actions[2].begin_frame = 130, actions[2].end_frame = 160, actions[2].lead_frame = 150;
  ReviewInfo info;
  info.source_spec = kScenarios + "task1-example.json";
  info.name = "killed";
  {
    ReviewFolder folder;
    TaskDraft draft;
    const Status created = ReviewFolder::Create(
        dir, info, RecognitionSummaryToJson(SummarizeRecognition(actions, {}, 200)), &folder, &draft);
    ASSERT_TRUE(created.ok()) << created.message();
  }
  ConfirmTwoAndKill(dir, kOut + "/killed-review.png");
  if (HasFatalFailure()) return;

  // Every edit made before the kill is there: the folder replays it ...
  ReviewFolder reopened;
  TaskDraft draft;
  const Status opened = ReviewFolder::Open(dir, &reopened, &draft);
  ASSERT_TRUE(opened.ok()) << opened.message();
  ASSERT_EQ(draft.steps().size(), 3u);
  EXPECT_EQ(draft.steps()[0].review, ReviewState::kConfirmed);
  EXPECT_EQ(draft.steps()[1].review, ReviewState::kConfirmed);
  EXPECT_EQ(draft.steps()[2].review, ReviewState::kPending);

  // ... and the window reopens it in its review panel.
  RenderRequest request;
  request.review_dir = dir;
  request.frame = 2;
  int confirmed = -1;
  int shown_after_seek = -1;
  request.before_grab = [&](MainWindow* window) {
    confirmed = 0;
    for (const auto& step : window->review_panel()->draft().steps())
      confirmed += step.review == ReviewState::kConfirmed;
    // A selection in the review seeks the views to its frame.
    emit window->review_panel()->SeekRequested(1);
    shown_after_seek = window->frame_on_screen();
  };
  QImage image;
  const Status st = RenderMainWindow(request, &image);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(confirmed, 2);
  EXPECT_EQ(shown_after_seek, 1);
}

// Export says that steps are pending before it asks where to write (issue
// 26), and what it said belongs to that state: once the review changes and
// an export succeeds, the refusal is gone from the status line.
TEST(MainWindowReview, ExportSaysPendingStepsBeforeAskingAndTheMessageGoesWithTheState) {
  const std::string dir = kOut + "/export-review";
  fs::remove_all(dir);
  std::vector<RecognizedAction> actions(2);
  actions[0].name = "moveUp";
  actions[0].args = {1};
  actions[0].begin_frame = 40, actions[0].end_frame = 70, actions[0].lead_frame = 60;
  actions[1].name = "placeRightOf";
  actions[1].args = {1, 4};
  actions[1].begin_frame = 70, actions[1].end_frame = 130, actions[1].lead_frame = 110;
  ReviewInfo info;
  info.source_spec = kScenarios + "task1-example.json";
  info.name = "export";
  {
    ReviewFolder folder;
    TaskDraft draft;
    ASSERT_TRUE(ReviewFolder::Create(dir, info,
                                     RecognitionSummaryToJson(SummarizeRecognition(actions, {}, 200)),
                                     &folder, &draft)
                    .ok());
  }
  MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  options.reviews_root = kOut + "/reviews";
  MainWindow window(options);
  bool ended = false;
  QObject::connect(&window, &MainWindow::RunEnded, [&] { ended = true; });
  ASSERT_TRUE(window.OpenReview(dir, 2));
  for (int i = 0; i < 6000 && !ended; ++i) QTest::qWait(50);
  ASSERT_TRUE(ended);
  ASSERT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();

  int asked = 0;
  const std::string out = kOut + "/exported-task";
  fs::remove(out + ".json");
  const auto choose = [&] {
    ++asked;
    return out + ".json";
  };
  Status st = window.ExportChosen(choose);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(asked, 0) << "the file dialog opened before saying that steps are pending";
  EXPECT_TRUE(window.state_text().contains("The task is not exported")) << window.state_text().toStdString();
  EXPECT_TRUE(window.state_text().contains("pending")) << window.state_text().toStdString();
  EXPECT_FALSE(window.last_error().isEmpty());

  // The review changes: the refusal was about the review as it was.
  ASSERT_TRUE(window.review_session()->ConfirmRemaining().ok());
  EXPECT_FALSE(window.state_text().contains("not exported")) << window.state_text().toStdString();
  EXPECT_TRUE(window.last_error().isEmpty()) << window.last_error().toStdString();

  st = window.ExportChosen(choose);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(fs::exists(out + ".json"));
  EXPECT_TRUE(fs::exists(out + ".txt"));
  EXPECT_TRUE(window.state_text().contains("exported")) << window.state_text().toStdString();
  EXPECT_FALSE(window.state_text().contains("not exported")) << window.state_text().toStdString();

  // A refusal after a success, then a success again: never the stale one.
  ASSERT_TRUE(window.review_session()->Undo().ok());
  EXPECT_FALSE(window.ExportChosen(choose).ok());
  EXPECT_TRUE(window.state_text().contains("not exported"));
  ASSERT_TRUE(window.review_session()->Redo().ok());
  ASSERT_TRUE(window.ExportChosen(choose).ok());
  EXPECT_FALSE(window.state_text().contains("not exported")) << window.state_text().toStdString();
}
}  // namespace
}  // namespace heed::ui
