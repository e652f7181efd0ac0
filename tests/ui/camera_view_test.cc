#include "ui/camera_view.h"

#include <gtest/gtest.h>
#include <QImage>
#include <QPainter>

namespace heed::ui {
namespace {

std::shared_ptr<FrameResult> OneTagFrame() {
  auto frame = std::make_shared<FrameResult>();
  frame->frame = 7;
  for (int c = 0; c < 2; ++c) frame->image[c] = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 100, 110));
  TagDetection tag;
  tag.id = 12;
  tag.corners_px = {Eigen::Vector2d(100, 140), Eigen::Vector2d(140, 140), Eigen::Vector2d(140, 100),
                    Eigen::Vector2d(100, 100)};
  frame->detections[1].push_back(tag);
  return frame;
}

// The widget draws exactly what PaintCameraView draws into an image of its
// size: the window and `heed render` show the teacher the same pixels.
TEST(CameraView, PaintsWhatThePainterPaints) {
  CameraView view(1);
  view.resize(800, 600);
  const auto frame = OneTagFrame();
  view.SetFrame(frame);
  const QImage shown = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QImage painted(view.size(), QImage::Format_RGB32);
  QPainter painter(&painted);
  PaintCameraView(&painter, painted.rect(), *frame, 1, view.style());
  painter.end();
  ASSERT_EQ(shown.size(), painted.size());
  EXPECT_EQ(shown, painted);
  EXPECT_EQ(view.windowTitle(), "right camera");
}

TEST(CameraView, RefusesABadStyleAndKeepsTheOldOne) {
  CameraView view(0);
  ViewStyle style;
  style.saliency_opacity = 0.3;
  view.SetStyle(style);
  style.saliency_opacity = 2.0;
  view.SetStyle(style);
  EXPECT_DOUBLE_EQ(view.style().saliency_opacity, 0.3);
  view.SetSaliencyShown(false);
  EXPECT_FALSE(view.style().show_saliency);
  view.SetTrvThreshold(25);
  EXPECT_DOUBLE_EQ(view.style().trv_threshold, 25);
}

TEST(CameraView, WithoutAFrameSaysSo) {
  CameraView view(0);
  view.resize(320, 240);
  const QImage shown = view.grab().toImage();
  EXPECT_FALSE(shown.isNull());
  view.SetFrame(OneTagFrame());
  view.SetFrame(nullptr);  // a new source: back to empty, no crash
  EXPECT_EQ(view.frame(), nullptr);
}

}  // namespace
}  // namespace heed::ui
