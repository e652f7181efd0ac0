#include "engine/saliency/motion_saliency.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "tests/engine/saliency/synthetic_images.h"

namespace heed {
namespace {

// A still textured background with a textured square pasted at `top_left`.
cv::Mat SceneWithSquare(const cv::Mat& background, const cv::Mat& square, cv::Point top_left) {
  cv::Mat out = background.clone();
  square.copyTo(out(cv::Rect(top_left, square.size())));
  return out;
}

double MeanIn(const cv::Mat& map, const cv::Rect& rect) { return cv::mean(map(rect))[0]; }

TEST(MotionSaliency, MovingSquarePeaksInTheSquare) {
  const cv::Size size(320, 240);
  const cv::Mat background = Texture(size, 1, 2.0);
  const cv::Mat square = Texture(cv::Size(40, 40), 2, 1.5);
  cv::RNG rng(7);
  MotionSaliency saliency;
  SaliencyResult result;
  cv::Point top_left(120, 100);
  for (int frame = 0; frame < 6; ++frame) {
    result = saliency.Process(AddNoise(SceneWithSquare(background, square, top_left), 2.0, &rng));
    ASSERT_TRUE(result.status.ok()) << result.status.message();
    top_left.x += 3;  // 3 px/frame to the right
  }
  ASSERT_TRUE(result.has_motion_estimate);
  ASSERT_EQ(result.saliency.type(), CV_32F);
  ASSERT_EQ(result.saliency.size(), size);
  double max_value = 0;
  cv::Point max_at;
  cv::minMaxLoc(result.saliency, nullptr, &max_value, nullptr, &max_at);
  // The last square sits at top_left - (3, 0); allow the map's coarse (level
  // 4, 16 px) resolution around it.
  const cv::Rect last(top_left.x - 3, top_left.y, 40, 40);
  const cv::Rect around(last.x - 16, last.y - 16, last.width + 32, last.height + 32);
  EXPECT_TRUE(around.contains(max_at)) << "peak at " << max_at;
  EXPECT_NEAR(max_value, 1.0, 1e-6);  // faster than the reference: scaled by itself
  EXPECT_GT(MeanIn(result.saliency, last), 0.5);
  // Far from the square the map is near zero.
  EXPECT_LT(MeanIn(result.saliency, cv::Rect(0, 0, 60, 60)), 0.05);
  EXPECT_LT(MeanIn(result.saliency, cv::Rect(260, 180, 60, 60)), 0.05);
}

TEST(MotionSaliency, FlowAtACoarserLevelFindsTheSameMotionInInputPixels) {
  // flow_level 1: the flow on half-resolution frames, entering the pyramid
  // at level 1. The map peaks on the square as at level 0, and the flow
  // callers read is at the input size, in input pixels per frame.
  const cv::Size size(320, 240);
  const cv::Mat background = Texture(size, 1, 2.0);
  const cv::Mat square = Texture(cv::Size(40, 40), 2, 1.5);
  MotionSaliencyOptions coarse_options;
  coarse_options.flow_level = 1;
  MotionSaliency fine, coarse(coarse_options);
  SaliencyResult at0, at1;
  cv::Point top_left(120, 100);
  cv::RNG rng(7);
  for (int frame = 0; frame < 6; ++frame) {
    const cv::Mat image = AddNoise(SceneWithSquare(background, square, top_left), 2.0, &rng);
    at0 = fine.Process(image);
    at1 = coarse.Process(image);
    ASSERT_TRUE(at1.status.ok()) << at1.status.message();
    top_left.x += 4;
  }
  ASSERT_EQ(at1.saliency.size(), size);
  cv::Point peak0, peak1;
  cv::minMaxLoc(at0.saliency, nullptr, nullptr, nullptr, &peak0);
  cv::minMaxLoc(at1.saliency, nullptr, nullptr, nullptr, &peak1);
  EXPECT_LT(cv::norm(peak0 - peak1), 16.0) << peak0 << " vs " << peak1;
  const cv::Rect last(top_left.x - 4 + 8, top_left.y + 8, 24, 24);  // inside the last square
  EXPECT_GT(MeanIn(at1.saliency, last), 0.5)
      << "level 0: " << MeanIn(at0.saliency, last) << " flow0 " << cv::mean(fine.flow()(last)) << " flow1 "
      << cv::mean(coarse.flow()(last));
  EXPECT_LT(MeanIn(at1.saliency, cv::Rect(0, 0, 60, 60)), 0.05);
  ASSERT_EQ(coarse.flow().size(), size);
  const cv::Scalar flow_in_square = cv::mean(coarse.flow()(last));
  EXPECT_NEAR(flow_in_square[0], 4.0, 1.0);  // input px/frame to the right
  EXPECT_NEAR(flow_in_square[1], 0.0, 1.0);

  MotionSaliencyOptions too_coarse;
  too_coarse.flow_level = too_coarse.centre_level_min + 1;
  std::string error;
  EXPECT_FALSE(too_coarse.Check(&error));
  EXPECT_NE(error.find("flow_level"), std::string::npos);
}

TEST(MotionSaliency, PlainSquareOnPlainDeskPeaksInTheSquare) {
  // The simulator's case: a uniformly coloured block and hand on a plain
  // desk, where the flow is only measurable at the moving edges.
  const cv::Size size(320, 240);
  const cv::Mat desk(size, CV_8U, cv::Scalar(180));
  const cv::Mat square(40, 40, CV_8U, cv::Scalar(90));
  cv::RNG rng(9);
  MotionSaliency saliency;
  SaliencyResult result;
  cv::Point top_left(100, 100);
  for (int frame = 0; frame < 6; ++frame) {
    result = saliency.Process(AddNoise(SceneWithSquare(desk, square, top_left), 2.0, &rng));
    top_left += cv::Point(3, 2);
  }
  const cv::Rect last(top_left.x - 3, top_left.y - 2, 40, 40);
  double max_value = 0;
  cv::Point max_at;
  cv::minMaxLoc(result.saliency, nullptr, &max_value, nullptr, &max_at);
  const cv::Rect around(last.x - 16, last.y - 16, last.width + 32, last.height + 32);
  EXPECT_TRUE(around.contains(max_at)) << "peak at " << max_at;
  EXPECT_GT(MeanIn(result.saliency, last), 0.4);
  EXPECT_LT(MeanIn(result.saliency, cv::Rect(0, 0, 60, 60)), 0.05);
  EXPECT_LT(MeanIn(result.saliency, cv::Rect(260, 180, 60, 60)), 0.05);
}

TEST(MotionSaliency, StillNoisySceneIsFlatAndNearZero) {
  const cv::Size size(320, 240);
  for (int kind = 0; kind < 2; ++kind) {
    // kind 0: textured desk; kind 1: a plain desk (no texture, noise only).
    const cv::Mat background = kind == 0 ? Texture(size, 3, 2.0) : cv::Mat(size, CV_8U, cv::Scalar(180));
    cv::RNG rng(11);
    MotionSaliency saliency;
    double worst = 0;
    for (int frame = 0; frame < 8; ++frame) {
      const SaliencyResult result = saliency.Process(AddNoise(background, 2.0, &rng));
      ASSERT_TRUE(result.status.ok());
      double max_value = 0;
      cv::minMaxLoc(result.saliency, nullptr, &max_value);
      worst = std::max(worst, max_value);
    }
    EXPECT_LT(worst, 0.05) << "kind " << kind;
  }
}

// A webcam's brightness changes: auto exposure steps the whole frame, mains
// flicker under a rolling shutter puts moving bright and dark bands across it.
cv::Mat Brightened(const cv::Mat& gray, double gain, double flicker_depth, double phase) {
  cv::Mat out(gray.size(), CV_8U);
  for (int r = 0; r < gray.rows; ++r) {
    const double row_gain = gain * (1 - flicker_depth / 2 +
                                    flicker_depth / 2 * std::cos(2 * 3.14159265358979 * (r / 160.0) + phase));
    gray.row(r).convertTo(out.row(r), -1, row_gain);
  }
  return out;
}

TEST(MotionSaliency, ExposureStepsAndFlickerAreNotMotion) {
  const cv::Size size(640, 480);
  const cv::Mat background = Texture(size, 5, 2.0) * 0.7;
  const double gains[] = {1.0, 1.0, 1.12, 1.12, 0.95, 0.9, 1.05, 1.2};
  for (bool normalize : {true, false}) {
    MotionSaliencyOptions options;
    options.normalize_brightness = normalize;
    MotionSaliency saliency(options);
    cv::RNG rng(3);
    double worst = 0;
    for (int frame = 0; frame < 8; ++frame) {
      const cv::Mat image = Brightened(background, gains[frame], 0.2, 1.3 * frame);
      const SaliencyResult result = saliency.Process(AddNoise(image, 2.0, &rng));
      ASSERT_TRUE(result.status.ok());
      double max_value = 0;
      cv::minMaxLoc(result.saliency, nullptr, &max_value);
      worst = std::max(worst, max_value);
    }
    if (normalize) {
      EXPECT_LT(worst, 0.05);
    } else {
      EXPECT_GT(worst, 0.2) << "the test's brightness changes do light up the unnormalised channel";
    }
  }
}

TEST(MotionSaliency, AMovingSquareUnderFlickerStillPeaksInTheSquare) {
  const cv::Size size(640, 480);
  const cv::Mat background = Texture(size, 1, 2.0) * 0.7;
  const cv::Mat square = Texture(cv::Size(80, 80), 2, 1.5);
  cv::RNG rng(7);
  MotionSaliency saliency;
  SaliencyResult result;
  cv::Point top_left(240, 200);
  for (int frame = 0; frame < 6; ++frame) {
    const cv::Mat scene = SceneWithSquare(background, square, top_left);
    result =
        saliency.Process(AddNoise(Brightened(scene, frame % 2 ? 1.1 : 1.0, 0.2, 1.3 * frame), 2.0, &rng));
    ASSERT_TRUE(result.status.ok());
    top_left.x += 6;
  }
  double max_value = 0;
  cv::Point max_at;
  cv::minMaxLoc(result.saliency, nullptr, &max_value, nullptr, &max_at);
  const cv::Rect around(top_left.x - 6 - 32, top_left.y - 32, 80 + 64, 80 + 64);
  EXPECT_TRUE(around.contains(max_at)) << "peak at " << max_at;
  EXPECT_LT(MeanIn(result.saliency, cv::Rect(0, 0, 120, 120)), 0.05);
}

TEST(MotionSaliency, FirstFrameGivesZeroMap) {
  MotionSaliency saliency;
  const SaliencyResult result = saliency.Process(cv::Mat(120, 160, CV_8UC3, cv::Scalar(9, 9, 9)));
  ASSERT_TRUE(result.status.ok());
  EXPECT_FALSE(result.has_motion_estimate);
  EXPECT_EQ(cv::countNonZero(result.saliency), 0);
}

TEST(MotionSaliency, RejectsBadFrames) {
  MotionSaliency saliency;
  EXPECT_FALSE(saliency.Process(cv::Mat()).status.ok());
  EXPECT_FALSE(saliency.Process(cv::Mat(10, 10, CV_32F, cv::Scalar(0))).status.ok());
  ASSERT_TRUE(saliency.Process(cv::Mat(120, 160, CV_8U, cv::Scalar(9))).status.ok());
  const SaliencyResult changed = saliency.Process(cv::Mat(240, 320, CV_8U, cv::Scalar(9)));
  EXPECT_FALSE(changed.status.ok());
  EXPECT_NE(changed.status.message().find("size changed"), std::string::npos);
}

TEST(MotionSaliency, SlowMotionIsWeakerThanReferenceMotion) {
  // The absolute scale: a square moving at a quarter of the reference speed
  // (above the noise floor) is not stretched to saliency 1.
  const cv::Size size(320, 240);
  const cv::Mat background = Texture(size, 4, 2.0);
  const cv::Mat square = Texture(cv::Size(40, 40), 5, 1.5);
  MotionSaliencyOptions options;
  options.reference_motion_px = 6.0;
  MotionSaliency saliency(options);
  SaliencyResult result;
  for (int frame = 0; frame < 5; ++frame) {
    result = saliency.Process(SceneWithSquare(background, square, cv::Point(100 + 2 * frame, 90)));
  }
  double max_value = 0;
  cv::minMaxLoc(result.saliency, nullptr, &max_value);
  EXPECT_GT(max_value, 0.05);
  EXPECT_LT(max_value, 0.8);
  EXPECT_LT(result.relative_max, 1.0);
}

// Gaussian bumps of equal height at the given centres.
cv::Mat Bumps(cv::Size size, const std::vector<cv::Point>& centres, double height) {
  cv::Mat map = cv::Mat::zeros(size, CV_32F);
  for (const auto& c : centres) {
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const double r2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
        map.at<float>(y, x) += static_cast<float>(height * std::exp(-r2 / (2 * 2.0 * 2.0)));
      }
    }
  }
  return map;
}

