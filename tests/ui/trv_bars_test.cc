#include "ui/trv_bars.h"

#include <gtest/gtest.h>
#include <QImage>

namespace heed::ui {
namespace {

FrameResult ThreeBlocks() {
  FrameResult frame;
  frame.frame = 5;
  for (int id : {3, 1, 2}) {  // not in id order: the bars sort them
    TrackedBlock b;
    b.id = id;
    b.ever_seen = true;
    b.seen_by = 2;
    frame.world.blocks.push_back(b);
  }
  frame.relevance.trv = {{1, 1.0}, {2, 15.0}, {3, 500.0}};
  frame.relevance.relevant = {2, 3};
  frame.relevance.registered = {3};
  return frame;
}

// Rows of column x whose colour is the threshold line's red.
std::vector<int> RedRows(const QImage& image, int x) {
  std::vector<int> rows;
  for (int y = 0; y < image.height(); ++y) {
    const QColor c = image.pixelColor(x, y);
    if (c.red() > 180 && c.green() < 110 && c.blue() < 110) rows.push_back(y);
  }
  return rows;
}

TEST(TrvBarsOf, OneBarPerBlockWithItsState) {
  const auto bars = TrvBarsOf(ThreeBlocks());
  ASSERT_EQ(bars.size(), 3u);
  EXPECT_EQ(bars[0].block, 1);
  EXPECT_DOUBLE_EQ(bars[0].trv, 1.0);
  EXPECT_FALSE(bars[0].relevant);
  EXPECT_TRUE(bars[1].relevant);
  EXPECT_FALSE(bars[1].registered);
  EXPECT_TRUE(bars[2].registered);
}

TEST(TrvBars, ThresholdLineAtItsHeight) {
  TrvBars bars;
  bars.resize(400, 240);
  bars.SetFrame(ThreeBlocks(), 10.0);
  const QImage image = bars.grab().toImage();
  const QRectF plot = bars.PlotRect();
  // The axis is 0..4x the threshold, so the line is a quarter up the plot.
  const double expected = plot.bottom() - 0.25 * plot.height();
  EXPECT_NEAR(bars.ValueToY(10.0), expected, 1e-9);
  // Between two bars the red dashes may gap: look along a few columns.
  std::vector<int> rows;
  for (int x = static_cast<int>(plot.left()) + 2; x < plot.left() + 40 && rows.empty(); ++x)
    rows = RedRows(image, x);
  ASSERT_FALSE(rows.empty());
  for (int y : rows) EXPECT_NEAR(y, expected, 2.0);
  // A higher threshold moves the line (and the axis) with it: still a quarter.
  bars.SetFrame(ThreeBlocks(), 20.0);
  EXPECT_NEAR(bars.ValueToY(20.0), expected, 1e-9);
  EXPECT_NEAR(bars.ValueToY(10.0), plot.bottom() - 0.125 * plot.height(), 1e-9);
}

TEST(TrvBars, BarsReachTheirValueAndClipAtTheTop) {
  TrvBars bars;
  bars.resize(400, 240);
  bars.SetFrame(ThreeBlocks(), 10.0);
  const QImage image = bars.grab().toImage();
  const QRectF plot = bars.PlotRect();
  const double slot = plot.width() / 3;
  auto column_top = [&](int i) {
    const int x = static_cast<int>(plot.left() + slot * (i + 0.5));
    for (int y = static_cast<int>(plot.top()); y < plot.bottom(); ++y) {
      const QColor c = image.pixelColor(x, y);
      const bool threshold_line =
          c.red() > 180 && c.green() < 110 && c.blue() < 110 && std::abs(y - bars.ValueToY(10)) < 2;
      if (!threshold_line && c != bars.palette().base().color() && c.saturation() > 25) return y;
    }
    return -1;
  };
  // Block 1 (TRV 1) ends at a fortieth of the axis; block 3 (TRV 500) is
  // clipped at the top of the plot, not above it.
  EXPECT_NEAR(column_top(0), bars.ValueToY(1.0), 3.0);
  EXPECT_NEAR(column_top(2), plot.top(), 3.0);
  EXPECT_NEAR(bars.ValueToY(500.0), plot.top(), 1e-9);
  // The relevant bars are warm, the other cool (the views' TrvColor).
  const int y = static_cast<int>(plot.bottom()) - 2;
  const QColor cool = image.pixelColor(static_cast<int>(plot.left() + slot * 0.5), y);
  const QColor warm = image.pixelColor(static_cast<int>(plot.left() + slot * 1.5), y);
  EXPECT_GT(cool.blue(), cool.red());
  EXPECT_GT(warm.red(), warm.blue() + 60);
}

TEST(TrvBars, RefusesABadThreshold) {
  TrvBars bars;
  bars.SetFrame(ThreeBlocks(), 12.0);
  bars.SetFrame(ThreeBlocks(), -1.0);
  EXPECT_DOUBLE_EQ(bars.threshold(), 12.0);
  EXPECT_THROW(TrvBars(nullptr, TrvBarsOptions{0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace heed::ui
