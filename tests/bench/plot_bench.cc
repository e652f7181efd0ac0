// Redraw cost of the confidence plot's candidate libraries (issue 10, "The
// confidence plot"): 30 series x 1,000 points, the window sliding by one frame
// per redraw as it does while a demonstration plays at 30 frames a second,
// drawn offscreen into a QImage. Reports ms per redraw (data update + paint),
// median and 95th percentile, for QtCharts and, when they were found at
// configure time, Qwt and QCustomPlot; then the product's ConfidencePlot
// (QCustomPlot) fed the same values frame by frame. docs/plotting.md holds the figures and
// the choice. A benchmark, not a test: nothing here asserts a time.
//
//   QT_QPA_PLATFORM=offscreen plot_bench [--redraws N] [--series S] [--points P]
//                                        [--width W] [--height H] [--save DIR]
//                                        [--only NAME-PART]

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <QApplication>
#include <QFont>
#include <QImage>
#include <QPainter>
#include <QPointF>
#include <QVector>
#include <QWidget>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#ifdef HEED_BENCH_HAVE_UI
#include "ui/confidence_plot.h"
#endif
#ifdef HEED_BENCH_HAVE_QWT
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#endif
#ifdef HEED_BENCH_HAVE_QCUSTOMPLOT
#include <qcustomplot.h>
#endif

namespace {

struct BenchOptions {
  int series = 30;
  int points = 1000;
  int redraws = 300;
  int warmup = 20;
  int width = 1200;
  int height = 400;
  // When set, each library's last redraw is written here as <name>.png, to
  // check by eye that every candidate drew the same curves.
  std::string save_dir;
  // When set, only the candidates whose name contains it run.
  std::string only;
};

// Fig. 5-like curves: each model's confidence rises in a few bursts and
// falls back to 0 between them. Precomputed for points + redraws + warmup
// frames so every library draws exactly the same values.
std::vector<std::vector<double>> MakeCurves(const BenchOptions& o) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = o.points + o.redraws + o.warmup;
  std::vector<std::vector<double>> curves(o.series, std::vector<double>(n, 0.0));
  for (int s = 0; s < o.series; ++s) {
    double c = 0;
    bool rising = false;
    for (int i = 0; i < n; ++i) {
      if (u(rng) < 0.01) rising = !rising;
      c = rising ? std::min(100.0, c + 2.0 * u(rng)) : std::max(0.0, c - 1.5 * u(rng));
      curves[s][i] = c < 10 ? 0 : c;  // eq. (2): under epsilon reads as 0
    }
  }
  return curves;
}

// One library's plot: Show(first) puts frames [first, first + points) of
// every curve in and repaints into `image`.
class Candidate {
 public:
  virtual ~Candidate() = default;
  virtual const char* name() const = 0;
  virtual QWidget* widget() = 0;
  virtual void SetWindow(int first) = 0;
};

class QtChartsCandidate : public Candidate {
 public:
  QtChartsCandidate(const BenchOptions& o, const std::vector<std::vector<double>>& curves, bool aa)
      : o_(o), curves_(curves) {
    chart_ = new QtCharts::QChart();
    chart_->legend()->hide();
    chart_->setAnimationOptions(QtCharts::QChart::NoAnimation);
    x_ = new QtCharts::QValueAxis();
    y_ = new QtCharts::QValueAxis();
    y_->setRange(0, 100);
    chart_->addAxis(x_, Qt::AlignBottom);
    chart_->addAxis(y_, Qt::AlignLeft);
    for (int s = 0; s < o.series; ++s) {
      auto* line = new QtCharts::QLineSeries();
      chart_->addSeries(line);
      line->attachAxis(x_);
      line->attachAxis(y_);
      series_.push_back(line);
    }
    view_ = std::make_unique<QtCharts::QChartView>(chart_);
    view_->setRenderHint(QPainter::Antialiasing, aa);
    view_->resize(o.width, o.height);
    name_ = aa ? "QtCharts (antialiased)" : "QtCharts";
  }
  const char* name() const override { return name_; }
  QWidget* widget() override { return view_.get(); }
  void SetWindow(int first) override {
    QVector<QPointF> pts(o_.points);
    for (int s = 0; s < o_.series; ++s) {
      for (int i = 0; i < o_.points; ++i) pts[i] = QPointF(first + i, curves_[s][first + i]);
      // replace() is QtCharts' bulk path (one signal, not one per point).
      series_[s]->replace(pts);
    }
    x_->setRange(first, first + o_.points - 1);
  }

