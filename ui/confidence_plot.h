#pragma once

#include <deque>
#include <map>
#include <string>
#include <vector>

#include <QWidget>

#include "engine/pipeline/live_recognition.h"
#include "engine/pipeline/pipeline.h"

class QCheckBox;
class QCustomPlot;
class QCPAbstractItem;
class QCPGraph;
class QCPItemLine;
class QCPItemRect;
class QCPItemStraightLine;
class QCPItemText;
class QLabel;

namespace heed::ui {

struct ConfidencePlotOptions {
  // Frames of history kept; older ones are dropped as new ones come, so a
  // long session costs bounded memory and redraw time (default 3600, two
  // minutes at 30 fps).
  int history_frames = 3600;
  // Frames shown while the plot follows the newest frame (default 900,
  // 30 s at 30 fps). Zoom (wheel) and pan (drag) leave following; a
  // double click returns to it.
  int view_frames = 900;
  // The confidence axis: logarithmic (default), so a model peaking at 45
  // reads beside one peaking at 3741 (eq. 2's confidences span three
  // decades within one task), or linear. The teacher switches it with the
  // plot's "log scale" box.
  bool log_scale = true;
  // The legend, in a row above the plot area (default shown); the plot's
  // "legend" box hides it.
  bool show_legend = true;
  // Remember the teacher's choice of scale and legend between sessions
  // (QSettings keys "plot/log_scale" and "plot/legend", which then win over
  // the two fields above). Off by default, for tests and headless
  // rendering, so they do not depend on what a person chose before.
  bool use_settings = false;
  // False, naming the field, unless 0 < view_frames <= history_frames.
  bool Check(std::string* error) const;
};

// The paper's Fig. 5, live: one line per inverse model ("moveUp(1)",
// "placeRightOf(1,4)") with its eq. (2) confidence over frames. Each frame
// first brings the zero-lag (provisional) confidences of its newest frame
// (FrameResult::live); when the lagged recogniser reports an older frame
// (FrameResult::hammer), its confirmed values replace the provisional ones
// there, and the span still provisional is shaded. Each action is marked at
// its model's peak and labelled; implied actions sit apart on the axis as
// hollow diamonds, provisional ones are hollow circles labelled "?", pending
// ones grey; labels are placed apart from each other and from every marker,
// with a leader line when moved off their peak. A vertical cursor shows the
// frame on screen. Above the plot, a row holds the scale switch (log or
// linear), the legend switch and a readout of every model's value at the
// frame under the mouse (at the cursor's frame when the mouse is not over
// the plot); the legend is a row of its own between them and the plot area,
// never over the curves. Drawn with QCustomPlot (docs/plotting.md has the
// measurements behind the choice).
class ConfidencePlot : public QWidget {
  Q_OBJECT

 public:
  // Throws std::invalid_argument when the options fail Check.
  explicit ConfidencePlot(QWidget* parent = nullptr, ConfidencePlotOptions options = {});
  ~ConfidencePlot() override;

  // What is drawn for an action.
  struct ActionMark {
    std::string label;  // "moveUp(1)"
    double frame = 0;   // where the marker sits: its model's peak
    double confidence = 0;
    LiveActionStatus status = LiveActionStatus::kConfirmed;
    bool implied = false;
    bool pending = false;
  };

  // Oldest and newest frame held (-1 when empty).
  int first_frame() const;
  int last_frame() const;
  // The newest frame whose values the lagged recogniser confirmed (-1: none).
  int last_confirmed_frame() const { return last_confirmed_; }
  // A model's value at a frame (0 when it had none or the frame is not held).
  double ValueAt(const std::string& model, int frame) const;
  // The models in the legend (non-zero somewhere in the history), sorted.
  std::vector<std::string> LegendModels() const;
  const std::vector<ActionMark>& marks() const { return marks_; }
  int cursor_frame() const { return cursor_frame_; }
  bool following() const { return following_; }
  // The plot itself, for tests that map values to pixels.
  QCustomPlot* custom_plot() const { return plot_; }
  bool log_scale() const { return log_scale_; }
  bool legend_shown() const { return legend_shown_; }
  QCheckBox* log_scale_box() const { return log_box_; }
  QCheckBox* legend_box() const { return legend_box_; }
  // The frame under the mouse (-1 when the mouse is not over the plot).
  int hover_frame() const { return hover_frame_; }
  // The readout's text, plain: "frame 412: moveLeft(3) 1035.0, moveUp(3)
  // 12.4" (the hovered frame, else the cursor's).
  QString readout() const;
  // Each peak label's box in the plot's pixels, as last laid out (one per
  // mark in view, in marks() order; empty boxes for marks out of view).
  const std::vector<QRectF>& label_boxes() const { return label_boxes_; }

