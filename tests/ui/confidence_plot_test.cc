#include "ui/confidence_plot.h"

#include <gtest/gtest.h>
#include <qcustomplot.h>
#include <QApplication>
#include <QCheckBox>
#include <QCoreApplication>
#include <QDir>
#include <QImage>
#include <QMouseEvent>
#include <QPointer>
#include <QSettings>
#include <QTest>

namespace heed::ui {
namespace {

// A frame whose live (zero-lag) view says moveUp(1) has `value` at `frame`,
// with every other model at 0 (as HAMMER reports all models).
FrameResult LiveFrame(int frame, double value) {
  FrameResult f;
  f.frame = frame;
  f.live.frame = frame;
  f.live.confidence = {{"moveUp(1)", value}, {"moveDown(1)", 0.0}};
  f.hammer.frame = -1;
  return f;
}

// A rise to 60 over frames 10..40 and back down by 70.
double Rise(int frame) {
  return frame < 10 || frame > 70 ? 0 : frame <= 40 ? 2.0 * (frame - 10) : 60 - 2.0 * (frame - 40);
}

LiveAction MoveUp(int begin, int end, LiveActionStatus status, bool implied = false) {
  LiveAction a;
  a.action.name = "moveUp";
  a.action.args = {1};
  a.action.begin_frame = begin;
  a.action.end_frame = end;
  a.action.lead_frame = begin + 5;
  a.action.peak_confidence = implied ? 0 : 50;
  a.action.implied = implied;
  a.status = status;
  return a;
}

TEST(ConfidencePlot, KeepsOnlyItsBoundedHistory) {
  ConfidencePlotOptions options;
  options.history_frames = 50;
  options.view_frames = 30;
  ConfidencePlot plot(nullptr, options);
  for (int f = 0; f < 120; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.Flush();
  EXPECT_EQ(plot.last_frame(), 119);
  EXPECT_EQ(plot.first_frame(), 70);                     // 50 frames: 70..119
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 60), 0.0);  // dropped
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 70), Rise(70));
  // The rise left the history: no model is non-zero, so none in the legend.
  EXPECT_TRUE(plot.LegendModels().empty());
  // Following: the view shows the newest frames.
  EXPECT_TRUE(plot.following());
  EXPECT_GE(plot.custom_plot()->xAxis->range().upper, 119);
}

TEST(ConfidencePlot, LegendHasOnlyModelsWithConfidence) {
  ConfidencePlot plot;
  for (int f = 0; f < 80; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.Flush();
  EXPECT_EQ(plot.LegendModels(), std::vector<std::string>{"moveUp(1)"});
  EXPECT_EQ(plot.custom_plot()->legend->itemCount(), 1);
}

TEST(ConfidencePlot, ConfirmedValuesReplaceProvisionalOnes) {
  ConfidencePlot plot;
  for (int f = 0; f < 80; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  EXPECT_EQ(plot.last_confirmed_frame(), -1);
  // The lagged recogniser decides frame 30 differently (after the bridge).
  FrameResult late = LiveFrame(80, 0);
  late.hammer.frame = 30;
  late.hammer.confidence = {{"moveUp(1)", 33.0}, {"placeLeftOf(1,2)", 12.0}};
  plot.AddFrame(late);
  plot.Flush();
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 30), 33.0);
  EXPECT_DOUBLE_EQ(plot.ValueAt("placeLeftOf(1,2)", 30), 12.0);
  EXPECT_EQ(plot.last_confirmed_frame(), 30);
  // A provisional value cannot overwrite the confirmed one.
  FrameResult again = LiveFrame(30, 1.0);
  plot.AddFrame(again);
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 30), 33.0);
}