TEST(NormalizeItti, PromotesOnePeakOverManyEqualPeaks) {
  const cv::Size size(64, 64);
  const cv::Mat one = Bumps(size, {{32, 32}}, 1.0);
  std::vector<cv::Point> many;
  for (int y = 8; y < 64; y += 16) {
    for (int x = 8; x < 64; x += 16) many.push_back({x, y});
  }
  const cv::Mat several = Bumps(size, many, 1.0);
  NormalizationOptions options;
  double one_max = 0, many_max = 0;
  cv::minMaxLoc(NormalizeItti(one, options), nullptr, &one_max);
  cv::minMaxLoc(NormalizeItti(several, options), nullptr, &many_max);
  EXPECT_NEAR(one_max, 1.0, 1e-5);  // M * (M - 0)^2 with M = 1
  EXPECT_LT(many_max, 0.01);        // m = M: (M - m)^2 = 0
  // One strong peak among weak ones keeps most of its weight.
  cv::Mat mixed = Bumps(size, {{32, 32}}, 1.0) + Bumps(size, {{8, 8}, {56, 56}}, 0.3);
  double mixed_max = 0;
  cv::minMaxLoc(NormalizeItti(mixed, options), nullptr, &mixed_max);
  EXPECT_NEAR(mixed_max, (1.0 - 0.3) * (1.0 - 0.3), 0.02);
}

