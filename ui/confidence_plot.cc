#include "ui/confidence_plot.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <qcustomplot.h>
#include <QEvent>
#include <QTimer>
#include <QVBoxLayout>

namespace heed::ui {

namespace {

// Tableau 10: distinct at a glance, and none of them the cursor's grey.
const QColor kPalette[] = {QColor(31, 119, 180),  QColor(255, 127, 14),  QColor(44, 160, 44),
                           QColor(214, 39, 40),   QColor(148, 103, 189), QColor(140, 86, 75),
                           QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                           QColor(23, 190, 207)};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

QFont PlotFont(int pixel_size, bool bold = false) {
  QFont font = QApplication::font();
  font.setPixelSize(pixel_size);
  font.setBold(bold);
  return font;
}

}  // namespace

bool ConfidencePlotOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = "ConfidencePlotOptions: " + message;
    return false;
  };
  if (history_frames <= 0) return fail("history_frames must be positive");
  if (view_frames <= 0 || view_frames > history_frames)
    return fail("view_frames must be positive and at most history_frames");
  return true;
}

ConfidencePlot::ConfidencePlot(QWidget* parent, ConfidencePlotOptions options)
    : QWidget(parent), options_(options) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument(error);
  plot_ = new QCustomPlot(this);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);

  // Zoom and pan along time only: confidence keeps its own scale.
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeDrag(Qt::Horizontal);
  plot_->axisRect()->setRangeZoom(Qt::Horizontal);
  plot_->setNoAntialiasingOnDrag(true);
  plot_->xAxis->setLabel(tr("frame"));
  plot_->yAxis->setLabel(tr("confidence (eq. 2)"));
  for (QCPAxis* axis : {plot_->xAxis, plot_->yAxis}) {
    axis->setLabelFont(PlotFont(11));
    axis->setTickLabelFont(PlotFont(10));
  }
  plot_->yAxis->setRange(0, 20);
  plot_->xAxis->setRange(0, options_.view_frames);

  plot_->legend->setVisible(true);
  plot_->legend->setFont(PlotFont(10));
  plot_->legend->setBrush(QColor(255, 255, 255, 215));
  plot_->legend->setBorderPen(QPen(QColor(200, 200, 200)));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setWrap(4);
  plot_->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);

  provisional_span_ = new QCPItemRect(plot_);
  provisional_span_->setLayer("grid");
  provisional_span_->setPen(Qt::NoPen);
  provisional_span_->setBrush(QColor(255, 193, 7, 45));
  provisional_span_->setVisible(false);
  auto* caption = new QCPItemText(plot_);
  caption->setText(tr("provisional"));
  caption->setFont(PlotFont(10));
  caption->setColor(QColor(150, 110, 0));
  // In the span's top right corner: action labels sit over their peaks.
  caption->setPositionAlignment(Qt::AlignTop | Qt::AlignRight);
  caption->setVisible(false);
  provisional_caption_ = caption;

  auto marks = [this](QCPScatterStyle::ScatterShape shape, const QPen& pen, const QBrush& brush,
                      double size) {
    QCPGraph* g = plot_->addGraph();
    g->setLineStyle(QCPGraph::lsNone);
    g->setScatterStyle(QCPScatterStyle(shape, pen, brush, size));
    g->removeFromLegend();
    g->setLayer("overlay");
    return g;
  };
  confirmed_marks_ = marks(QCPScatterStyle::ssCircle, QPen(Qt::black, 1.5), QBrush(Qt::black), 8);
  provisional_marks_ = marks(QCPScatterStyle::ssCircle, QPen(Qt::black, 1.5), QBrush(Qt::white), 9);
  implied_marks_ = marks(QCPScatterStyle::ssDiamond, QPen(QColor(106, 27, 154), 1.5), QBrush(Qt::white), 10);
  pending_marks_ = marks(QCPScatterStyle::ssCircle, QPen(QColor(150, 150, 150), 1.5), QBrush(Qt::white), 9);

  cursor_ = new QCPItemStraightLine(plot_);
  cursor_->setPen(QPen(QColor(40, 40, 40, 200), 1.5, Qt::DashLine));
  cursor_->setVisible(false);

  // Any zoom or pan by the teacher stops following the newest frame; a
  // double click resumes it.
  connect(plot_, &QCustomPlot::mousePress, this, [this] { following_ = false; });
  connect(plot_, &QCustomPlot::mouseWheel, this, [this] { following_ = false; });
  connect(plot_, &QCustomPlot::mouseDoubleClick, this, [this] { Follow(); });
  plot_->installEventFilter(this);
  setToolTip(tr("Wheel: zoom in time; drag: pan; double click: follow the newest frame"));
}

