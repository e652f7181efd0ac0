#pragma once

#include <memory>

#include <QWidget>

#include "engine/pipeline/pipeline.h"
#include "ui/view_painter.h"

namespace heed::ui {

// One camera's view: the newest frame snapshot the pipeline published,
// drawn by PaintCameraView (the same code headless rendering uses). Holds a
// shared pointer to the immutable snapshot, so painting never waits for the
// pipeline and never sees a frame half-written.
class CameraView : public QWidget {
  Q_OBJECT

 public:
  // `camera` is 0 (left) or 1 (right); anything else paints a message.
  explicit CameraView(int camera, QWidget* parent = nullptr);

  int camera() const { return camera_; }
  const ViewStyle& style() const { return style_; }
  const std::shared_ptr<const FrameResult>& frame() const { return frame_; }

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 public slots:
  // Shows `frame` (null: an empty panel) at the next paint.
  void SetFrame(std::shared_ptr<const FrameResult> frame);
  // Overlay switches, opacity, threshold, intrinsics; the window title
  // follows the camera's name. A style failing Check is refused with a
  // warning naming the field, and the old one stays.
  void SetStyle(const ViewStyle& style);
  void SetSaliencyShown(bool shown);
  void SetSaliencyOpacity(double opacity);
  void SetTrvThreshold(double threshold);

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  int camera_;
  ViewStyle style_;
  std::shared_ptr<const FrameResult> frame_;
};

}  // namespace heed::ui
