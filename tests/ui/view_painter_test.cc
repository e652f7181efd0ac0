#include "ui/view_painter.h"

#include <gtest/gtest.h>
#include <QColor>
#include <QImage>
#include <QPainter>

#include "engine/core/camera_model.h"

namespace heed::ui {
namespace {

const QColor kGrey(100, 100, 100);

// A hand-made frame: a uniform grey 640x480 camera image, nothing else.
FrameResult GreyFrame() {
  FrameResult frame;
  frame.frame = 42;
  for (int c = 0; c < 2; ++c) frame.image[c] = cv::Mat(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  return frame;
}

// Only what a test looks at: no saliency, caption or axes.
ViewStyle PlainStyle() {
  ViewStyle style;
  style.show_saliency = false;
  style.show_caption = false;
  style.show_axes = false;
  return style;
}

QImage Paint(const FrameResult& frame, int camera, const ViewStyle& style, QSize size = QSize(640, 480)) {
  QImage out(size, QImage::Format_RGB32);
  out.fill(Qt::black);
  QPainter painter(&out);
  PaintCameraView(&painter, out.rect(), frame, camera, style);
  return out;
}

int Distance(const QColor& a, const QColor& b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) + std::abs(a.blue() - b.blue());
}

TagDetection Square(int id, double x0, double y0, double side) {
  TagDetection tag;
  tag.id = id;
  tag.corners_px = {Eigen::Vector2d(x0, y0 + side), Eigen::Vector2d(x0 + side, y0 + side),
                    Eigen::Vector2d(x0 + side, y0), Eigen::Vector2d(x0, y0)};
  tag.center_px = Eigen::Vector2d(x0 + side / 2, y0 + side / 2);
  return tag;
}

TrackedBlock Block(int id, float x0, float y0, float side) {
  TrackedBlock block;
  block.id = id;
  block.ever_seen = true;
  block.seen_by = 2;
  block.image_hull[1] = {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
  return block;
}

TEST(PaintCameraView, TagOutlineWhereTheDetectionIs) {
  FrameResult frame = GreyFrame();
  frame.detections[0].push_back(Square(7, 200, 200, 40));
  const QImage out = Paint(frame, 0, PlainStyle());
  // On the outline's edges: the block-tag colour (cyan), far from the grey.
  for (QPoint p : {QPoint(220, 200), QPoint(200, 220), QPoint(240, 225), QPoint(215, 240)}) {
    const QColor c = out.pixelColor(p);
    EXPECT_GT(Distance(c, kGrey), 150) << p.x() << "," << p.y();
    EXPECT_GT(c.blue(), 150);
    EXPECT_GT(c.green(), 150);
  }
  // Inside and away from the tag: the camera image untouched.
  EXPECT_EQ(out.pixelColor(220, 222), kGrey);
  EXPECT_EQ(out.pixelColor(400, 400), kGrey);
  // The other camera has no detection: no outline there.
  EXPECT_EQ(Paint(frame, 1, PlainStyle()).pixelColor(220, 200), kGrey);
}

TEST(PaintCameraView, TableMarkersDrawnApartFromBlockTags) {
  FrameResult frame = GreyFrame();
  frame.detections[0].push_back(Square(3, 100, 100, 40));
  ViewStyle style = PlainStyle();
  style.marker_tags = {3};
  const QColor c = Paint(frame, 0, style).pixelColor(120, 100);
  EXPECT_GT(c.red(), 200);  // yellow, not cyan
  EXPECT_LT(c.blue(), 150);
}

TEST(PaintCameraView, ScalesIntoTheTargetKeepingAspect) {
  FrameResult frame = GreyFrame();
  frame.detections[0].push_back(Square(7, 200, 200, 40));
  // 1280x1200: the 640x480 image is scaled by 2 into 1280x960, centred
  // vertically (120 px of background above and below).
  const QImage out = Paint(frame, 0, PlainStyle(), QSize(1280, 1200));
  EXPECT_GT(Distance(out.pixelColor(440, 120 + 400), kGrey), 150);
  EXPECT_EQ(out.pixelColor(440, 120 + 440), kGrey);
  EXPECT_NE(out.pixelColor(640, 50), kGrey);  // letterbox, not image
}

TEST(PaintCameraView, BlockColourFollowsTrvOverAndUnderTheThreshold) {
  FrameResult frame = GreyFrame();
  frame.world.blocks.push_back(Block(1, 300, 300, 100));
  ViewStyle style = PlainStyle();
  style.trv_threshold = 10;
  frame.relevance.trv[1] = 2;  // under: not relevant
  const QColor under = Paint(frame, 1, style).pixelColor(350, 370);
  frame.relevance.trv[1] = 25;  // over: relevant
  frame.relevance.relevant = {1};
  const QColor over = Paint(frame, 1, style).pixelColor(350, 370);
  // Both tinted, the relevant one warm (red over blue), the other cool.
  EXPECT_GT(Distance(under, kGrey), 20);
  EXPECT_GT(Distance(over, kGrey), 20);
  EXPECT_LT(under.red() - under.blue(), 0) << under.name().toStdString();
  EXPECT_GT(over.red() - over.blue(), 60) << over.name().toStdString();
  // Outside the region: untouched.
  EXPECT_EQ(Paint(frame, 1, style).pixelColor(200, 370), kGrey);
}

// Pixels along the block's left edge that carry the outline colour.
int OutlinePixels(const QImage& out, const QColor& interior) {
  int n = 0;
  for (int y = 320; y < 390; ++y) {
    if (Distance(out.pixelColor(300, y), interior) > 60 && Distance(out.pixelColor(300, y), kGrey) > 60) ++n;
  }
  return n;
}

TEST(PaintCameraView, HiddenAndOneCameraBlocksAreDotted) {
  FrameResult frame = GreyFrame();
  frame.world.blocks.push_back(Block(1, 300, 300, 100));
  ViewStyle style = PlainStyle();
  const QImage seen = Paint(frame, 1, style);
  const QColor interior = seen.pixelColor(350, 370);
  const int solid = OutlinePixels(seen, interior);
  EXPECT_GT(solid, 60);
  frame.world.blocks[0].seen_by = 1;
  const int one_camera = OutlinePixels(Paint(frame, 1, style), interior);
  frame.world.blocks[0].seen_by = 0;
  frame.world.blocks[0].stale = true;
  const int hidden = OutlinePixels(Paint(frame, 1, style), interior);
  EXPECT_LT(one_camera, solid * 3 / 4);
  EXPECT_GT(one_camera, 5);
  EXPECT_LT(hidden, solid * 3 / 4);
}

// Pixels of the badge's yellow in the band above a block's region, where
// its label goes.
int BadgePixels(const QImage& out) {
  int n = 0;
  for (int y = 260; y < 300; ++y) {
    for (int x = 280; x < 600; ++x) {
      const QColor c = out.pixelColor(x, y);
      if (c.red() > 200 && c.green() > 180 && c.blue() < 120) ++n;
    }
  }
  return n;
}

TEST(PaintCameraView, RegisteredBlockGetsABadge) {
  FrameResult frame = GreyFrame();
  frame.world.blocks.push_back(Block(1, 300, 300, 100));
  frame.relevance.trv[1] = 1;
  EXPECT_EQ(BadgePixels(Paint(frame, 1, PlainStyle())), 0);
  frame.relevance.registered = {1};
  frame.relevance.relevant = {1};
  EXPECT_GT(BadgePixels(Paint(frame, 1, PlainStyle())), 40);
}

TEST(PaintCameraView, SaliencyOverlayFollowsTheStyle) {
  FrameResult frame = GreyFrame();
  frame.saliency[0] = cv::Mat(480, 640, CV_32F, cv::Scalar(0));
  frame.saliency[0](cv::Rect(100, 100, 50, 50)).setTo(1.0);
  ViewStyle style = PlainStyle();
  style.show_saliency = true;
  const QImage shown = Paint(frame, 0, style);
  EXPECT_GT(Distance(shown.pixelColor(125, 125), kGrey), 60);
  EXPECT_EQ(shown.pixelColor(300, 300), kGrey);  // no motion: untouched
  style.show_saliency = false;
  EXPECT_EQ(Paint(frame, 0, style).pixelColor(125, 125), kGrey);
}

TEST(PaintCameraView, WorldAxesProjectedFromTheCameraPose) {
  FrameResult frame = GreyFrame();
  ViewStyle style = PlainStyle();
  style.show_axes = true;
  CameraIntrinsics intrinsics;
  intrinsics.width_px = 640;
  intrinsics.height_px = 480;
  intrinsics.fx = intrinsics.fy = 500;
  intrinsics.cx = 320;
  intrinsics.cy = 240;
  style.intrinsics = {intrinsics, intrinsics};
  // Looking down at the table origin from 1 m above.
  const Rigid3d camera_from_world =
      CameraFromWorldLookAt(Eigen::Vector3d(0, -0.3, 1.0), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const QImage none = Paint(frame, 0, style);  // no pose yet: no axes
  frame.camera_from_world[0] = camera_from_world;
  const QImage out = Paint(frame, 0, style);
  Eigen::Vector2d origin, x_end;
  ASSERT_TRUE(ProjectToPixel(intrinsics, camera_from_world * Eigen::Vector3d::Zero(), &origin));
  ASSERT_TRUE(ProjectToPixel(intrinsics, camera_from_world * Eigen::Vector3d(0.1, 0, 0), &x_end));
  const Eigen::Vector2d mid = (origin + x_end) / 2;
  const QColor x_axis =
      out.pixelColor(static_cast<int>(std::lround(mid.x())), static_cast<int>(std::lround(mid.y())));
  EXPECT_GT(x_axis.red(), 180) << x_axis.name().toStdString();  // x is red
  EXPECT_LT(x_axis.green(), 140);
  EXPECT_EQ(none.pixelColor(static_cast<int>(std::lround(mid.x())), static_cast<int>(std::lround(mid.y()))),
            kGrey);
}

TEST(PaintCameraView, WithoutAnImageSaysSoAndDoesNotCrash) {
  FrameResult frame;  // keep_view off: no image, no detections
  const QImage out = Paint(frame, 0, PlainStyle());
  EXPECT_FALSE(out.isNull());
  const QImage bad = Paint(GreyFrame(), 5, PlainStyle());  // no such camera
  EXPECT_FALSE(bad.isNull());
}

TEST(ViewStyle, CheckNamesTheField) {
  ViewStyle style;
  std::string error;
  EXPECT_TRUE(style.Check(&error));
  style.saliency_opacity = 1.5;
  EXPECT_FALSE(style.Check(&error));
  EXPECT_NE(error.find("saliency_opacity"), std::string::npos);
  style = ViewStyle();
  style.trv_threshold = 0;
  EXPECT_FALSE(style.Check(&error));
  EXPECT_NE(error.find("trv_threshold"), std::string::npos);
}

TEST(TrvColor, WarmsTowardsTheThresholdAndJumpsOverIt) {
  const QColor cold = TrvColor(0, 10), near = TrvColor(9.9, 10), over = TrvColor(10.1, 10);
  EXPECT_LT(cold.red(), near.red());
  EXPECT_GT(cold.blue(), near.blue());
  EXPECT_NE(near, over);
  EXPECT_EQ(TrvColor(50, 10), over);
}

}  // namespace
}  // namespace heed::ui