ConfidencePlot::~ConfidencePlot() = default;

int ConfidencePlot::first_frame() const { return frames_.empty() ? -1 : first_; }

int ConfidencePlot::last_frame() const {
  return frames_.empty() ? -1 : first_ + static_cast<int>(frames_.size()) - 1;
}

double ConfidencePlot::ValueAt(const std::string& model, int frame) const {
  if (frames_.empty() || frame < first_ || frame > last_frame()) return 0;
  const auto& values = frames_[frame - first_].confidence;
  const auto it = values.find(model);
  return it == values.end() ? 0 : it->second;
}

std::vector<std::string> ConfidencePlot::LegendModels() const {
  std::vector<std::string> models;
  for (const auto& [name, graph] : graphs_) models.push_back(name);
  return models;
}

void ConfidencePlot::Put(int frame, const std::map<std::string, double>& confidence, bool confirmed) {
  if (frame < 0) return;
  if (frames_.empty()) first_ = frame;
  if (frame < first_) return;  // older than the history kept
  while (first_ + static_cast<int>(frames_.size()) <= frame) frames_.emplace_back();
  FrameValues& values = frames_[frame - first_];
  if (values.confirmed && !confirmed) return;  // the lagged decision stands
  values.confidence.clear();
  for (const auto& [name, value] : confidence) {
    if (value != 0) values.confidence.emplace(name, value);
  }
  values.confirmed = confirmed;
  if (confirmed) last_confirmed_ = std::max(last_confirmed_, frame);
  while (static_cast<int>(frames_.size()) > options_.history_frames) {
    frames_.pop_front();
    ++first_;
  }
}

void ConfidencePlot::AddFrame(const FrameResult& frame) {
  if (frame.live.frame >= 0) Put(frame.live.frame, frame.live.confidence, false);
  if (frame.hammer.frame >= 0) Put(frame.hammer.frame, frame.hammer.confidence, true);
  ScheduleFlush();
}

void ConfidencePlot::SetActions(const std::vector<LiveAction>& actions) {
  actions_ = actions;
  ScheduleFlush();
}

