#include "ui/confidence_plot.h"

#include <gtest/gtest.h>
#include <qcustomplot.h>
#include <QImage>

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
  const QPoint at(static_cast<int>(std::lround(cp->xAxis->coordToPixel(40))),
                  static_cast<int>(std::lround(cp->yAxis->coordToPixel(60))));
  const QColor c = image.pixelColor(at);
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

}  // namespace
}  // namespace heed::ui
