#include "ui/trv_bars.h"

#include <algorithm>
#include <stdexcept>

#include <QFontMetricsF>
#include <QPainter>

#include "ui/view_painter.h"

namespace heed::ui {

namespace {

const QColor kThresholdColor(229, 57, 53);
const QColor kRegistered(255, 235, 59);
// Margins around the plotting area, in pixels: value labels on the left,
// block ids below; above, a caption row and then a row for clipped values.
constexpr double kLeft = 34, kRight = 8, kCaption = 15, kTop = 30, kBottom = 22;

bool Contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

bool TrvBarsOptions::Check(std::string* error) const {
  if (!(axis_threshold_multiple > 1)) {
    if (error != nullptr) *error = "TrvBarsOptions: axis_threshold_multiple must be above 1";
    return false;
  }
  return true;
}

std::vector<TrvBar> TrvBarsOf(const FrameResult& frame) {
  std::vector<TrvBar> bars;
  for (const TrackedBlock& block : frame.world.blocks) {
    TrvBar bar;
    bar.block = block.id;
    const auto it = frame.relevance.trv.find(block.id);
    bar.trv = it == frame.relevance.trv.end() ? 0.0 : it->second;
    bar.relevant = Contains(frame.relevance.relevant, block.id);
    bar.registered = Contains(frame.relevance.registered, block.id);
    bar.hidden = block.stale || !block.ever_seen;
    bars.push_back(bar);
  }
  // By block id, as the teacher names them, whatever the layout's order.
  std::sort(bars.begin(), bars.end(), [](const TrvBar& a, const TrvBar& b) { return a.block < b.block; });
  // Blocks the relevance stage scores that the world does not list (none
  // today) still get a bar, after the others.
  for (const auto& [id, trv] : frame.relevance.trv) {
    if (frame.world.Find(id) != nullptr) continue;
    bars.push_back(
        {id, trv, Contains(frame.relevance.relevant, id), Contains(frame.relevance.registered, id), true});
  }
  return bars;
}

TrvBars::TrvBars(QWidget* parent, TrvBarsOptions options) : QWidget(parent), options_(options) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument(error);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
  // paintEvent fills every pixel: nothing behind needs drawing first.
  setAttribute(Qt::WA_OpaquePaintEvent);
}

double TrvBars::axis_max() const { return options_.axis_threshold_multiple * threshold_; }

QRectF TrvBars::PlotRect() const {
  return QRectF(kLeft, kTop, std::max(1.0, width() - kLeft - kRight),
                std::max(1.0, height() - kTop - kBottom));
}

double TrvBars::ValueToY(double trv) const {
  const QRectF plot = PlotRect();
  const double v = std::clamp(trv, 0.0, axis_max());
  return plot.bottom() - v / axis_max() * plot.height();
}

void TrvBars::SetFrame(const FrameResult& frame, double threshold) {
  frame_ = frame.frame;
  SetBars(TrvBarsOf(frame), threshold);
}

void TrvBars::SetBars(const std::vector<TrvBar>& bars, double threshold) {
  bars_ = bars;
  if (threshold > 0) {
    threshold_ = threshold;
  } else {
    qWarning("TrvBars: threshold %g refused (must be positive); keeping %g", threshold, threshold_);
  }
  update();
}

void TrvBars::Clear() {
  bars_.clear();
  frame_ = -1;
  update();
}

void TrvBars::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  painter.setRenderHint(QPainter::Antialiasing, true);
  QFont font = painter.font();
  font.setPixelSize(11);
  painter.setFont(font);
  const QFontMetricsF metrics(font);
  const QRectF plot = PlotRect();
  const QColor text = palette().text().color();

