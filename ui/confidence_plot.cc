#include "ui/confidence_plot.h"

#include <algorithm>
#include <stdexcept>

#include <qcustomplot.h>
#include <QCheckBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QSettings>
#include <QTextDocument>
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

// The log axis's floor: confidences under it (the zeros between actions)
// are drawn on it. Eq. (2)'s confidences of a recognised action are well
// over its epsilon (10), so nothing readable lies under 1.
constexpr double kLogFloor = 1.0;

constexpr char kLogKey[] = "plot/log_scale";
constexpr char kLegendKey[] = "plot/legend";

double OverlapArea(const QRectF& a, const QRectF& b) {
  const QRectF i = a.intersected(b);
  return i.isValid() ? i.width() * i.height() : 0;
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
  log_scale_ = options_.log_scale;
  legend_shown_ = options_.show_legend;
  if (options_.use_settings) {
    QSettings settings;
    log_scale_ = settings.value(kLogKey, log_scale_).toBool();
    legend_shown_ = settings.value(kLegendKey, legend_shown_).toBool();
  }
  plot_ = new QCustomPlot(this);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  // The switches and the readout: a row above the plot, so they cover
  // nothing drawn.
  auto* header = new QHBoxLayout();
  header->setContentsMargins(6, 1, 6, 1);
  header->setSpacing(10);
  log_box_ = new QCheckBox(tr("log scale"), this);
  log_box_->setObjectName("PlotLogScale");
  log_box_->setChecked(log_scale_);
  log_box_->setToolTip(
      tr("Confidence on a logarithmic axis, so small and large models read side by side "
         "(remembered)"));
  legend_box_ = new QCheckBox(tr("legend"), this);
  legend_box_->setObjectName("PlotLegend");
  legend_box_->setChecked(legend_shown_);
  legend_box_->setToolTip(tr("Show the models' legend above the plot (remembered)"));
  readout_ = new QLabel(this);
  readout_->setObjectName("PlotReadout");
  readout_->setTextFormat(Qt::RichText);
  readout_->setToolTip(
      tr("Every model's confidence at the frame under the mouse (at the frame on screen when "
         "the mouse is elsewhere)"));
  readout_->setMinimumWidth(0);
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  header->addWidget(log_box_);
  header->addWidget(legend_box_);
  header->addWidget(readout_, 1);
  layout->addLayout(header);
  layout->addWidget(plot_, 1);
  connect(log_box_, &QCheckBox::toggled, this, &ConfidencePlot::SetLogScale);
  connect(legend_box_, &QCheckBox::toggled, this, &ConfidencePlot::SetLegendShown);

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

  // The legend in a row of the plot's layout above the axis rect, wrapped
  // into as many columns as the width holds: it never covers a curve or a
  // label.
  plot_->legend->setVisible(true);
  plot_->legend->setFont(PlotFont(10));
  plot_->legend->setBrush(Qt::NoBrush);
  plot_->legend->setBorderPen(Qt::NoPen);
  plot_->legend->setIconSize(16, 8);
  plot_->legend->setColumnSpacing(10);
  plot_->legend->setRowSpacing(0);
  plot_->legend->setMargins(QMargins(4, 0, 4, 0));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->axisRect()->insetLayout()->take(plot_->legend);
  plot_->axisRect()->insetLayout()->simplify();
  plot_->legend->setLayer("legend");
  if (legend_shown_) {
    plot_->plotLayout()->insertRow(0);
    plot_->plotLayout()->addElement(0, 0, plot_->legend);
    plot_->plotLayout()->setRowStretchFactor(0, 0.001);
  } else {
    plot_->legend->setVisible(false);
  }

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

  // Vertical lines from the axis rect's bottom to its top, whatever the
  // scale.
  auto vertical = [this](const QPen& pen) {
    auto* line = new QCPItemStraightLine(plot_);
    line->setPen(pen);
    line->setVisible(false);
    for (QCPItemPosition* p : {line->point1, line->point2}) {
      p->setTypeX(QCPItemPosition::ptPlotCoords);
      p->setTypeY(QCPItemPosition::ptAxisRectRatio);
      p->setAxisRect(plot_->axisRect());
    }
    return line;
  };
  cursor_ = vertical(QPen(QColor(40, 40, 40, 200), 1.5, Qt::DashLine));
  hover_line_ = vertical(QPen(QColor(120, 120, 120, 150), 1.0, Qt::DotLine));

  // The labels are placed once the layout is known, in every replot.
  connect(plot_, &QCustomPlot::afterLayout, this, &ConfidencePlot::LayoutPeakLabels);
  plot_->setMouseTracking(true);
  connect(plot_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* event) {
    const QRect area = plot_->axisRect()->rect();
    if (!area.contains(event->pos())) {
      SetHover(-1);
      return;
    }
    SetHover(static_cast<int>(std::lround(plot_->xAxis->pixelToCoord(event->pos().x()))));
  });

  // Any zoom or pan by the teacher stops following the newest frame; a
  // double click resumes it.
  connect(plot_, &QCustomPlot::mousePress, this, [this] { following_ = false; });
  connect(plot_, &QCustomPlot::mouseWheel, this, [this] { following_ = false; });
  connect(plot_, &QCustomPlot::mouseDoubleClick, this, [this] { Follow(); });
  plot_->installEventFilter(this);
  setToolTip(tr("Wheel: zoom in time; drag: pan; double click: follow the newest frame"));
  plot_->yAxis->setLabel(log_scale_ ? tr("confidence (eq. 2, log)") : tr("confidence (eq. 2)"));
  if (log_scale_) {
    plot_->yAxis->setScaleType(QCPAxis::stLogarithmic);
    plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  }
  UpdateReadout();
}

