#include "engine/perception/tag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace heed {
namespace {

// A tag36h11 image warped so that its black square's corners (bottom-left,
// bottom-right, top-right, top-left as drawn) land on `corners` in a gray
// 640x480 view.
cv::Mat SyntheticTagView(int id, const std::array<cv::Point2f, 4>& corners) {
  apriltag_family_t* family = tag36h11_create();
  image_u8_t* tag = apriltag_to_image(family, id);
  cv::Mat small(tag->height, tag->width, CV_8U, tag->buf, tag->stride);
  cv::Mat tag_image = small.clone();  // 10x10 cells: 1-cell white border around the 8x8 black square
  image_u8_destroy(tag);
  tag36h11_destroy(family);
  // The black square's corners in the tag image's pixel coordinates (pixel
  // centres at integers, so cell 1's outer edge is at 0.5).
  const std::array<cv::Point2f, 4> source = {cv::Point2f(0.5, 8.5), cv::Point2f(8.5, 8.5),
                                             cv::Point2f(8.5, 0.5), cv::Point2f(0.5, 0.5)};
  const cv::Mat h = cv::getPerspectiveTransform(source.data(), corners.data());
  cv::Mat view(480, 640, CV_8U, cv::Scalar(200));
  cv::warpPerspective(tag_image, view, h, view.size(), cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
  return view;
}

TEST(TagDetector, FindsAWarpedTagWithItsIdAndCornersInOrder) {
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(210, 330), cv::Point2f(390, 310),
                                              cv::Point2f(400, 140), cv::Point2f(230, 150)};
  TagDetector detector;
  const std::vector<TagDetection> found = detector.Detect(SyntheticTagView(42, corners));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 42);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(found[0].corners_px[k].x(), corners[k].x, 1.5) << "corner " << k;
    EXPECT_NEAR(found[0].corners_px[k].y(), corners[k].y, 1.5) << "corner " << k;
  }
  EXPECT_GT(found[0].decision_margin, 20);
}

TEST(TagDetector, RegionsFindOnlyTheTagsInsideWithWholeImageCorners) {
  // Two tags in one view: one inside the window, one outside it.
  const std::array<cv::Point2f, 4> a = {cv::Point2f(60, 160), cv::Point2f(160, 150), cv::Point2f(165, 60),
                                        cv::Point2f(70, 55)};
  const std::array<cv::Point2f, 4> b = {cv::Point2f(420, 420), cv::Point2f(540, 410), cv::Point2f(530, 300),
                                        cv::Point2f(425, 310)};
  cv::Mat view = SyntheticTagView(7, a);
  cv::Mat second = SyntheticTagView(300, b);
  cv::Mat mask = second != 200;
  second.copyTo(view, mask);
  TagDetector detector;
  const std::vector<TagDetection> whole = detector.Detect(view);
  ASSERT_EQ(whole.size(), 2u);
  // Two overlapping windows around tag 300 (merged, so it is found once)
  // and one off both tags.
  const std::vector<TagDetection> found =
      detector.DetectInRegions(view, {cv::Rect(390, 280, 120, 170), cv::Rect(450, 270, 130, 180),
                                      cv::Rect(250, 200, 60, 60), cv::Rect(700, 0, 50, 50)});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 300);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(found[0].corners_px[k].x(), b[k].x, 1.5) << "corner " << k;
    EXPECT_NEAR(found[0].corners_px[k].y(), b[k].y, 1.5) << "corner " << k;
    // In whole-image pixels, as the whole-image pass gives them.
    EXPECT_NEAR(found[0].corners_px[k].x(), whole[1].corners_px[k].x(), 0.1) << "corner " << k;
    EXPECT_NEAR(found[0].corners_px[k].y(), whole[1].corners_px[k].y(), 0.1) << "corner " << k;
  }
  EXPECT_TRUE(detector.DetectInRegions(view, {}).empty());
}

TEST(TagDetector, AWindowAtAnyOffsetThresholdsAsTheWholeImage) {
  // A blurred, noisy, low-contrast tag: its binary image depends on the
  // library's 4x4 threshold tiles. Windows whose corner falls anywhere
  // relative to those tiles must find it with the whole image's corners
  // (to the library's float precision). Unaligned windows moved them by up
  // to a few hundredths of a pixel here, and on task1-sloppy-r4 found a
  // half-covered face the whole frame does not.
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(301.3, 262.7), cv::Point2f(335.9, 258.1),
                                              cv::Point2f(333.2, 223.4), cv::Point2f(299.6, 227.9)};
  cv::Mat view = SyntheticTagView(91, corners);
  cv::GaussianBlur(view, view, cv::Size(0, 0), 1.2);
  view.convertTo(view, CV_8U, 0.4, 90);
  cv::Mat noise(view.size(), CV_8U);
  cv::randn(noise, 0, 6);
  cv::Mat noisy;
  cv::add(view, noise, noisy, cv::noArray(), CV_8U);
  cv::subtract(noisy, cv::Scalar(3), noisy);
  TagDetector detector;
  const std::vector<TagDetection> whole = detector.Detect(noisy);
  ASSERT_EQ(whole.size(), 1u);
  for (int dy = 0; dy < 8; ++dy) {
    for (int dx = 0; dx < 8; ++dx) {
      const std::vector<TagDetection> found =
          detector.DetectInRegions(noisy, {cv::Rect(270 + dx, 195 + dy, 95, 95)});
      ASSERT_EQ(found.size(), 1u) << "offset " << dx << "," << dy;
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(found[0].corners_px[k].x(), whole[0].corners_px[k].x(), 1e-3)
            << dx << "," << dy << " corner " << k;
        EXPECT_NEAR(found[0].corners_px[k].y(), whole[0].corners_px[k].y(), 1e-3)
            << dx << "," << dy << " corner " << k;
      }
    }
  }
}