TEST(ConfidencePlot, MarksARecordedActionAtItsPeak) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  for (int f = 0; f < 100; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.SetActions({MoveUp(10, 70, LiveActionStatus::kConfirmed)});
  const QImage image = plot.grab().toImage();  // grab flushes: what a screenshot sees
  ASSERT_EQ(plot.marks().size(), 1u);
  const auto& mark = plot.marks()[0];
  EXPECT_EQ(mark.label, "moveUp(1)");
  EXPECT_DOUBLE_EQ(mark.frame, 40);  // the peak of the rise
  EXPECT_DOUBLE_EQ(mark.confidence, 60);
  // A filled black marker is painted there.
  QCustomPlot* cp = plot.custom_plot();
  // In the widget's image: the plot sits under the row of switches.
  const QPoint at = cp->pos() + QPoint(static_cast<int>(std::lround(cp->xAxis->coordToPixel(40))),
                                       static_cast<int>(std::lround(cp->yAxis->coordToPixel(60))));
  // The darkest pixel around the marker's centre (antialiased edges).
  QColor c = image.pixelColor(at);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const QColor p = image.pixelColor(at + QPoint(dx, dy));
      if (p.lightness() < c.lightness()) c = p;
    }
  }
  EXPECT_LT(c.lightness(), 60) << c.name().toStdString() << " at " << at.x() << "," << at.y();
  // The label sits just above the marker.
  bool label = false;
  for (int i = 0; i < cp->itemCount(); ++i) {
    if (auto* text = qobject_cast<QCPItemText*>(cp->item(i)); text && text->text() == "moveUp(1)")
      label = true;
  }
  EXPECT_TRUE(label);
}

