#include "ui/camera_view.h"

#include <algorithm>
#include <string>

#include <QPainter>

namespace heed::ui {

CameraView::CameraView(int camera, QWidget* parent) : QWidget(parent), camera_(camera) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setToolTip(
      tr("Tag outlines (yellow: table markers, cyan: block tags); block regions coloured by TRV "
         "(thick: relevant, R: registered, dotted: hidden or seen by one camera); world axes x y z"));
  SetStyle(style_);
}

QSize CameraView::sizeHint() const { return QSize(640, 480); }

// Small enough that two views fit side by side at 1280x800 with the panels.
QSize CameraView::minimumSizeHint() const { return QSize(240, 180); }

void CameraView::SetFrame(std::shared_ptr<const FrameResult> frame) {
  if (frame == frame_) return;  // the frame on screen: nothing to draw again
  frame_ = std::move(frame);
  update();
}

void CameraView::SetStyle(const ViewStyle& style) {
  std::string error;
  if (!style.Check(&error)) {
    qWarning("CameraView %d: style refused, the old one stays: %s", camera_, error.c_str());
    return;
  }
  style_ = style;
  const int index = std::clamp(camera_, 0, 1);
  setWindowTitle(QString::fromStdString(style_.camera_names[index]) + " camera");
  setAccessibleName(windowTitle());
  update();
}

void CameraView::SetSaliencyShown(bool shown) {
  ViewStyle style = style_;
  style.show_saliency = shown;
  SetStyle(style);
}

void CameraView::SetSaliencyOpacity(double opacity) {
  ViewStyle style = style_;
  style.saliency_opacity = std::clamp(opacity, 0.0, 1.0);
  SetStyle(style);
}

void CameraView::SetTrvThreshold(double threshold) {
  ViewStyle style = style_;
  style.trv_threshold = threshold;
  SetStyle(style);
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  if (frame_) {
    PaintCameraView(&painter, rect(), *frame_, camera_, style_);
  } else {
    painter.fillRect(rect(), QColor(30, 31, 36));
    painter.setPen(QColor(160, 160, 170));
    painter.drawText(rect(), Qt::AlignCenter, windowTitle() + ": no frame yet");
  }
}

}  // namespace heed::ui