ConfidencePlot::~ConfidencePlot() = default;

int ConfidencePlot::first_frame() const { return frames_.empty() ? -1 : first_; }

int ConfidencePlot::last_frame() const {
  return frames_.empty() ? -1 : first_ + static_cast<int>(frames_.size()) - 1;
}

double ConfidencePlot::ValueAt(const std::string& model, int frame) const {
  if (frames_.empty() || frame < first_ || frame > last_frame()) return 0;
  const auto it = series_.find(model);
  return it == series_.end() ? 0 : it->second.values[frame - first_];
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
  while (first_ + static_cast<int>(frames_.size()) <= frame) {
    frames_.emplace_back();
    for (auto& [name, series] : series_) series.values.push_back(0);
  }
  const size_t index = static_cast<size_t>(frame - first_);
  FrameValues& values = frames_[index];
  if (values.confirmed && !confirmed) return;  // the lagged decision stands
  for (const auto& [name, value] : values.confidence) {
    Series& series = series_[name];
    series.values[index] = 0;
    --series.nonzero;
  }
  values.confidence.clear();
  for (const auto& [name, value] : confidence) {
    if (value == 0) continue;
    values.confidence.emplace(name, value);
    Series& series = series_[name];
    if (series.values.empty()) series.values.assign(frames_.size(), 0.0);
    series.values[index] = value;
    ++series.nonzero;
  }
  values.confirmed = confirmed;
  if (confirmed) last_confirmed_ = std::max(last_confirmed_, frame);
  while (static_cast<int>(frames_.size()) > options_.history_frames) {
    frames_.pop_front();
    for (auto& [name, series] : series_) {
      if (series.values.front() != 0) --series.nonzero;
      series.values.pop_front();
    }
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
    UpdateReadout();
    const QCPRange range = plot_->xAxis->range();
    const bool newest = frame >= last_frame();
    if (!range.contains(frame) && !(following_ && newest)) {
      // A seek outside the view (the review list, a scrub): show it.
      following_ = false;
      plot_->xAxis->setRange(frame - range.size() / 2, frame + range.size() / 2);
    }
  }
  ScheduleReplot();
}