TEST(ConfidencePlot, ImpliedAndProvisionalActionsShownApart) {
  ConfidencePlot plot;
  for (int f = 0; f < 100; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.SetActions(
      {MoveUp(10, 70, LiveActionStatus::kProvisional), MoveUp(80, 90, LiveActionStatus::kConfirmed, true)});
  plot.Flush();
  ASSERT_EQ(plot.marks().size(), 2u);
  EXPECT_EQ(plot.marks()[0].status, LiveActionStatus::kProvisional);
  EXPECT_TRUE(plot.marks()[1].implied);
  EXPECT_DOUBLE_EQ(plot.marks()[1].confidence, 0);  // on the axis, not a peak
  QStringList texts;
  QCustomPlot* cp = plot.custom_plot();
  for (int i = 0; i < cp->itemCount(); ++i) {
    if (auto* text = qobject_cast<QCPItemText*>(cp->item(i))) texts << text->text();
  }
  EXPECT_TRUE(texts.contains("moveUp(1) ?")) << texts.join("|").toStdString();
  EXPECT_TRUE(texts.contains("implied moveUp(1)")) << texts.join("|").toStdString();
}

TEST(ConfidencePlot, CursorAndSeekOutsideTheView) {
  ConfidencePlotOptions options;
  options.view_frames = 100;
  ConfidencePlot plot(nullptr, options);
  for (int f = 0; f < 1000; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.Flush();
  plot.SetCursorFrame(999);
  EXPECT_TRUE(plot.following());
  // A seek to frame 40 (the review list) brings it into view.
  plot.SetCursorFrame(40);
  EXPECT_EQ(plot.cursor_frame(), 40);
  EXPECT_FALSE(plot.following());
  EXPECT_TRUE(plot.custom_plot()->xAxis->range().contains(40));
  plot.Follow();
  plot.Flush();
  EXPECT_TRUE(plot.custom_plot()->xAxis->range().contains(999));
}

TEST(ConfidencePlot, ClearForgetsEverything) {
  ConfidencePlot plot;
  for (int f = 0; f < 50; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.SetActions({MoveUp(10, 40, LiveActionStatus::kConfirmed)});
  plot.Clear();
  plot.Flush();
  EXPECT_EQ(plot.first_frame(), -1);
  EXPECT_TRUE(plot.marks().empty());
  EXPECT_TRUE(plot.LegendModels().empty());
  EXPECT_THROW(ConfidencePlot(nullptr, ConfidencePlotOptions{10, 20}), std::invalid_argument);
}

// Two models of one task as eq. (2) gives them: a lift peaking at 45 and a
// carry peaking at 3741 (the second shared example's moveUp and moveLeft).
FrameResult TwoModels(int frame) {
  FrameResult f;
  f.frame = frame;
  f.live.frame = frame;
  const double up = frame >= 20 && frame <= 40 ? 45.0 - 2.0 * std::abs(frame - 30) : 0.0;
  const double left = frame >= 60 && frame <= 100 ? 3741.0 - 180.0 * std::abs(frame - 80) : 0.0;
  f.live.confidence = {{"moveUp(3)", std::max(0.0, up)}, {"moveLeft(3)", std::max(0.0, left)}};
  f.hammer.frame = -1;
  return f;
}

// Pixels from the plot area's bottom to a value, as a share of its height.
double HeightShare(ConfidencePlot& plot, double value) {
  QCustomPlot* cp = plot.custom_plot();
  const QRect area = cp->axisRect()->rect();
  return (area.bottom() - cp->yAxis->coordToPixel(value)) / area.height();
}

TEST(ConfidencePlot, LogScaleShowsTheSmallestModelBesideTheBiggest) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  for (int f = 0; f < 120; ++f) plot.AddFrame(TwoModels(f));
  plot.Flush();
  plot.grab();
  EXPECT_TRUE(plot.log_scale());  // the default
  // moveUp's peak stands well clear of the axis, at more than a third of
  // the height; on the linear axis it is a flat line under 2 %.
  EXPECT_GT(HeightShare(plot, 45), 0.35);
  EXPECT_LT(HeightShare(plot, 3741), 1.0);
  plot.log_scale_box()->setChecked(false);
  EXPECT_FALSE(plot.log_scale());
  plot.grab();
  EXPECT_LT(HeightShare(plot, 45), 0.02);
  EXPECT_EQ(plot.custom_plot()->yAxis->scaleType(), QCPAxis::stLinear);
}

TEST(ConfidencePlot, TheScaleAndLegendChoicesAreRemembered) {
  const QString dir = QDir::tempPath() + "/heed-confidence-plot-settings";
  QDir(dir).removeRecursively();
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir);
  QCoreApplication::setOrganizationName("heed-test");
  QCoreApplication::setApplicationName("confidence-plot-test");
  ConfidencePlotOptions options;
  options.use_settings = true;
  {
    ConfidencePlot plot(nullptr, options);
    EXPECT_TRUE(plot.log_scale());
    plot.log_scale_box()->setChecked(false);
    plot.legend_box()->setChecked(false);
  }
  {
    ConfidencePlot plot(nullptr, options);
    EXPECT_FALSE(plot.log_scale());
    EXPECT_FALSE(plot.legend_shown());
    EXPECT_FALSE(plot.log_scale_box()->isChecked());
    plot.SetLogScale(true);
  }
  ConfidencePlot again(nullptr, options);
  EXPECT_TRUE(again.log_scale());
  // Without use_settings nothing is read: the options' defaults.
  ConfidencePlot plain;
  EXPECT_TRUE(plain.legend_shown());
  QCoreApplication::setOrganizationName("");
  QDir(dir).removeRecursively();
}

TEST(ConfidencePlot, TheLegendIsOutsideThePlotAreaAndCanBeHidden) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  for (int f = 0; f < 120; ++f) plot.AddFrame(TwoModels(f));
  plot.Flush();
  plot.grab();
  QCustomPlot* cp = plot.custom_plot();
  ASSERT_EQ(cp->legend->itemCount(), 2);
  const QRect legend = cp->legend->outerRect();
  const QRect area = cp->axisRect()->rect();
  EXPECT_GT(legend.height(), 5);
  EXPECT_FALSE(legend.intersects(area)) << "legend over the curves";
  EXPECT_LE(legend.bottom(), area.top());
  const int height_with_legend = area.height();
  plot.legend_box()->setChecked(false);
  plot.grab();
  EXPECT_FALSE(plot.legend_shown());
  EXPECT_FALSE(cp->legend->visible());
  EXPECT_GT(cp->axisRect()->rect().height(), height_with_legend);  // the room goes to the curves
}

LiveAction Action(const std::string& name, std::vector<int> args, int begin, int end) {
  LiveAction a;
  a.action.name = name;
  a.action.args = std::move(args);
  a.action.begin_frame = begin;
  a.action.end_frame = end;
  a.action.lead_frame = begin;
  a.action.peak_confidence = 50;
  a.status = LiveActionStatus::kConfirmed;
  return a;
}