 private:
  const BenchOptions& o_;
  const std::vector<std::vector<double>>& curves_;
  QtCharts::QChart* chart_ = nullptr;
  QtCharts::QValueAxis* x_ = nullptr;
  QtCharts::QValueAxis* y_ = nullptr;
  std::vector<QtCharts::QLineSeries*> series_;
  std::unique_ptr<QtCharts::QChartView> view_;
  const char* name_;
};

#ifdef HEED_BENCH_HAVE_QWT
class QwtCandidate : public Candidate {
 public:
  QwtCandidate(const BenchOptions& o, const std::vector<std::vector<double>>& curves, bool aa)
      : o_(o), curves_(curves), x_(o.points), y_(o.points) {
    plot_ = std::make_unique<QwtPlot>();
    plot_->setAutoReplot(false);
    plot_->setAxisScale(QwtPlot::yLeft, 0, 100);
    for (int s = 0; s < o.series; ++s) {
      auto* curve = new QwtPlotCurve();
      curve->setRenderHint(QwtPlotItem::RenderAntialiased, aa);
      curve->attach(plot_.get());
      curves_qwt_.push_back(curve);
    }
    plot_->resize(o.width, o.height);
    name_ = aa ? "Qwt (antialiased)" : "Qwt";
  }
  const char* name() const override { return name_; }
  QWidget* widget() override { return plot_.get(); }
  void SetWindow(int first) override {
    for (int s = 0; s < o_.series; ++s) {
      for (int i = 0; i < o_.points; ++i) {
        x_[i] = first + i;
        y_[i] = curves_[s][first + i];
      }
      curves_qwt_[s]->setSamples(x_, y_);
    }
    plot_->setAxisScale(QwtPlot::xBottom, first, first + o_.points - 1);
    plot_->replot();
  }

 private:
  const BenchOptions& o_;
  const std::vector<std::vector<double>>& curves_;
  QVector<double> x_, y_;
  std::unique_ptr<QwtPlot> plot_;
  std::vector<QwtPlotCurve*> curves_qwt_;
  const char* name_;
};
#endif

#ifdef HEED_BENCH_HAVE_QCUSTOMPLOT
class QCustomPlotCandidate : public Candidate {
 public:
  QCustomPlotCandidate(const BenchOptions& o, const std::vector<std::vector<double>>& curves, bool aa)
      : o_(o), curves_(curves), x_(o.points), y_(o.points) {
    plot_ = std::make_unique<QCustomPlot>();
    plot_->setNotAntialiasedElements(QCP::aeAll);
    if (aa) plot_->setAntialiasedElements(QCP::aePlottables);
    plot_->yAxis->setRange(0, 100);
    for (int s = 0; s < o.series; ++s) plot_->addGraph();
    plot_->resize(o.width, o.height);
    name_ = aa ? "QCustomPlot (antialiased)" : "QCustomPlot";
  }
  const char* name() const override { return name_; }
  QWidget* widget() override { return plot_.get(); }
  void SetWindow(int first) override {
    for (int s = 0; s < o_.series; ++s) {
      for (int i = 0; i < o_.points; ++i) {
        x_[i] = first + i;
        y_[i] = curves_[s][first + i];
      }
      plot_->graph(s)->setData(x_, y_, /*alreadySorted=*/true);
    }
    plot_->xAxis->setRange(first, first + o_.points - 1);
    // Lays the plot out and paints it into the widget's buffer.
    plot_->replot(QCustomPlot::rpImmediateRefresh);
  }

 private:
  const BenchOptions& o_;
  const std::vector<std::vector<double>>& curves_;
  QVector<double> x_, y_;
  std::unique_ptr<QCustomPlot> plot_;
  const char* name_;
};
#endif

#ifdef HEED_BENCH_HAVE_UI
// The product's widget on the same data: one FrameResult per redraw (its
// live confidences of 30 models), history bounded to the points shown, so
// the window slides as in the library candidates; includes the widget's own
// bookkeeping (legend, zero-run thinning, provisional span).
class HeedPlotCandidate : public Candidate {
 public:
  HeedPlotCandidate(const BenchOptions& o, const std::vector<std::vector<double>>& curves)
      : o_(o), curves_(curves), plot_(nullptr, Options(o)) {
    plot_.resize(o.width, o.height);
    for (int i = 0; i < o.points - 1; ++i) plot_.AddFrame(FrameAt(i));
  }
  const char* name() const override { return "heed::ui::ConfidencePlot"; }
  QWidget* widget() override { return &plot_; }
  void SetWindow(int first) override {
    plot_.AddFrame(FrameAt(first + o_.points - 1));
    plot_.Flush();
  }