TEST(NormalizeItti, ReferenceKeepsWeakMapsWeak) {
  const cv::Mat weak = Bumps(cv::Size(32, 32), {{16, 16}}, 0.1);
  NormalizationOptions options;
  double plain = 0, referenced = 0;
  cv::minMaxLoc(NormalizeItti(weak, options), nullptr, &plain);
  cv::minMaxLoc(NormalizeItti(weak, options, 1.0), nullptr, &referenced);
  EXPECT_NEAR(plain, 1.0, 1e-5);
  EXPECT_NEAR(referenced, 0.1, 1e-5);
  EXPECT_EQ(cv::countNonZero(NormalizeItti(cv::Mat::zeros(8, 8, CV_32F), options)), 0);
}

TEST(MotionSaliencyOptions, CheckNamesTheField) {
  MotionSaliencyOptions options;
  options.delta_max = 9;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("pyramid_levels"), std::string::npos);
  options = MotionSaliencyOptions();
  options.noise_floor_px = -1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("noise_floor_px"), std::string::npos);
  EXPECT_THROW(MotionSaliency{options}, std::invalid_argument);
}

TEST(MotionSaliencyOptions, FlowLevelFollowsTheImageWidth) {
  // Automatic (-1): the finest level at most flow_max_width_px wide, capped
  // at the finest level the channel reads (centre_level_min).
  MotionSaliencyOptions automatic;
  ASSERT_EQ(automatic.flow_level, -1);
  automatic.flow_max_width_px = 160;
  EXPECT_EQ(automatic.FlowLevelFor(160), 0);
  EXPECT_EQ(automatic.FlowLevelFor(320), 1);
  EXPECT_EQ(automatic.FlowLevelFor(640), 2);
  EXPECT_EQ(automatic.FlowLevelFor(1280), automatic.centre_level_min);  // capped
  automatic.flow_max_width_px = 320;
  EXPECT_EQ(automatic.FlowLevelFor(320), 0);
  EXPECT_EQ(automatic.FlowLevelFor(640), 1);
  EXPECT_EQ(automatic.FlowLevelFor(1280), 2);
  EXPECT_EQ(automatic.FlowLevelFor(1920), automatic.centre_level_min);  // capped
  MotionSaliencyOptions fixed;
  fixed.flow_level = 0;
  EXPECT_EQ(fixed.FlowLevelFor(1280), 0);
  fixed.flow_max_width_px = 4;
  std::string error;
  EXPECT_FALSE(fixed.Check(&error));
  EXPECT_NE(error.find("flow_max_width_px"), std::string::npos);
}