TEST(ConfidencePlot, PeakLabelsAvoidEachOtherAndTheMarkers) {
  // moveDown(1) and placeLeftOf(1,4) peak three frames apart at nearly the
  // same height, and two more actions crowd beside them.
  ConfidencePlot plot;
  plot.resize(700, 260);
  for (int f = 0; f < 300; ++f) {
    FrameResult r;
    r.frame = f;
    r.live.frame = f;
    auto bump = [f](int at, double peak) { return std::max(0.0, peak - 6.0 * std::abs(f - at)); };
    r.live.confidence = {{"moveDown(1)", bump(200, 80)},
                         {"placeLeftOf(1,4)", bump(203, 78)},
                         {"moveLeft(1)", bump(190, 120)},
                         {"moveUp(4)", bump(210, 60)}};
    r.hammer.frame = -1;
    plot.AddFrame(r);
  }
  plot.SetActions({Action("moveLeft", {1}, 180, 198), Action("moveDown", {1}, 199, 201),
                   Action("placeLeftOf", {1, 4}, 202, 205), Action("moveUp", {4}, 206, 215)});
  plot.grab();
  ASSERT_EQ(plot.marks().size(), 4u);
  const auto& boxes = plot.label_boxes();
  ASSERT_EQ(boxes.size(), 4u);
  QCustomPlot* cp = plot.custom_plot();
  const QRectF area = cp->axisRect()->rect();
  for (size_t i = 0; i < boxes.size(); ++i) {
    ASSERT_FALSE(boxes[i].isEmpty()) << i;
    EXPECT_TRUE(area.contains(boxes[i])) << i;
    for (size_t j = 0; j < i; ++j)
      EXPECT_FALSE(boxes[i].intersects(boxes[j])) << plot.marks()[i].label << " on " << plot.marks()[j].label;
    for (const auto& mark : plot.marks()) {
      const QPointF p(cp->xAxis->coordToPixel(mark.frame), cp->yAxis->coordToPixel(mark.confidence));
      EXPECT_FALSE(boxes[i].contains(p)) << plot.marks()[i].label << " covers the marker of " << mark.label;
    }
  }
}

TEST(ConfidencePlot, HoverShowsEveryModelsValueAtThatFrame) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  for (int f = 0; f < 120; ++f) plot.AddFrame(TwoModels(f));
  plot.Flush();
  plot.grab();
  QCustomPlot* cp = plot.custom_plot();
  const QPoint at(static_cast<int>(std::lround(cp->xAxis->coordToPixel(80))),
                  cp->axisRect()->rect().center().y());
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(cp, &move);
  EXPECT_EQ(plot.hover_frame(), 80);
  EXPECT_TRUE(plot.readout().contains("frame 80")) << plot.readout().toStdString();
  EXPECT_TRUE(plot.readout().contains("moveLeft(3) 3741.0")) << plot.readout().toStdString();
  // Off the plot area: the readout goes back to the frame on screen.
  plot.SetCursorFrame(30);
  QMouseEvent away(QEvent::MouseMove, QPoint(2, 2), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(cp, &away);
  EXPECT_EQ(plot.hover_frame(), -1);
  EXPECT_TRUE(plot.readout().contains("frame 30")) << plot.readout().toStdString();
  EXPECT_TRUE(plot.readout().contains("moveUp(3) 45.0")) << plot.readout().toStdString();
}

// However many frames, actions and cursor moves come in one event loop
// turn, the plot is drawn again once; a paint before the turn (the plot
// repainted at once, a grab) draws the changes, and the turn then draws
// nothing more.
TEST(ConfidencePlot, DrawsOncePerEventLoopTurn) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  plot.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
  QTest::qWait(30);  // laid out and drawn (a resize draws the plot again)
  int replots = 0;
  QObject::connect(plot.custom_plot(), &QCustomPlot::afterReplot, [&] { ++replots; });
  for (int f = 0; f < 60; ++f) {
    plot.AddFrame(LiveFrame(f, Rise(f)));
    plot.SetCursorFrame(f);
  }
  plot.SetActions({MoveUp(10, 70, LiveActionStatus::kProvisional)});
  QTest::qWait(30);
  EXPECT_EQ(replots, 1);
  replots = 0;
  plot.AddFrame(LiveFrame(60, 0));
  plot.SetCursorFrame(60);
  plot.custom_plot()->repaint();
  EXPECT_EQ(replots, 1);
  QTest::qWait(30);
  EXPECT_EQ(replots, 1);
  EXPECT_EQ(plot.last_frame(), 60);
}

