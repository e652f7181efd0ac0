#include "app/gui_command.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <QApplication>
#include <QFont>
#include <QImage>
#include <QTimer>

#include "app/command.h"
#include "app/command_list.h"
#include "engine/session/session.h"
#include "engine/task/review_folder.h"
#include "ui/transport.h"

namespace heed::app {
namespace {

void PrintGuiHelp() {
  std::printf(
      "usage: heed gui [SOURCE] [--review DIR] [--reviews-root DIR] [--scenario FILE]\n"
      "                [--session DIR] [--sessions-dir DIR] [--no-record]\n"
      "                [--calibration L.yaml,R.yaml --layout desk.json]\n"
      "                [--end-when-still S] [--max-behind S] [--screenshot-after N OUT.png]\n\n"
      "The teaching station: both camera views with their overlays, the TRV bars,\n"
      "the confidence plot, the task review and the parameters. SOURCE is processed\n"
      "live from its pixels (default: the built-in demonstration,\n"
      "%s). SOURCE is anything 'heed recognize'\n"
      "takes, or a review folder. Each demonstration processed gets a review folder\n"
      "under --reviews-root (default ~/.local/share/heed/reviews) where every edit is\n"
      "written as it is made; '--review DIR' reopens one with every edit.\n"
      "Each demonstration processed is also recorded into a session folder\n"
      "(docs/session-format.md) under --sessions-dir (default\n"
      "$XDG_DATA_HOME/heed/sessions, i.e. ~/.local/share/heed/sessions), named in\n"
      "the status bar and on stderr, with the review's edits in its edit log;\n"
      "--no-record turns that off. '--session DIR' (or a session folder as\n"
      "SOURCE) reopens a session: its stored frames, its task and its edit log.\n"
      "With live cameras, F5 ends a demonstration and starts the next;\n"
      "--end-when-still S also ends one once the desk has been still for S seconds\n"
      "after the last set-down (default 0: off). Every camera frame is processed in\n"
      "order; when processing falls --max-behind S seconds behind the cameras\n"
      "(default 10), the demonstration ends there and its queued frames are processed.\n"
      "--screenshot-after N OUT.png processes up to frame N, writes the window to\n"
      "OUT.png and quits (the Xvfb test of the real window).\n"
      "Needs a display; without one, use 'heed render'.\n",
      DefaultScenarioPath().c_str());
}

}  // namespace

bool HaveDisplay() {
  const auto set = [](const char* name) {
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0';
  };
  if (set("QT_QPA_PLATFORM")) {
    const std::string platform = std::getenv("QT_QPA_PLATFORM");
    if (platform.rfind("offscreen", 0) == 0 || platform.rfind("minimal", 0) == 0 ||
        platform.rfind("vnc", 0) == 0) {
      return true;
    }
  }
  return set("DISPLAY") || set("WAYLAND_DISPLAY");
}

ui::SpecOpener SourceSpecOpener(const SourceArguments& extra) {
  return [extra](const std::string& spec) -> ui::SourceOpener {
    SourceArguments args = extra;
    args.spec = spec;
    return [args](ui::RunnerSource* out) {
      // A path that is not there says so, before the source parser's
      // guesses about what else it might have been.
      std::error_code ec;
      if (args.spec.rfind("video:", 0) != 0 && args.spec.rfind("camera:", 0) != 0 &&
          !std::filesystem::exists(args.spec, ec)) {
        return Status::Error(args.spec + ": no such file or folder");
      }
      OpenedSource opened;
      bool usage_error = false;
      const Status status = OpenSource(args, &opened, &usage_error);
      if (!status.ok()) return status;
      out->source = std::move(opened.source);
      out->layout = opened.layout;
      out->name = opened.has_scenario ? opened.scenario.name : args.spec;
      return Status::Ok();
    };
  };
}

int RunGui(const std::vector<std::string>& args) {
  SourceArguments source;
  source.spec = DefaultScenarioPath();
  std::string review_dir;
  std::string reviews_root;
  std::string session_dir;
  std::string sessions_root;
  bool record = true;
  double end_when_still_s = 0;
  double max_behind_s = 10;
  int screenshot_frame = -1;
  std::string screenshot_path;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      PrintGuiHelp();
      return 0;
    } else if (a == "--review" && has_value) {
      review_dir = args[++i];
    } else if (a == "--reviews-root" && has_value) {
      reviews_root = args[++i];
    } else if (a == "--session" && has_value) {
      session_dir = args[++i];
    } else if (a == "--sessions-dir" && has_value) {
      sessions_root = args[++i];
    } else if (a == "--no-record") {
      record = false;
    } else if ((a == "--end-when-still" || a == "--max-behind") && has_value) {
      const std::string value = args[++i];
      char* end = nullptr;
      const double seconds = std::strtod(value.c_str(), &end);
      const bool still = a == "--end-when-still";
      if (end == value.c_str() || *end != '\0' || !(still ? seconds >= 0 : seconds > 0) || seconds > 600) {
        std::fprintf(stderr, "heed gui: %s: '%s' is not a number of seconds in %s\n", a.c_str(),
                     value.c_str(), still ? "[0, 600]" : "(0, 600]");
        return 2;
      }
      (still ? end_when_still_s : max_behind_s) = seconds;
    } else if (std::string* field = SourceOptionField(a, &source); field && has_value) {
      *field = args[++i];
    } else if (a == "--screenshot-after" && i + 2 < args.size()) {
      try {
        screenshot_frame = std::stoi(args[++i]);
      } catch (const std::exception&) {
        std::fprintf(stderr, "heed gui: --screenshot-after: '%s' is not a frame number\n", args[i].c_str());
        return 2;
      }
      screenshot_path = args[++i];
    } else if (!a.empty() && a[0] != '-') {
      source.spec = a;
    } else {
      std::fprintf(stderr, "heed gui: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (review_dir.empty() && ReviewFolder::IsReviewFolder(source.spec)) review_dir = source.spec;
  if (session_dir.empty() && IsSessionFolder(source.spec)) session_dir = source.spec;
  if (!session_dir.empty() && !review_dir.empty()) {
    std::fprintf(stderr, "heed gui: --session and --review exclude each other\n");
    return 2;
  }
  if (!HaveDisplay()) {
    std::fprintf(stderr,
                 "heed gui: no display ($DISPLAY and $WAYLAND_DISPLAY are not set). Run it on a desktop, "
                 "under xvfb-run, or render the window headless:\n"
                 "  heed render %s --frame N --out view.png\n",
                 !session_dir.empty() ? session_dir.c_str()
                 : review_dir.empty() ? source.spec.c_str()
                                      : ("--review " + review_dir).c_str());
    return 1;
  }

  int argc = 1;
  char name[] = "heed";
  char* argv[] = {name, nullptr};
  QApplication app(argc, argv);
  QApplication::setOrganizationName("heed");
  QApplication::setApplicationName("teaching-station");
  // The same font everywhere, so the desktop looks like the screenshots.
  QApplication::setFont(QFont("DejaVu Sans", 9));

  ui::MainWindowOptions options;
  options.reviews_root = reviews_root;
  options.use_settings = screenshot_path.empty();
  // The screenshot run reports errors on stderr instead of a box no one
  // will click.
  options.message_boxes = screenshot_path.empty();
  // The screenshot run (a test) records nothing.
  options.record_sessions = record && screenshot_path.empty();
  options.sessions_root = sessions_root;
  options.end_when_still_s = end_when_still_s;
  options.max_behind_s = max_behind_s;
  ui::MainWindow window(options);
  window.SetSpecOpener(SourceSpecOpener(source));
  int exit_code = 0;
  if (!screenshot_path.empty()) {
    // Process up to the frame, show it, capture the real window, quit.
    QObject::connect(&window, &ui::MainWindow::RunEnded, &app, [&] {
      window.PullFrames();
      window.transport()->SetPlaying(false);
      window.transport()->Seek(screenshot_frame);
      window.ShowFrame(screenshot_frame);
      QTimer::singleShot(300, &app, [&] {
        const QImage shot = window.grab().toImage();
        if (!window.last_error().isEmpty()) {
          std::fprintf(stderr, "heed gui: %s\n", window.last_error().toStdString().c_str());
          exit_code = 1;
        } else if (shot.isNull() || !shot.save(QString::fromStdString(screenshot_path))) {
          std::fprintf(stderr, "heed gui: %s: cannot write the screenshot\n", screenshot_path.c_str());
          exit_code = 1;
        } else {
          std::printf("wrote %s (%dx%d)\n", screenshot_path.c_str(), shot.width(), shot.height());
        }
        app.quit();
      });
    });
  }
  window.show();
  const int last = screenshot_path.empty() ? -1 : screenshot_frame;
  if (!session_dir.empty()) {
    window.OpenSession(session_dir, last);
  } else if (!review_dir.empty()) {
    window.OpenReview(review_dir, last);
  } else {
    window.OpenSource(source.spec, last);
  }
  const int rc = app.exec();
  return exit_code != 0 ? exit_code : rc;
}

}  // namespace heed::app