void ConfidencePlot::SetCursorFrame(int frame) {
  cursor_frame_ = frame;
  cursor_->setVisible(frame >= 0);
  if (frame >= 0) {
    cursor_->point1->setCoords(frame, 0);
    cursor_->point2->setCoords(frame, 1);
    const QCPRange range = plot_->xAxis->range();
    const bool newest = frame >= last_frame();
    if (!range.contains(frame) && !(following_ && newest)) {
      // A seek outside the view (the review list, a scrub): show it.
      following_ = false;
      plot_->xAxis->setRange(frame - range.size() / 2, frame + range.size() / 2);
    }
  }
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void ConfidencePlot::Follow() {
  following_ = true;
  ScheduleFlush();
}

void ConfidencePlot::Clear() {
  frames_.clear();
  first_ = 0;
  last_confirmed_ = -1;
  actions_.clear();
  for (const auto& [name, graph] : graphs_) plot_->removeGraph(graph);
  graphs_.clear();
  colors_.clear();
  cursor_frame_ = -1;
  cursor_->setVisible(false);
  following_ = true;
  ScheduleFlush();
}

void ConfidencePlot::ScheduleFlush() {
  dirty_ = true;
  if (flush_scheduled_) return;
  flush_scheduled_ = true;
  // One redraw per event loop turn, however many frames arrived in it.
  QTimer::singleShot(0, this, [this] {
    if (flush_scheduled_) Flush();
  });
}

void ConfidencePlot::Flush() {
  flush_scheduled_ = false;
  if (dirty_) Rebuild();
  plot_->replot();
}

bool ConfidencePlot::eventFilter(QObject* watched, QEvent* event) {
  // A grab() or render() (headless screenshots) paints without an event
  // loop turn: bring the buffers up to date first. replot's queued refresh
  // only redraws the buffers here; this paint then shows them.
  if (watched == plot_ && event->type() == QEvent::Paint && dirty_) {
    Rebuild();
    plot_->replot(QCustomPlot::rpQueuedRefresh);
  }
  return QWidget::eventFilter(watched, event);
}

QColor ConfidencePlot::ColorOf(const std::string& model) {
  auto it = colors_.find(model);
  if (it == colors_.end()) {
    // By first appearance, so a model keeps its colour as others come and go.
    it = colors_.emplace(model, kPalette[colors_.size() % kPaletteSize]).first;
  }
  return it->second;
}

void ConfidencePlot::Rebuild() {
  dirty_ = false;
  // The models with a non-zero confidence somewhere in the history: only
  // they get a line and a legend entry.
  std::set<std::string> models;
  double top = 0;
  for (const auto& values : frames_) {
    for (const auto& [name, value] : values.confidence) {
      models.insert(name);
      top = std::max(top, value);
    }
  }
  for (auto it = graphs_.begin(); it != graphs_.end();) {
    if (models.count(it->first) == 0) {
      plot_->removeGraph(it->second);
      it = graphs_.erase(it);
    } else {
      ++it;
    }
  }
  const int n = static_cast<int>(frames_.size());
  for (const std::string& name : models) {
    QCPGraph*& graph = graphs_[name];
    if (graph == nullptr) {
      graph = plot_->addGraph();
      graph->setName(QString::fromStdString(name));
      graph->setPen(QPen(ColorOf(name), 1.0));
    }
    // Zeros only where a run of zeros starts or ends: the line is the same
    // and the long flat stretches between actions cost nothing to draw.
    QVector<double> keys, values;
    auto value = [&](int i) { return ValueAt(name, first_ + i); };
    double previous = 0;
    for (int i = 0; i < n; ++i) {
      const double v = value(i);
      const double next = i + 1 < n ? value(i + 1) : 0;
      if (v != 0 || previous != 0 || next != 0 || i == 0 || i == n - 1) {
        keys.push_back(first_ + i);
        values.push_back(v);
      }
      previous = v;
    }
    graph->setData(keys, values, true);
  }

  const double y_max = std::max(20.0, top * 1.18);
  plot_->yAxis->setRange(0, y_max);
  if (following_ && n > 0) {
    const int last = last_frame();
    const double lo = std::max<double>(first_, last - options_.view_frames);
    plot_->xAxis->setRange(lo, std::max(lo + 30, last + 0.03 * options_.view_frames));
  }
  const bool provisional = n > 0 && last_frame() > last_confirmed_;
  provisional_span_->setVisible(provisional);
  provisional_caption_->setVisible(provisional);
  if (provisional) {
    const double x0 = std::max(first_, last_confirmed_ + 1);
    provisional_span_->topLeft->setCoords(x0, y_max);
    provisional_span_->bottomRight->setCoords(last_frame(), 0);
    static_cast<QCPItemText*>(provisional_caption_)->position->setCoords(last_frame(), y_max);
  }
  RebuildMarks();
}

void ConfidencePlot::RebuildMarks() {
  for (QCPAbstractItem* item : labels_) plot_->removeItem(item);
  labels_.clear();
  marks_.clear();
  if (frames_.empty()) {
    for (QCPGraph* g : {confirmed_marks_, provisional_marks_, implied_marks_, pending_marks_})
      g->data()->clear();
    return;
  }
  for (const LiveAction& live : actions_) {
    const RecognizedAction& a = live.action;
    ActionMark mark;
    mark.label = a.ToString();
    mark.status = live.status;
    mark.implied = a.implied;
    mark.pending = live.pending;
    if (a.implied) {
      // No model led it: it sits on the axis where it happened.
      mark.frame = 0.5 * (a.begin_frame + a.end_frame);
      mark.confidence = 0;
    } else {
      // At its model's peak within the action's frames (Fig. 5 labels each
      // recognised action at its peak).
      double best = 0;
      int best_frame = -1;
      for (int f = std::max(a.begin_frame, first_); f <= std::min(a.end_frame, last_frame()); ++f) {
        const double v = ValueAt(mark.label, f);
        if (v > best) {
          best = v;
          best_frame = f;
        }
      }
      if (best_frame >= 0) {
        mark.frame = best_frame;
        mark.confidence = best;
      } else {
        mark.frame = a.lead_frame;
        mark.confidence = a.peak_confidence;
      }
    }
    if (mark.frame < first_ || mark.frame > last_frame()) continue;  // outside the history kept
    marks_.push_back(mark);
  }

  QVector<double> xs[4], ys[4];
  QCPGraph* graphs[4] = {confirmed_marks_, provisional_marks_, implied_marks_, pending_marks_};
  const double line_px = 15;
  double previous_x_px = -1e9;
  int stagger = 0;
  for (const ActionMark& mark : marks_) {
    const int kind = mark.implied                                    ? 2
                     : mark.pending                                  ? 3
                     : mark.status == LiveActionStatus::kProvisional ? 1
                                                                     : 0;
    xs[kind].push_back(mark.frame);
    ys[kind].push_back(mark.confidence);
    QString text = QString::fromStdString(mark.label);
    if (mark.implied) text = tr("implied %1").arg(text);
    if (mark.pending) {
      text += tr(" (pending)");
    } else if (mark.status == LiveActionStatus::kProvisional) {
      text += " ?";
    }
    // Labels of actions close in time go up a line each, so they do not
    // cover one another.
    const double x_px = plot_->xAxis->coordToPixel(mark.frame);
    stagger = std::abs(x_px - previous_x_px) < 110 ? (stagger + 1) % 3 : 0;
    previous_x_px = x_px;
    // An invisible tracer holds the mark's place in plot coordinates; the
    // label hangs a fixed number of pixels above it, whatever the zoom.
    auto* anchor = new QCPItemTracer(plot_);
    anchor->setStyle(QCPItemTracer::tsNone);
    anchor->position->setCoords(mark.frame, mark.confidence);
    labels_.push_back(anchor);
    auto* label = new QCPItemText(plot_);
    label->setLayer("overlay");
    label->setClipToAxisRect(true);
    label->setText(text);
    label->setFont(PlotFont(10, kind == 0));
    const QColor color = mark.implied ? QColor(106, 27, 154)
                         : kind == 3  ? QColor(140, 140, 140)
                                      : ColorOf(mark.label).darker(130);
    label->setColor(color);
    label->setBrush(QColor(255, 255, 255, 200));
    label->setPadding(QMargins(2, 0, 2, 0));
    label->setPositionAlignment(Qt::AlignBottom | Qt::AlignHCenter);
    label->position->setParentAnchor(anchor->position);
    label->position->setCoords(0, -(7 + stagger * line_px));
    labels_.push_back(label);
  }
  for (int k = 0; k < 4; ++k) graphs[k]->setData(xs[k], ys[k]);
}

}  // namespace heed::ui