 private:
  static heed::ui::ConfidencePlotOptions Options(const BenchOptions& o) {
    heed::ui::ConfidencePlotOptions options;
    options.history_frames = o.points;
    options.view_frames = o.points;
    return options;
  }
  heed::FrameResult FrameAt(int i) const {
    heed::FrameResult f;
    f.frame = i;
    f.live.frame = i;
    for (int s = 0; s < o_.series; ++s) f.live.confidence["model" + std::to_string(s)] = curves_[s][i];
    return f;
  }
  const BenchOptions& o_;
  const std::vector<std::vector<double>>& curves_;
  heed::ui::ConfidencePlot plot_;
};
#endif

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::lround(p * (v.size() - 1)));
  return v[i];
}

void Run(Candidate* c, const BenchOptions& o) {
  QImage image(o.width, o.height, QImage::Format_ARGB32_Premultiplied);
  c->widget()->setAttribute(Qt::WA_DontShowOnScreen);
  c->widget()->show();
  std::vector<double> ms;
  for (int r = 0; r < o.warmup + o.redraws; ++r) {
    const auto start = std::chrono::steady_clock::now();
    c->SetWindow(r);
    image.fill(Qt::white);
    QPainter painter(&image);
    c->widget()->render(&painter);
    painter.end();
    const auto end = std::chrono::steady_clock::now();
    if (r >= o.warmup) ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
  }
  c->widget()->hide();
  if (!o.save_dir.empty()) {
    std::string file = c->name();
    std::replace_if(
        file.begin(), file.end(), [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
    image.save(QString::fromStdString(o.save_dir + "/" + file + ".png"));
  }
  const double median = Percentile(ms, 0.5);
  const double p95 = Percentile(ms, 0.95);
  // At 30 redraws a second each may take 33.3 ms of one core.
  std::printf("%-28s %9.2f %9.2f %9.0f%%\n", c->name(), median, p95, 100.0 * median / (1000.0 / 30));
}

bool ParseInt(const char* text, int* out) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v <= 0 || v > 1000000) return false;
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--save" && i + 1 < argc) {
      o.save_dir = argv[++i];
      continue;
    }
    if (a == "--only" && i + 1 < argc) {
      o.only = argv[++i];
      continue;
    }
    int* target = a == "--redraws"  ? &o.redraws
                  : a == "--series" ? &o.series
                  : a == "--points" ? &o.points
                  : a == "--width"  ? &o.width
                  : a == "--height" ? &o.height
                                    : nullptr;
    if (target == nullptr || i + 1 >= argc || !ParseInt(argv[i + 1], target)) {
      std::fprintf(stderr, "plot_bench: bad argument '%s' (--redraws/--series/--points/--width/--height N)\n",
                   a.c_str());
      return 2;
    }
    ++i;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setFont(QFont("DejaVu Sans", 9));
  const auto curves = MakeCurves(o);
  std::printf("%d series x %d points, %dx%d px, %d redraws (window slides one frame per redraw)\n", o.series,
              o.points, o.width, o.height, o.redraws);
  std::printf("%-28s %9s %9s %10s\n", "library", "median ms", "p95 ms", "of 33 ms");
  std::vector<std::function<std::unique_ptr<Candidate>()>> makers;
  for (bool aa : {false, true}) {
    makers.push_back([&, aa] { return std::make_unique<QtChartsCandidate>(o, curves, aa); });
#ifdef HEED_BENCH_HAVE_QWT
    makers.push_back([&, aa] { return std::make_unique<QwtCandidate>(o, curves, aa); });
#endif
#ifdef HEED_BENCH_HAVE_QCUSTOMPLOT
    makers.push_back([&, aa] { return std::make_unique<QCustomPlotCandidate>(o, curves, aa); });
#endif
  }
#ifdef HEED_BENCH_HAVE_UI
  makers.push_back([&] { return std::make_unique<HeedPlotCandidate>(o, curves); });
#endif
  for (auto& make : makers) {
    auto c = make();
    if (!o.only.empty() && std::string(c->name()).find(o.only) == std::string::npos) continue;
    Run(c.get(), o);
  }
  return 0;
}