  // Value axis: 0, the threshold, its multiples up to the top.
  painter.setPen(QPen(palette().mid().color(), 1));
  painter.drawLine(plot.bottomLeft(), plot.bottomRight());
  painter.drawLine(plot.bottomLeft(), plot.topLeft());
  for (int k = 0; k <= static_cast<int>(options_.axis_threshold_multiple); ++k) {
    const double y = ValueToY(k * threshold_);
    painter.setPen(QPen(palette().midlight().color(), 1, Qt::DotLine));
    if (k > 0) painter.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    painter.setPen(text);
    painter.drawText(QRectF(0, y - 8, kLeft - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
                     QString::number(k * threshold_, 'g', 3));
  }

  if (bars_.empty()) {
    painter.setPen(palette().mid().color());
    painter.drawText(plot, Qt::AlignCenter, tr("no blocks yet"));
  }
  const int n = static_cast<int>(bars_.size());
  const double slot = n > 0 ? plot.width() / n : plot.width();
  const double bar_width = std::clamp(slot * 0.7, 4.0, 48.0);
  for (int i = 0; i < n; ++i) {
    const TrvBar& bar = bars_[i];
    const double cx = plot.left() + slot * (i + 0.5);
    const double top = ValueToY(bar.trv);
    const QRectF body(cx - bar_width / 2, top, bar_width, plot.bottom() - top);
    const QColor color = TrvColor(bar.trv, threshold_);
    painter.setPen(bar.relevant ? QPen(color.darker(140), 2) : QPen(color.darker(120), 1));
    painter.setBrush(bar.hidden ? QBrush(color, Qt::BDiagPattern) : QBrush(color));
    painter.drawRect(body);
    if (bar.trv > axis_max()) {
      // Clipped: the bar ends in a notch and says how far it went.
      painter.setPen(text);
      painter.drawText(QRectF(cx - slot / 2, kCaption, slot, kTop - kCaption),
                       Qt::AlignCenter | Qt::AlignBottom, QString::number(bar.trv, 'f', 0));
      painter.setPen(QPen(palette().base().color(), 2));
      painter.drawLine(QPointF(body.left(), plot.top() + 5), QPointF(body.right(), plot.top() + 1));
    }
    // The block id below; registered blocks get the "R" badge beside it.
    QString label = QString::number(bar.block);
    painter.setPen(text);
    const QRectF id_box(cx - slot / 2, plot.bottom() + 2, slot, kBottom - 2);
    painter.drawText(id_box, Qt::AlignHCenter | Qt::AlignTop, label);
    if (bar.registered) {
      const double r = 6.5;
      const QPointF c(cx + metrics.horizontalAdvance(label) / 2 + r + 2,
                      plot.bottom() + 2 + metrics.height() / 2);
      painter.setPen(QPen(Qt::black, 1));
      painter.setBrush(kRegistered);
      painter.drawEllipse(c, r, r);
      QFont bold = font;
      bold.setBold(true);
      bold.setPixelSize(9);
      painter.setFont(bold);
      painter.drawText(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r), Qt::AlignCenter, "R");
      painter.setFont(font);
    }
  }

  // The threshold across every bar, over them, so a bar's crossing shows.
  const double y = ValueToY(threshold_);
  painter.setPen(QPen(kThresholdColor, 2, Qt::DashLine));
  painter.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
  // Its caption on a light box at the right end, readable over a bar.
  const QString caption = tr("threshold %1").arg(threshold_, 0, 'g', 3);
  const QRectF caption_box(plot.right() - metrics.horizontalAdvance(caption) - 6, y - metrics.height() - 2,
                           metrics.horizontalAdvance(caption) + 6, metrics.height());
  QColor box = palette().base().color();
  box.setAlpha(210);
  painter.setPen(Qt::NoPen);
  painter.setBrush(box);
  painter.drawRoundedRect(caption_box, 2, 2);
  painter.setPen(kThresholdColor);
  painter.drawText(caption_box, Qt::AlignCenter, caption);
  if (frame_ >= 0) {
    painter.setPen(palette().mid().color());
    painter.drawText(QRectF(plot.left(), 0, plot.width(), kCaption), Qt::AlignLeft | Qt::AlignVCenter,
                     tr("TRV (eq. 1) at frame %1").arg(frame_));
  }
}

}  // namespace heed::ui