void ConfidencePlot::Follow() {
  following_ = true;
  ScheduleFlush();
}

void ConfidencePlot::Clear() {
  frames_.clear();
  series_.clear();
  first_ = 0;
  last_confirmed_ = -1;
  actions_.clear();
  for (QCPAbstractItem* item : labels_) plot_->removeItem(item);
  labels_.clear();
  peak_labels_.clear();
  label_boxes_.clear();
  marks_.clear();
  for (QCPGraph* g : {confirmed_marks_, provisional_marks_, implied_marks_, pending_marks_})
    g->data()->clear();
  for (const auto& [name, graph] : graphs_) plot_->removeGraph(graph);
  graphs_.clear();
  colors_.clear();
  cursor_frame_ = -1;
  cursor_->setVisible(false);
  following_ = true;
  SetHover(-1);
  ScheduleFlush();
}

void ConfidencePlot::SetLogScale(bool log) {
  if (log_box_->isChecked() != log) {
    log_box_->setChecked(log);  // comes back here through toggled
    return;
  }
  if (options_.use_settings) QSettings().setValue(kLogKey, log);
  if (log == log_scale_) return;
  log_scale_ = log;
  plot_->yAxis->setScaleType(log ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
  if (log) {
    plot_->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  } else {
    plot_->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
  }
  plot_->yAxis->setLabel(log ? tr("confidence (eq. 2, log)") : tr("confidence (eq. 2)"));
  // Every series is drawn again with the new floor.
  ScheduleFlush();
}

void ConfidencePlot::SetLegendShown(bool shown) {
  if (legend_box_->isChecked() != shown) {
    legend_box_->setChecked(shown);
    return;
  }
  if (options_.use_settings) QSettings().setValue(kLegendKey, shown);
  if (shown == legend_shown_) return;
  legend_shown_ = shown;
  QCPLayoutGrid* grid = plot_->plotLayout();
  if (shown) {
    grid->insertRow(0);
    grid->addElement(0, 0, plot_->legend);
    grid->setRowStretchFactor(0, 0.001);
    UpdateLegendWrap();
  } else {
    grid->take(plot_->legend);
    grid->simplify();
  }
  plot_->legend->setVisible(shown);
  plot_->replot();
}

void ConfidencePlot::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  UpdateLegendWrap();
}

void ConfidencePlot::UpdateLegendWrap() {
  // As many columns as the widest entry allows in the plot's width.
  const QFontMetrics metrics(plot_->legend->font());
  int widest = 40;
  for (const auto& [name, graph] : graphs_)
    widest = std::max(widest, metrics.horizontalAdvance(QString::fromStdString(name)));
  const int entry = widest + plot_->legend->iconSize().width() + plot_->legend->iconTextPadding() +
                    plot_->legend->columnSpacing() + 8;
  const int columns = std::max(1, (plot_->width() - 60) / entry);
  if (plot_->legend->wrap() != columns) {
    plot_->legend->setWrap(columns);
    plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);
  }
}

double ConfidencePlot::Drawn(double value) const { return log_scale_ ? std::max(value, kLogFloor) : value; }

void ConfidencePlot::SetHover(int frame) {
  if (frame == hover_frame_) return;
  hover_frame_ = frame;
  hover_line_->setVisible(frame >= 0);
  if (frame >= 0) {
    hover_line_->point1->setCoords(frame, 0);
    hover_line_->point2->setCoords(frame, 1);
  }
  UpdateReadout();
  ScheduleReplot();
}

QString ConfidencePlot::readout() const {
  QTextDocument document;
  document.setHtml(readout_->text());
  return document.toPlainText();
}

