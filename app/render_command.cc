#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <QApplication>
#include <QBuffer>
#include <QByteArray>
#include <QFont>
#include <QImage>

#include "app/command.h"
#include "app/command_list.h"
#include "app/gui_command.h"
#include "engine/core/atomic_file.h"
#include "ui/review_panel.h"

namespace heed::app {
namespace {

void PrintRenderHelp() {
  std::printf(
      "usage: heed render [SOURCE] --frame N --out VIEW.png [--size WxH] [--review DIR]\n"
      "                   [--reviews-root DIR] [--scenario FILE]\n"
      "                   [--calibration L.yaml,R.yaml --layout desk.json]\n\n"
      "Renders the whole teaching-station window at frame N with no display at all\n"
      "(Qt's offscreen platform; the camera images come from the engine's EGL\n"
      "context): SOURCE (default %s) is processed\n"
      "up to frame N and the window grabbed into VIEW.png (default size 1600x900).\n"
      "--frame -1 processes the whole demonstration and shows its last frame with\n"
      "the recognised task (its review folder goes under --reviews-root).\n"
      "--review DIR shows a review folder with every edit made in it.\n",
      DefaultScenarioPath().c_str());
}

}  // namespace

int RunRender(const std::vector<std::string>& args) {
  SourceArguments source;
  source.spec = DefaultScenarioPath();
  ui::RenderRequest request;
  std::string out;
  bool have_frame = false;
  // Hidden, for the SIGKILL test: confirm the first K steps through the
  // review panel (each journalled), say so, then wait to be killed.
  int test_confirm = 0;
  bool test_hang = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      PrintRenderHelp();
      return 0;
    } else if (a == "--frame" && has_value) {
      try {
        request.frame = std::stoi(args[++i]);
        have_frame = true;
      } catch (const std::exception&) {
        std::fprintf(stderr, "heed render: --frame: '%s' is not a frame number\n", args[i].c_str());
        return 2;
      }
    } else if (a == "--out" && has_value) {
      out = args[++i];
    } else if (a == "--size" && has_value) {
      const std::string& s = args[++i];
      int w = 0, h = 0;
      char tail = 0;
      if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2) {
        std::fprintf(stderr, "heed render: --size: '%s' is not WIDTHxHEIGHT (e.g. 1600x900)\n", s.c_str());
        return 2;
      }
      request.size = QSize(w, h);
    } else if (a == "--review" && has_value) {
      request.review_dir = args[++i];
    } else if (a == "--reviews-root" && has_value) {
      request.reviews_root = args[++i];
    } else if (std::string* field = SourceOptionField(a, &source); field && has_value) {
      *field = args[++i];
    } else if (a == "--test-confirm" && has_value) {
      test_confirm = std::atoi(args[++i].c_str());
    } else if (a == "--test-hang") {
      test_hang = true;
    } else if (!a.empty() && a[0] != '-') {
      source.spec = a;
    } else {
      std::fprintf(stderr, "heed render: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (!have_frame || out.empty()) {
    std::fprintf(stderr, "heed render: give --frame N and --out VIEW.png (see --help)\n");
    return 2;
  }
  request.spec = source.spec;
  request.opener = SourceSpecOpener(source);
  std::string why;
  if (!request.Check(&why)) {
    std::fprintf(stderr, "heed render: %s\n", why.c_str());
    return 2;
  }
  if (test_confirm > 0 || test_hang) {
    request.before_grab = [test_confirm, test_hang](ui::MainWindow* window) {
      ui::ReviewPanel* review = window->review_panel();
      int done = 0;
      for (const auto& step : std::vector<TaskStep>(review->draft().steps())) {
        if (done == test_confirm) break;
        review->SelectStep(step.id);
        review->ConfirmSelected();
        ++done;
      }
      std::printf("test: confirmed %d steps\n", done);
      std::fflush(stdout);
      while (test_hang) std::this_thread::sleep_for(std::chrono::seconds(1));
    };
  }

  // Headless by construction: the offscreen platform, whatever the
  // environment says, and one explicit font so the image does not depend on
  // the machine's font configuration.
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  int argc = 1;
  char name[] = "heed";
  char* argv[] = {name, nullptr};
  QApplication app(argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  QImage image;
  const Status rendered = ui::RenderMainWindow(request, &image);
  if (!rendered.ok()) {
    std::fprintf(stderr, "heed render: %s\n", rendered.message().c_str());
    return 1;
  }
  // Encoded in memory and written atomically: a killed render leaves no
  // half-written PNG behind.
  QByteArray png;
  QBuffer buffer(&png);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) {
    std::fprintf(stderr, "heed render: %s: cannot encode the image\n", out.c_str());
    return 1;
  }
  const Status written = WriteFileAtomically(out, std::string(png.constData(), png.size()));
  if (!written.ok()) {
    std::fprintf(stderr, "heed render: %s\n", written.message().c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d, frame %d)\n", out.c_str(), image.width(), image.height(), request.frame);
  return 0;
}

}  // namespace heed::app
