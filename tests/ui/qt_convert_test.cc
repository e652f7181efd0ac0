#include "ui/qt_convert.h"

#include <gtest/gtest.h>
#include <QColor>

namespace heed::ui {
namespace {

TEST(MatToQImage, KeepsBgrColoursAndOwnsItsPixels) {
  cv::Mat image(4, 6, CV_8UC3, cv::Scalar(0, 0, 0));
  image.at<cv::Vec3b>(1, 2) = cv::Vec3b(0, 0, 255);  // red in BGR
  image.at<cv::Vec3b>(3, 5) = cv::Vec3b(255, 0, 0);  // blue
  QImage q = MatToQImage(image);
  image.setTo(cv::Scalar(9, 9, 9));  // the QImage must not see this
  ASSERT_FALSE(q.isNull());
  EXPECT_EQ(q.width(), 6);
  EXPECT_EQ(q.height(), 4);
  EXPECT_EQ(QColor(q.pixel(2, 1)), QColor(255, 0, 0));
  EXPECT_EQ(QColor(q.pixel(5, 3)), QColor(0, 0, 255));
  EXPECT_EQ(QColor(q.pixel(0, 0)), QColor(0, 0, 0));
}

TEST(MatToQImage, GrayAndBgra) {
  cv::Mat gray(2, 2, CV_8UC1, cv::Scalar(77));
  EXPECT_EQ(QColor(MatToQImage(gray).pixel(1, 1)), QColor(77, 77, 77));
  cv::Mat bgra(2, 2, CV_8UC4, cv::Scalar(10, 20, 30, 255));
  EXPECT_EQ(QColor(MatToQImage(bgra).pixel(0, 1)), QColor(30, 20, 10));
}

TEST(MatToQImage, RefusesEmptyAndFloatWithAReason) {
  std::string error;
  EXPECT_TRUE(MatToQImage(cv::Mat(), &error).isNull());
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  error.clear();
  EXPECT_TRUE(MatToQImage(cv::Mat(3, 3, CV_32F, cv::Scalar(0.5)), &error).isNull());
  EXPECT_NE(error.find("8-bit"), std::string::npos) << error;
}

TEST(SaliencyToOverlay, AlphaFollowsSaliencyUpToOpacity) {
  cv::Mat saliency(2, 3, CV_32F, cv::Scalar(0));
  saliency.at<float>(0, 1) = 1.0f;
  saliency.at<float>(1, 2) = 0.5f;
  saliency.at<float>(1, 0) = 7.0f;  // out of range: clamped to 1
  const QImage overlay = SaliencyToOverlay(saliency, 0.5);
  ASSERT_FALSE(overlay.isNull());
  EXPECT_EQ(qAlpha(overlay.pixel(0, 0)), 0);  // no saliency: invisible
  EXPECT_NEAR(qAlpha(overlay.pixel(1, 0)), 128, 1);
  EXPECT_NEAR(qAlpha(overlay.pixel(0, 1)), 128, 1);
  EXPECT_NEAR(qAlpha(overlay.pixel(2, 1)), 64, 2);
  std::string error;
  EXPECT_TRUE(SaliencyToOverlay(cv::Mat(2, 2, CV_8U, cv::Scalar(1)), 0.5, &error).isNull());
  EXPECT_NE(error.find("CV_32F"), std::string::npos) << error;
}

// A camera image comes out as 32-bit RGB, the format Qt scales on its fast
// paths (the views draw every image scaled).
TEST(MatToQImage, ColourImagesAre32BitRgb) {
  const QImage q = MatToQImage(cv::Mat(3, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
#if Q_BYTE_ORDER == Q_LITTLE_ENDIAN
  EXPECT_EQ(q.format(), QImage::Format_RGB32);
#endif
  EXPECT_EQ(QColor(q.pixel(4, 2)), QColor(3, 2, 1));
}

// The part of the overlay with motion is the whole overlay's pixels there,
// with two transparent pixels around the motion where the map has them.
TEST(SaliencyOverlayPart, IsTheWholeOverlayWhereThereIsMotion) {
  cv::Mat saliency(40, 60, CV_32F, cv::Scalar(0));
  saliency(cv::Rect(20, 10, 6, 4)).setTo(0.7f);
  saliency.at<float>(15, 30) = 0.2f;
  const QImage whole = SaliencyToOverlay(saliency, 0.6);
  QRect region;
  const QImage part = SaliencyOverlayPart(saliency, 0.6, &region);
  ASSERT_FALSE(part.isNull());
  EXPECT_EQ(region, QRect(18, 8, 15, 10));  // x 20..30, y 10..15, and 2 px around
  ASSERT_EQ(part.size(), region.size());
  EXPECT_EQ(part, whole.copy(region));
  // Nothing outside it shows.
  for (int y = 0; y < whole.height(); ++y) {
    for (int x = 0; x < whole.width(); ++x) {
      if (!region.contains(x, y)) {
        ASSERT_EQ(qAlpha(whole.pixel(x, y)), 0) << x << "," << y;
      }
    }
  }
  // At the map's edge the margin stops there.
  saliency.setTo(0);
  saliency.at<float>(0, 59) = 1.0f;
  ASSERT_FALSE(SaliencyOverlayPart(saliency, 0.6, &region).isNull());
  EXPECT_EQ(region, QRect(57, 0, 3, 3));
}

TEST(SaliencyOverlayPart, AStillSceneHasNoneAndABadMapSaysWhy) {
  QRect region(1, 2, 3, 4);
  EXPECT_TRUE(SaliencyOverlayPart(cv::Mat(8, 8, CV_32F, cv::Scalar(0)), 0.6, &region).isNull());
  EXPECT_TRUE(region.isEmpty());
  std::string error;
  EXPECT_TRUE(SaliencyOverlayPart(cv::Mat(2, 2, CV_8U, cv::Scalar(1)), 0.5, &region, &error).isNull());
  EXPECT_NE(error.find("CV_32F"), std::string::npos) << error;
}

TEST(QImageToBgrMat, RoundTrip) {
  cv::Mat image(3, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  image.at<cv::Vec3b>(2, 4) = cv::Vec3b(200, 100, 50);
  const cv::Mat back = QImageToBgrMat(MatToQImage(image));
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0);
  EXPECT_TRUE(QImageToBgrMat(QImage()).empty());
}

}  // namespace
}  // namespace heed::ui
