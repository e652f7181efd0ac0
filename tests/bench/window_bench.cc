// Not Google Benchmark: the teaching station's UI frame time while the
// default demonstration is processed live (issue 10). A MainWindow on the
// offscreen platform processes the scenario on its runner's worker; every
// 33 ms (the transport's clock) the UI thread takes the new frames, shows
// the newest in every view and repaints the whole window synchronously.
// Prints the time of each such UI update (median, 95th percentile, max),
// the processing rate and the memory the kept frames take.
//   window_bench [SCENARIO] [--size WxH]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <QApplication>
#include <QElapsedTimer>
#include <QFont>
#include <QTimer>

#include "ui/main_window.h"
#include "ui/transport.h"

int main(int argc, char** argv) {
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  std::string scenario = std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json";
  int width = 1600, height = 900;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &width, &height);
    } else {
      scenario = a;
    }
  }
  int qt_argc = 1;
  QApplication app(qt_argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  heed::ui::MainWindowOptions options;
  options.use_settings = false;
  options.message_boxes = false;
  options.reviews_root = "/tmp/heed-window-bench-reviews";
  heed::ui::MainWindow window(options);
  window.resize(width, height);
  window.show();

  std::vector<double> update_ms;
  QElapsedTimer wall;
  QTimer tick;
  tick.setInterval(33);
  QObject::connect(&tick, &QTimer::timeout, [&] {
    QElapsedTimer t;
    t.start();
    window.PullFrames();
    const int newest = window.transport()->newest();
    if (newest < 0) return;
    window.ShowFrame(newest);
    window.repaint();  // the whole window, now: what a display would cost
    update_ms.push_back(t.nsecsElapsed() / 1e6);
  });
  QObject::connect(&window, &heed::ui::MainWindow::RunEnded, &app, [&] { app.quit(); });
  wall.start();
  window.OpenSource(scenario);
  tick.start();
  app.exec();
  const double wall_s = wall.elapsed() / 1000.0;
  if (!window.last_error().isEmpty()) {
    std::fprintf(stderr, "window_bench: %s\n", window.last_error().toStdString().c_str());
    return 1;
  }
  std::sort(update_ms.begin(), update_ms.end());
  const auto at = [&](double q) { return update_ms.empty() ? 0.0 : update_ms[static_cast<size_t>(q * (update_ms.size() - 1))]; };
  const int frames = window.runner()->frame_count();
  std::printf("scenario %s, window %dx%d\n", scenario.c_str(), width, height);
  std::printf("frames processed %d in %.1f s (%.1f frames/s)\n", frames, wall_s, frames / wall_s);
  std::printf("UI updates %zu: median %.1f ms, p95 %.1f ms, max %.1f ms\n", update_ms.size(), at(0.5), at(0.95),
              at(1.0));
  std::printf("kept frames take %.1f MB (%.1f KB per frame)\n", window.runner()->memory_bytes() / 1048576.0,
              window.runner()->memory_bytes() / 1024.0 / std::max(frames, 1));
  return 0;
}
