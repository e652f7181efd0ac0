// Not Google Benchmark: the teaching station's UI frame time while the
// default demonstration is processed live (issue 10). A MainWindow on the
// offscreen platform processes the scenario on its runner's worker; every
// 33 ms (the transport's clock) the UI thread takes the new frames, shows
// the newest in every view and repaints the whole window synchronously.
// Prints the time of each such UI update (median, 95th percentile, max),
// the processing rate and the memory the kept frames take.
// Each update is timed in wall time and in the UI thread's CPU time: on a
// shared, loaded machine the wall time mostly measures waiting for a core.
// The UI thread's CPU time over the whole run is printed too: with what it
// does between the updates (the plot's redraw at its event loop turn, the
// transport's own clock, the status line), per update.
//   window_bench [SCENARIO] [--size WxH] [--last-frame N]
// The update is a function of its own for a profiler to be pointed at, e.g.
//   valgrind --tool=callgrind --toggle-collect='*UiUpdate*' window_bench --last-frame 60
#include <time.h>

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

namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

// One UI update: the new frames taken, the newest shown in every view and
// the whole window repainted now (what a display would cost: Qt draws
// again every widget that changed since). False before the first frame.
[[gnu::noinline]] bool UiUpdate(heed::ui::MainWindow* window) {
  window->PullFrames();
  const int newest = window->transport()->newest();
  if (newest < 0) return false;
  window->ShowFrame(newest);
  window->repaint();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  std::string scenario = std::string(HEED_SOURCE_DIR) + "/resources/scenarios/task1-example.json";
  int width = 1600, height = 900;
  int last_frame = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &width, &height);
    } else if (a == "--last-frame" && i + 1 < argc) {
      last_frame = std::atoi(argv[++i]);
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
  std::vector<double> update_cpu_ms;
  QElapsedTimer wall;
  QTimer tick;
  tick.setInterval(33);
  QObject::connect(&tick, &QTimer::timeout, [&] {
    QElapsedTimer t;
    t.start();
    const double cpu0 = ThreadCpuMs();
    if (!UiUpdate(&window)) return;
    update_ms.push_back(t.nsecsElapsed() / 1e6);
    update_cpu_ms.push_back(ThreadCpuMs() - cpu0);
  });
  QObject::connect(&window, &heed::ui::MainWindow::RunEnded, &app, [&] { app.quit(); });
  wall.start();
  const double run_cpu0 = ThreadCpuMs();
  window.OpenSource(scenario, last_frame);
  tick.start();
  app.exec();
  const double wall_s = wall.elapsed() / 1000.0;
  const double run_cpu_ms = ThreadCpuMs() - run_cpu0;
  if (!window.last_error().isEmpty()) {
    std::fprintf(stderr, "window_bench: %s\n", window.last_error().toStdString().c_str());
    return 1;
  }
  std::sort(update_ms.begin(), update_ms.end());
  std::sort(update_cpu_ms.begin(), update_cpu_ms.end());
  const auto pick = [](const std::vector<double>& v, double q) {
    return v.empty() ? 0.0 : v[static_cast<size_t>(q * (v.size() - 1))];
  };
  const auto at = [&](double q) { return pick(update_ms, q); };
  const int frames = window.runner()->frame_count();
  std::printf("scenario %s, window %dx%d\n", scenario.c_str(), width, height);
  std::printf("frames processed %d in %.1f s (%.1f frames/s)\n", frames, wall_s, frames / wall_s);
  std::printf("UI updates %zu: median %.1f ms, p95 %.1f ms, max %.1f ms\n", update_ms.size(), at(0.5),
              at(0.95), at(1.0));
  std::printf("UI thread CPU per update: median %.1f ms, p95 %.1f ms, max %.1f ms\n",
              pick(update_cpu_ms, 0.5), pick(update_cpu_ms, 0.95), pick(update_cpu_ms, 1.0));
  std::printf("UI thread CPU over the run: %.2f s, %.1f ms per update\n", run_cpu_ms / 1000.0,
              run_cpu_ms / std::max<size_t>(update_ms.size(), 1));
  std::printf("kept frames take %.1f MB (%.1f KB per frame)\n", window.runner()->memory_bytes() / 1048576.0,
              window.runner()->memory_bytes() / 1024.0 / std::max(frames, 1));
  return 0;
}