void ConfidencePlot::UpdateReadout() {
  const int frame = hover_frame_ >= 0 ? hover_frame_ : cursor_frame_;
  if (frame < 0 || frames_.empty()) {
    readout_->setText(tr("<span style='color:#707070'>hover over the plot for every model's value</span>"));
    return;
  }
  std::vector<std::pair<double, std::string>> values;
  if (frame >= first_ && frame <= last_frame()) {
    for (const auto& [name, value] : frames_[frame - first_].confidence) values.emplace_back(value, name);
  }
  std::sort(values.begin(), values.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  QStringList parts;
  for (const auto& [value, name] : values) {
    const auto it = colors_.find(name);
    const QColor colour = it == colors_.end() ? QColor(Qt::black) : it->second.darker(120);
    parts << QString("<span style='color:%1'>%2</span> %3")
                 .arg(colour.name(), QString::fromStdString(name).toHtmlEscaped())
                 .arg(value, 0, 'f', 1);
  }
  QString text = tr("<b>frame %1</b>: ").arg(frame);
  text += parts.isEmpty() ? tr("no model above 0") : parts.join(", ");
  if (readout_->text() != text) readout_->setText(text);
}

void ConfidencePlot::ScheduleFlush() {
  dirty_ = true;
  ScheduleReplot();
}

void ConfidencePlot::ScheduleReplot() {
  replot_pending_ = true;
  if (flush_scheduled_) return;
  flush_scheduled_ = true;
  // One redraw per event loop turn, however many frames, actions and
  // cursor moves arrived in it.
  QTimer::singleShot(0, this, [this] {
    if (flush_scheduled_) Flush();
  });
}

void ConfidencePlot::Flush() {
  flush_scheduled_ = false;
  replot_pending_ = false;
  if (dirty_) Rebuild();
  plot_->replot();
}

bool ConfidencePlot::eventFilter(QObject* watched, QEvent* event) {
  // A paint before the event loop's turn (a window repainted at once, a
  // grab() or render() for headless screenshots): the pending changes are
  // drawn into the buffers first and the scheduled flush has nothing left
  // to do. replot's queued refresh only redraws the buffers here; this
  // paint then shows them.
  if (watched == plot_ && event->type() == QEvent::Paint && (dirty_ || replot_pending_)) {
    flush_scheduled_ = false;
    replot_pending_ = false;
    if (dirty_) Rebuild();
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
  for (auto it = series_.begin(); it != series_.end();) {
    it = it->second.nonzero > 0 ? std::next(it) : series_.erase(it);
  }
  for (auto it = graphs_.begin(); it != graphs_.end();) {
    if (series_.count(it->first) == 0) {
      plot_->removeGraph(it->second);
      it = graphs_.erase(it);
    } else {
      ++it;
    }
  }
  double top = 0;
  const int n = static_cast<int>(frames_.size());
  for (const auto& [name, series] : series_) {
    QCPGraph*& graph = graphs_[name];
    if (graph == nullptr) {
      graph = plot_->addGraph();
      graph->setName(QString::fromStdString(name));
      graph->setPen(QPen(ColorOf(name), 1.0));
    }
    // Zeros only where a run of zeros starts or ends: the line is the same
    // and the long flat stretches between actions cost nothing to draw.
    QVector<double> keys, values;
    const std::deque<double>& value = series.values;
    double previous = 0;
    for (int i = 0; i < n; ++i) {
      const double v = value[i];
      const double next = i + 1 < n ? value[i + 1] : 0;
      if (v != 0 || previous != 0 || next != 0 || i == 0 || i == n - 1) {
        keys.push_back(first_ + i);
        values.push_back(Drawn(v));
      }
      top = std::max(top, v);
      previous = v;
    }
    graph->setData(keys, values, true);
  }

  // Headroom over the highest peak for its label: a fifth of the height on
  // either scale.
  const double y_min = log_scale_ ? kLogFloor : 0.0;
  const double y_max = log_scale_ ? std::max(20.0, top) * std::pow(std::max(20.0, top) / kLogFloor, 0.25)
                                  : std::max(20.0, top * 1.25);
  plot_->yAxis->setRange(y_min, y_max);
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
    provisional_span_->bottomRight->setCoords(last_frame(), y_min);
    static_cast<QCPItemText*>(provisional_caption_)->position->setCoords(last_frame(), y_max);
  }
  UpdateLegendWrap();
  RebuildMarks();
  UpdateReadout();
}

void ConfidencePlot::RebuildMarks() {
  std::vector<ActionMark> marks;
  for (const LiveAction& live : actions_) {
    if (frames_.empty()) break;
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
    marks.push_back(mark);
  }
  // The same marks as drawn now (most frames move no peak): their items and
  // markers stay; LayoutPeakLabels places them again at the replot.
  const auto same = [](const ActionMark& a, const ActionMark& b) {
    return a.label == b.label && a.frame == b.frame && a.confidence == b.confidence && a.status == b.status &&
           a.implied == b.implied && a.pending == b.pending;
  };
  if (marks_log_scale_ == log_scale_ && marks.size() == marks_.size() &&
      std::equal(marks.begin(), marks.end(), marks_.begin(), same)) {
    return;
  }
  for (QCPAbstractItem* item : labels_) plot_->removeItem(item);
  labels_.clear();
  peak_labels_.clear();
  label_boxes_.clear();
  marks_ = std::move(marks);
  marks_log_scale_ = log_scale_;

  QVector<double> xs[4], ys[4];
  QCPGraph* graphs[4] = {confirmed_marks_, provisional_marks_, implied_marks_, pending_marks_};
  for (const ActionMark& mark : marks_) {
    const int kind = mark.implied                                    ? 2
                     : mark.pending                                  ? 3
                     : mark.status == LiveActionStatus::kProvisional ? 1
                                                                     : 0;
    xs[kind].push_back(mark.frame);
    ys[kind].push_back(Drawn(mark.confidence));
    QString text = QString::fromStdString(mark.label);
    if (mark.implied) text = tr("implied %1").arg(text);
    if (mark.pending) {
      text += tr(" (pending)");
    } else if (mark.status == LiveActionStatus::kProvisional) {
      text += " ?";
    }
    // An invisible tracer holds the mark's place in plot coordinates; the
    // label hangs a number of pixels from it that LayoutPeakLabels chooses
    // at each replot, whatever the zoom.
    PeakLabel peak;
    auto* anchor = new QCPItemTracer(plot_);
    anchor->setStyle(QCPItemTracer::tsNone);
    anchor->position->setCoords(mark.frame, Drawn(mark.confidence));
    peak.anchor = anchor;
    auto* label = new QCPItemText(plot_);
    label->setLayer("overlay");
    label->setClipToAxisRect(true);
    label->setText(text);
    label->setFont(PlotFont(10, kind == 0));
    const QFontMetricsF metrics(label->font());
    peak.size = QSizeF(metrics.horizontalAdvance(text) + 4, metrics.height());
    const QColor color = mark.implied ? QColor(106, 27, 154)
                         : kind == 3  ? QColor(140, 140, 140)
                                      : ColorOf(mark.label).darker(130);
    label->setColor(color);
    label->setBrush(QColor(255, 255, 255, 215));
    label->setPadding(QMargins(2, 0, 2, 0));
    label->setPositionAlignment(Qt::AlignBottom | Qt::AlignHCenter);
    label->position->setParentAnchor(anchor->position);
    label->position->setCoords(0, -7);
    peak.text = label;
    // A thin line from a label moved off its peak back to the marker.
    auto* leader = new QCPItemLine(plot_);
    leader->setLayer("overlay");
    leader->setClipToAxisRect(true);
    leader->setPen(QPen(color.lighter(130), 1.0));
    leader->start->setParentAnchor(label->bottom);
    leader->end->setParentAnchor(anchor->position);
    leader->setVisible(false);
    peak.leader = leader;
    labels_.insert(labels_.end(), {anchor, label, leader});
    peak_labels_.push_back(peak);
  }
  for (int k = 0; k < 4; ++k) graphs[k]->setData(xs[k], ys[k]);
}

void ConfidencePlot::LayoutPeakLabels() {
  // In pixels, the marks in time order: each label takes the first free
  // place of a fixed list (over its marker, then beside it, then a line
  // higher, ...; under it only when nothing above is free), free meaning
  // inside the plot area, off every label placed before and off every
  // marker and the "provisional" caption. With no free place it takes the
  // one it overlaps least.
  label_boxes_.assign(peak_labels_.size(), QRectF());
  const QRectF area = plot_->axisRect()->rect();
  std::vector<QPointF> markers;
  for (const ActionMark& mark : marks_) {
    markers.emplace_back(plot_->xAxis->coordToPixel(mark.frame),
                         plot_->yAxis->coordToPixel(Drawn(mark.confidence)));
  }
  std::vector<QRectF> taken;
  auto* caption = static_cast<QCPItemText*>(provisional_caption_);
  if (caption->visible()) {
    const QFontMetricsF metrics(caption->font());
    const QPointF at = caption->position->pixelPosition();
    const double w = metrics.horizontalAdvance(caption->text()) + 4;
    taken.push_back(QRectF(at.x() - w, at.y(), w, metrics.height()));
  }
  constexpr double kMarkerRadius = 6;
  constexpr double kGap = 2;
  for (size_t i = 0; i < peak_labels_.size() && i < markers.size(); ++i) {
    const PeakLabel& peak = peak_labels_[i];
    const QPointF p = markers[i];
    if (!area.adjusted(-1, -1, 1, 1).contains(QPointF(p.x(), std::min(p.y(), area.bottom())))) {
      peak.leader->setVisible(false);
      continue;  // out of view: clipped anyway
    }
    const double w = peak.size.width(), h = peak.size.height();
    // (dx, dy): the label's bottom centre from the marker.
    std::vector<QPointF> offsets;
    for (int line = 0; line < 6; ++line) {
      const double dy = -(7 + line * (h + 2));
      offsets.emplace_back(0, dy);
      offsets.emplace_back(-(w / 2 + 8), dy);
      offsets.emplace_back(w / 2 + 8, dy);
    }
    offsets.emplace_back(0, 9 + h);
    offsets.emplace_back(-(w / 2 + 8), 9 + h);
    offsets.emplace_back(w / 2 + 8, 9 + h);
    auto box_at = [&](const QPointF& d) { return QRectF(p.x() + d.x() - w / 2, p.y() + d.y() - h, w, h); };
    auto badness = [&](const QRectF& box) {
      double bad = 0;
      if (!area.contains(box)) bad += 1e6 + w * h - OverlapArea(box, area);
      const QRectF grown = box.adjusted(-kGap, -kGap, kGap, kGap);
      for (const QRectF& other : taken) bad += OverlapArea(grown, other);
      for (const QPointF& m : markers) {
        bad += OverlapArea(grown, QRectF(m.x() - kMarkerRadius, m.y() - kMarkerRadius, 2 * kMarkerRadius,
                                         2 * kMarkerRadius));
      }
      return bad;
    };
    QPointF best = offsets.front();
    double best_bad = badness(box_at(best));
    for (const QPointF& d : offsets) {
      if (best_bad == 0) break;
      const double bad = badness(box_at(d));
      if (bad < best_bad) {
        best = d;
        best_bad = bad;
      }
    }
    const QRectF box = box_at(best);
    taken.push_back(box);
    label_boxes_[i] = box;
    peak.text->position->setCoords(best.x(), best.y());
    // From the label's edge nearer the marker.
    peak.leader->start->setParentAnchor(best.y() > 0 ? peak.text->top : peak.text->bottom);
    peak.leader->setVisible(best != offsets.front());
  }
}

}  // namespace heed::ui