  QSize sizeHint() const override { return QSize(800, 260); }
  QSize minimumSizeHint() const override { return QSize(300, 160); }

 public slots:
  // One pipeline frame: its live confidences (provisional) and, when the
  // lag has filled, the confirmed confidences of hammer.frame. Before the
  // live view exists (live.frame < 0), hammer's values alone are drawn.
  void AddFrame(const FrameResult& frame);
  // The actions to mark (FrameResult::live.actions, or the reviewed task).
  void SetActions(const std::vector<LiveAction>& actions);
  // The frame on screen; when outside the visible range while not
  // following, the view pans to it. -1 hides the cursor.
  void SetCursorFrame(int frame);
  // Back to following the newest frame (what a double click does).
  void Follow();
  void Clear();
  // The confidence axis logarithmic or linear; remembered when use_settings.
  void SetLogScale(bool log);
  // The legend row shown or hidden; remembered when use_settings.
  void SetLegendShown(bool shown);
  // Applies pending changes and repaints now (normally done at the next
  // event loop turn, coalescing many AddFrame calls into one redraw).
  void Flush();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct FrameValues {
    std::map<std::string, double> confidence;  // non-zero values only
    bool confirmed = false;
  };
  void Put(int frame, const std::map<std::string, double>& confidence, bool confirmed);
  // The data changed: rebuild the curves and marks, and replot, once at
  // the next event loop turn (or at the next paint, if that comes first).
  void ScheduleFlush();
  // Only what is drawn over the curves changed (the cursor, the hover
  // line): replot once, as ScheduleFlush does, without a rebuild.
  void ScheduleReplot();
  void Rebuild();
  void RebuildMarks();
  // Places the peak labels in pixels, once the plot's layout is known
  // (QCustomPlot::afterLayout, inside every replot).
  void LayoutPeakLabels();
  void UpdateLegendWrap();
  void UpdateReadout();
  void SetHover(int frame);
  // A value as drawn: on the log axis, values under its floor sit on it.
  double Drawn(double value) const;
  QColor ColorOf(const std::string& model);

  ConfidencePlotOptions options_;
  QCustomPlot* plot_ = nullptr;
  std::deque<FrameValues> frames_;  // frames_[i] is frame first_ + i
  // Each model's values over the frames held, frame by frame (zeros
  // included), kept with frames_ by Put: the curves are rebuilt from these
  // without a look-up per model and frame.
  struct Series {
    std::deque<double> values;  // values[i] is frame first_ + i
    int nonzero = 0;            // frames with a non-zero value
  };
  std::map<std::string, Series> series_;
  int first_ = 0;
  int last_confirmed_ = -1;
  std::vector<LiveAction> actions_;
  std::vector<ActionMark> marks_;
  std::map<std::string, QCPGraph*> graphs_;
  std::map<std::string, QColor> colors_;
  QCPGraph* confirmed_marks_ = nullptr;
  QCPGraph* provisional_marks_ = nullptr;
  QCPGraph* implied_marks_ = nullptr;
  QCPGraph* pending_marks_ = nullptr;
  QCPItemRect* provisional_span_ = nullptr;
  QCPAbstractItem* provisional_caption_ = nullptr;
  std::vector<QCPAbstractItem*> labels_;  // every item of the marks' labels
  struct PeakLabel {
    QCPAbstractItem* anchor = nullptr;  // at the mark, in plot coordinates
    QCPItemText* text = nullptr;
    QCPItemLine* leader = nullptr;
    QSizeF size;  // the text's box in pixels (its font's metrics)
  };
  // The marks drawn by the items above were made on the log axis (or not).
  bool marks_log_scale_ = true;
  std::vector<PeakLabel> peak_labels_;  // one per mark
  std::vector<QRectF> label_boxes_;
  QCPItemStraightLine* cursor_ = nullptr;
  QCPItemStraightLine* hover_line_ = nullptr;
  int cursor_frame_ = -1;
  int hover_frame_ = -1;
  bool log_scale_ = true;
  bool legend_shown_ = true;
  QCheckBox* log_box_ = nullptr;
  QCheckBox* legend_box_ = nullptr;
  QLabel* readout_ = nullptr;
  bool following_ = true;
  bool dirty_ = false;
  bool replot_pending_ = false;
  bool flush_scheduled_ = false;
};

}  // namespace heed::ui