// A small tag (22 px) through a defocused webcam: Gaussian blur of 1.4 px,
// low contrast, noise. The library's decode sharpening (0.25, the default)
// reads its bits wrong; 1.0 reads it, with its corners.
TEST(TagDetector, DecodeSharpeningReadsASmallDefocusedTagTheDefaultMisses) {
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(300.4, 262.2), cv::Point2f(322.1, 259.3),
                                              cv::Point2f(320.6, 238.0), cv::Point2f(299.2, 240.9)};
  cv::Mat view = SyntheticTagView(91, corners);
  cv::GaussianBlur(view, view, cv::Size(0, 0), 1.4);
  const double contrast = 0.3;
  view.convertTo(view, CV_8U, contrast, 200 * (1 - contrast) + 10);
  cv::Mat noise(view.size(), CV_8U);
  cv::RNG rng(1);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat noisy;
  cv::add(view, noise, noisy, cv::noArray(), CV_8U);
  EXPECT_TRUE(TagDetector().Detect(noisy).empty());
  TagDetectorOptions sharpening;
  sharpening.decode_sharpening = 1.0;
  TagDetector detector(sharpening);
  const std::vector<TagDetection> found = detector.Detect(noisy);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 91);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(found[0].corners_px[k].x(), corners[k].x, 1.0) << "corner " << k;
    EXPECT_NEAR(found[0].corners_px[k].y(), corners[k].y, 1.0) << "corner " << k;
  }
}

// With quad_sigma set, the library blurs or sharpens the image it searches
// in place; the caller's frame (flow and the views read it after) must come
// back as it was.
TEST(TagDetector, BlursItsOwnCopyAndLeavesTheCallersFrameAlone) {
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(100, 200), cv::Point2f(200, 200),
                                              cv::Point2f(200, 100), cv::Point2f(100, 100)};
  cv::Mat view = SyntheticTagView(7, corners);
  cv::GaussianBlur(view, view, cv::Size(0, 0), 1.0);
  const cv::Mat before = view.clone();
  TagDetectorOptions sharpening;
  sharpening.quad_sigma = -1.0;
  TagDetector detector(sharpening);
  ASSERT_EQ(detector.Detect(view).size(), 1u);
  ASSERT_EQ(detector.DetectInRegions(view, {cv::Rect(60, 60, 180, 180)}).size(), 1u);
  EXPECT_EQ(cv::countNonZero(view != before), 0);
}

TEST(TagDetector, AcceptsBgrAndReturnsNothingForAnEmptyImage) {
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(100, 200), cv::Point2f(200, 200),
                                              cv::Point2f(200, 100), cv::Point2f(100, 100)};
  cv::Mat bgr;
  cv::cvtColor(SyntheticTagView(7, corners), bgr, cv::COLOR_GRAY2BGR);
  TagDetector detector;
  const auto found = detector.Detect(bgr);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 7);
  EXPECT_TRUE(detector.Detect(cv::Mat()).empty());
  EXPECT_TRUE(detector.Detect(cv::Mat(480, 640, CV_8U, cv::Scalar(128))).empty());
}

TEST(TagDetector, DecisionMarginThresholdDropsWeakDetections) {
  const std::array<cv::Point2f, 4> corners = {cv::Point2f(100, 200), cv::Point2f(200, 200),
                                              cv::Point2f(200, 100), cv::Point2f(100, 100)};
  TagDetectorOptions options;
  options.min_decision_margin = 1e9;
  TagDetector strict(options);
  EXPECT_TRUE(strict.Detect(SyntheticTagView(3, corners)).empty());
}

TEST(TagDetector, OptionsOutOfRangeThrowNamingTheField) {
  TagDetectorOptions options;
  options.quad_decimate = 0.5;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("quad_decimate"), std::string::npos);
  EXPECT_THROW(TagDetector{options}, std::invalid_argument);
  options = {};
  options.nthreads = 0;
  EXPECT_THROW(TagDetector{options}, std::invalid_argument);
}

}  // namespace
}  // namespace heed