QPointer<QCPItemText> LabelItem(ConfidencePlot& plot, const QString& text) {
  QCustomPlot* cp = plot.custom_plot();
  for (int i = 0; i < cp->itemCount(); ++i) {
    if (auto* item = qobject_cast<QCPItemText*>(cp->item(i)); item && item->text() == text) return item;
  }
  return nullptr;
}

// A new frame that moves no peak keeps the marks' items (only their
// places are laid out again); a moved peak makes them again, at the peak.
TEST(ConfidencePlot, MarksAreMadeAgainOnlyWhenAPeakMoves) {
  ConfidencePlot plot;
  plot.resize(800, 300);
  for (int f = 0; f < 80; ++f) plot.AddFrame(LiveFrame(f, Rise(f)));
  plot.SetActions({MoveUp(10, 70, LiveActionStatus::kConfirmed)});
  plot.Flush();
  const QPointer<QCPItemText> label = LabelItem(plot, "moveUp(1)");
  ASSERT_FALSE(label.isNull());
  for (int f = 80; f < 90; ++f) plot.AddFrame(LiveFrame(f, 0));
  plot.Flush();
  EXPECT_FALSE(label.isNull());
  EXPECT_EQ(LabelItem(plot, "moveUp(1)"), label);
  // The lagged recogniser confirms a higher value inside the action.
  FrameResult late = LiveFrame(90, 0);
  late.hammer.frame = 50;
  late.hammer.confidence = {{"moveUp(1)", 75.0}};
  plot.AddFrame(late);
  plot.Flush();
  EXPECT_TRUE(label.isNull());
  EXPECT_FALSE(LabelItem(plot, "moveUp(1)").isNull());
  ASSERT_EQ(plot.marks().size(), 1u);
  EXPECT_DOUBLE_EQ(plot.marks()[0].frame, 50);
  EXPECT_DOUBLE_EQ(plot.marks()[0].confidence, 75);
}

// The curves follow every change of the values: a model whose values
// leave the history (or are all replaced by zeros) leaves the legend.
TEST(ConfidencePlot, ACurveGoesWhenItsValuesDo) {
  ConfidencePlotOptions options;
  options.history_frames = 40;
  options.view_frames = 20;
  ConfidencePlot plot(nullptr, options);
  for (int f = 0; f < 30; ++f) plot.AddFrame(LiveFrame(f, f == 5 ? 9.0 : 0.0));
  FrameResult other = LiveFrame(30, 0);
  other.hammer.frame = 12;
  other.hammer.confidence = {{"moveLeft(2)", 4.0}};
  plot.AddFrame(other);
  plot.Flush();
  EXPECT_EQ(plot.LegendModels(), (std::vector<std::string>{"moveLeft(2)", "moveUp(1)"}));
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 5), 9.0);
  // Frame 12 confirmed again without moveLeft(2); frame 5 leaves the history.
  FrameResult again = LiveFrame(45, 0);
  again.hammer.frame = 12;
  again.hammer.confidence = {{"moveUp(1)", 0.0}};
  plot.AddFrame(again);
  plot.Flush();
  EXPECT_EQ(plot.first_frame(), 6);
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveUp(1)", 5), 0.0);
  EXPECT_DOUBLE_EQ(plot.ValueAt("moveLeft(2)", 12), 0.0);
  EXPECT_TRUE(plot.LegendModels().empty());
  EXPECT_EQ(plot.custom_plot()->legend->itemCount(), 0);
}

}  // namespace
}  // namespace heed::ui
