#pragma once

#include <string>
#include <vector>

#include <QWidget>

#include "engine/pipeline/pipeline.h"

namespace heed::ui {

struct TrvBarsOptions {
  // The value axis runs from 0 to this many times the threshold, so the
  // threshold line stays at one height while TRVs grow without bound
  // (eq. 1 has no ceiling); a bar over the top is clipped and its value
  // written above it (default 4).
  double axis_threshold_multiple = 4.0;
  // False, naming the field, unless axis_threshold_multiple > 1.
  bool Check(std::string* error) const;
};

// One block's bar.
struct TrvBar {
  int block = -1;
  double trv = 0;  // eq. (1)
  bool relevant = false;
  bool registered = false;
  bool hidden = false;  // not seen this frame (stale)
};

// The bars of one frame, by block id (blocks the relevance stage scores but
// the world does not list come last).
std::vector<TrvBar> TrvBarsOf(const FrameResult& frame);

// One bar per block with its TRV (eq. 1), live: coloured as the camera
// views colour the block (TrvColor), the relevance threshold drawn across,
// registered blocks marked "R", hidden ones hatched; values over the axis
// are clipped with the number written above.
class TrvBars : public QWidget {
  Q_OBJECT

 public:
  explicit TrvBars(QWidget* parent = nullptr, TrvBarsOptions options = {});

  const std::vector<TrvBar>& bars() const { return bars_; }
  double threshold() const { return threshold_; }
  // The value axis' top (axis_threshold_multiple x threshold).
  double axis_max() const;
  // The plotting area (inside the axis labels) for the current size, and
  // where a value lands on it (y in widget pixels; clipped to the area).
  QRectF PlotRect() const;
  double ValueToY(double trv) const;

  QSize sizeHint() const override { return QSize(360, 200); }
  QSize minimumSizeHint() const override { return QSize(160, 110); }

 public slots:
  // The frame's TRVs against `threshold` (a threshold <= 0 is refused with
  // a warning and the old one kept).
  void SetFrame(const FrameResult& frame, double threshold);
  void SetBars(const std::vector<TrvBar>& bars, double threshold);
  void Clear();

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  TrvBarsOptions options_;
  std::vector<TrvBar> bars_;
  double threshold_ = 10.0;
  int frame_ = -1;
};

}  // namespace heed::ui