TEST(MotionSaliency, AutomaticLevelAtVgaIsTheCentreLevel) {
  // At 640x480 the automatic choice computes exactly what flow_level 2 (the
  // finest level the channel reads) does.
  const cv::Size size(640, 480);
  const cv::Mat background = Texture(size, 6, 2.0);
  const cv::Mat square = Texture(cv::Size(64, 64), 7, 1.5);
  MotionSaliencyOptions level2;
  level2.flow_level = 2;
  MotionSaliency automatic, fixed(level2);
  cv::RNG rng(3);
  for (int frame = 0; frame < 4; ++frame) {
    const cv::Mat image =
        AddNoise(SceneWithSquare(background, square, cv::Point(200 + 4 * frame, 200)), 2.0, &rng);
    const SaliencyResult a = automatic.Process(image);
    const SaliencyResult b = fixed.Process(image);
    ASSERT_TRUE(a.status.ok());
    EXPECT_EQ(cv::norm(a.saliency, b.saliency, cv::NORM_INF), 0.0) << "frame " << frame;
  }
  EXPECT_EQ(cv::norm(automatic.flow(), fixed.flow(), cv::NORM_INF), 0.0);
  EXPECT_EQ(automatic.flow_level(), 2);
}

TEST(MotionSaliency, FlowIsMadeAtTheInputSizeWhenAskedAndMatchesTheLevelFlow) {
  // flow() is the level flow (already in input px/frame) brought to the
  // input resolution on the first call after Process; a still frame after a
  // moving one gives a zero flow, not the last frame's.
  const cv::Size size(640, 480);
  const cv::Mat background = Texture(size, 6, 2.0);
  const cv::Mat square = Texture(cv::Size(64, 64), 7, 1.5);
  MotionSaliency saliency;
  cv::RNG rng(5);
  cv::Point top_left(200, 200);
  for (int frame = 0; frame < 4; ++frame) {
    saliency.Process(AddNoise(SceneWithSquare(background, square, top_left), 2.0, &rng));
    top_left.x += 6;
  }
  const cv::Mat& level_flow = saliency.level_flow();
  ASSERT_EQ(level_flow.size(), cv::Size(size.width >> 2, size.height >> 2));
  const cv::Mat flow = saliency.flow();
  ASSERT_EQ(flow.size(), size);
  ASSERT_EQ(flow.type(), CV_32FC2);
  cv::Mat expected;
  cv::resize(level_flow, expected, size, 0, 0, cv::INTER_LINEAR);
  EXPECT_EQ(cv::norm(flow, expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(saliency.flow().data, flow.data);  // made once per frame
  const cv::Rect inside(top_left.x - 6 + 16, top_left.y + 16, 32, 32);
  EXPECT_NEAR(cv::mean(flow(inside))[0], 6.0, 1.5);                        // input px/frame
  EXPECT_EQ(cv::norm(flow(cv::Rect(0, 0, 100, 100)), cv::NORM_INF), 0.0);  // outside the gate
  // The square stops: nothing changed, so the flow is zero everywhere.
  top_left.x -= 6;
  saliency.Process(AddNoise(SceneWithSquare(background, square, top_left), 2.0, &rng));
  EXPECT_LT(cv::norm(saliency.flow(), cv::NORM_INF), 1.0);
  EXPECT_LT(cv::mean(saliency.flow()(inside))[0], 0.5);
  MotionSaliencyOptions no_flow;
  no_flow.keep_flow = false;
  MotionSaliency without(no_flow);
  without.Process(background);
  without.Process(background);
  EXPECT_TRUE(without.flow().empty());
}

TEST(MotionSaliency, FlowOverTheGatesBoxFindsWhatTheWholeFrameFlowFinds) {
  // The flow computed over the change gate's box only (the default) gives
  // the same map as over the whole frame where it counts: the peak on the
  // square, the same motion in input pixels, nothing elsewhere.
  const cv::Size size(640, 480);
  const cv::Mat desk(size, CV_8U, cv::Scalar(180));
  const cv::Mat square = Texture(cv::Size(64, 64), 11, 1.5);
  MotionSaliencyOptions whole_frame;
  whole_frame.flow_crop_margin_px = -1;
  MotionSaliency cropped, whole(whole_frame);
  cv::RNG rng(12);
  cv::Point top_left(300, 150);
  SaliencyResult a, b;
  for (int frame = 0; frame < 5; ++frame) {
    const cv::Mat image = AddNoise(SceneWithSquare(desk, square, top_left), 2.0, &rng);
    a = cropped.Process(image);
    b = whole.Process(image);
    ASSERT_TRUE(a.status.ok()) << a.status.message();
    top_left += cv::Point(5, 3);
  }
  const cv::Rect square_at(top_left - cv::Point(5, 3), square.size());
  const cv::Rect around(square_at.x - 16, square_at.y - 16, square_at.width + 32,
                        square_at.height + 32);  // the map's level-4 (16 px) resolution
  cv::Point peak_a, peak_b;
  cv::minMaxLoc(a.saliency, nullptr, nullptr, nullptr, &peak_a);
  cv::minMaxLoc(b.saliency, nullptr, nullptr, nullptr, &peak_b);
  EXPECT_TRUE(around.contains(peak_a)) << peak_a;
  EXPECT_TRUE(around.contains(peak_b)) << peak_b;
  const cv::Rect last(square_at.x + 16, square_at.y + 16, 32, 32);
  EXPECT_GT(MeanIn(a.saliency, last), 0.5);
  EXPECT_GT(MeanIn(b.saliency, last), 0.5);
  EXPECT_NEAR(cv::mean(cropped.flow()(last))[0], cv::mean(whole.flow()(last))[0], 0.5);
  EXPECT_LT(MeanIn(a.saliency, cv::Rect(0, 300, 150, 150)), 0.05);
  // A still frame closes the gate everywhere: no flow, a zero map.
  const cv::Mat still = AddNoise(SceneWithSquare(desk, square, top_left - cv::Point(5, 3)), 2.0, &rng);
  const SaliencyResult none = cropped.Process(still);
  EXPECT_EQ(cv::norm(none.saliency, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(cropped.flow(), cv::NORM_INF), 0.0);
}

TEST(MotionSaliency, AMapTheCallerKeepsIsNotOverwrittenAndADroppedOneIsReused) {
  // The working buffers are reused from frame to frame (no allocation in the
  // steady state), but never under a map or flow a caller still holds.
  const cv::Size size(320, 240);
  const cv::Mat background = Texture(size, 8, 2.0);
  const cv::Mat square = Texture(cv::Size(40, 40), 9, 1.5);
  cv::RNG rng(4);
  MotionSaliency saliency;
  auto frame_at = [&](int x) {
    return AddNoise(SceneWithSquare(background, square, cv::Point(x, 100)), 2.0, &rng);
  };
  saliency.Process(frame_at(60));
  SaliencyResult kept = saliency.Process(frame_at(64));
  const cv::Mat kept_copy = kept.saliency.clone();
  const cv::Mat kept_flow = saliency.flow();
  const cv::Mat kept_flow_copy = kept_flow.clone();
  ASSERT_GT(cv::norm(kept_copy, cv::NORM_INF), 0.5);  // the square moved
  // The square jumps elsewhere: a different map, written beside the kept one.
  const SaliencyResult next = saliency.Process(frame_at(200));
  ASSERT_TRUE(next.status.ok());
  EXPECT_NE(next.saliency.data, kept.saliency.data);
  EXPECT_GT(cv::norm(next.saliency, kept_copy, cv::NORM_INF), 0.1);
  EXPECT_EQ(cv::norm(kept.saliency, kept_copy, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(kept_flow, kept_flow_copy, cv::NORM_INF), 0.0);
  // A map no one holds any more is the next frame's buffer.
  const uchar* dropped = next.saliency.data;
  SaliencyResult after;
  {
    SaliencyResult discard = saliency.Process(frame_at(204));
    dropped = discard.saliency.data;
  }
  after = saliency.Process(frame_at(208));
  EXPECT_EQ(after.saliency.data, dropped);
}

}  // namespace
}  // namespace heed
