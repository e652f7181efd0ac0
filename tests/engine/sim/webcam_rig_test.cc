#include "engine/sim/webcam_rig.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/sim/camera_effects.h"
#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/scenario.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

Scenario Task1() {
  return testing::LoadScenarioOrThrow(std::string(HEED_SOURCE_DIR) +
                                      "/resources/scenarios/task1-example.json");
}

// Without noise or motion blur, so that effects can be compared exactly.
Scenario Quiet() {
  Scenario s = Task1();
  s.imaging.noise_sigma = 0;
  s.imaging.motion_blur = false;
  return s;
}

double MeanGray(const cv::Mat& bgr) {
  const cv::Scalar m = cv::mean(bgr);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// The frame where the held block moves fastest across camera 0's image.
int FastestFrame(const Demonstrator& demonstrator, DeskRenderer* renderer, double fps) {
  int best = 0;
  double best_travel = 0;
  for (int f = 1; f + 1 < demonstrator.frame_count(); f += 3) {
    const DeskState a = demonstrator.StateAt((f - 0.5) / fps);
    const DeskState b = demonstrator.StateAt((f + 0.5) / fps);
    if (a.held_block < 0) continue;
    const double travel = renderer->ImageTravelPx(0, a, b);
    if (travel > best_travel) {
      best_travel = travel;
      best = f;
    }
  }
  return best;
}

TEST(WebcamRig, WithoutEffectsItGivesTheRenderersFramesExactly) {
  const Scenario s = Task1();
  const Demonstrator demonstrator(s);
  DeskRenderer rig_renderer(s);
  DeskRenderer plain(s);
  WebcamRig rig(s, demonstrator, &rig_renderer);
  for (int frame : {0, 100, 101, 300}) {
    const WebcamFrame taken = rig.Render(frame);
    for (int c = 0; c < 2; ++c) {
      EXPECT_FALSE(taken.dropped[c]);
      EXPECT_DOUBLE_EQ(taken.t_s[c], frame / s.fps);
      EXPECT_EQ(cv::norm(taken.image[c], plain.RenderFrame(c, frame, demonstrator), cv::NORM_INF), 0.0)
          << "frame " << frame << " camera " << c;
    }
  }
}

TEST(WebcamRig, RenderExposurePlusNoiseIsRenderFrame) {
  const Scenario s = Task1();
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  const int frame = 200;
  const cv::Mat a =
      renderer.AddSensorNoise(1, frame, renderer.RenderExposure(1, frame / s.fps, demonstrator));
  EXPECT_EQ(cv::norm(a, renderer.RenderFrame(1, frame, demonstrator), cv::NORM_INF), 0.0);
}

TEST(WebcamRig, MjpegFramesDifferFromTheCleanOnesWithBlockArtefacts) {
  Scenario s = Quiet();
  const Demonstrator demonstrator(s);
  DeskRenderer clean_renderer(s);
  const cv::Mat clean = clean_renderer.RenderFrame(0, 150, demonstrator);
  s.imaging.compression.codec = CompressionSpec::Codec::kMjpeg;
  s.imaging.compression.quality = 20;
  DeskRenderer renderer(s);
  WebcamRig rig(s, demonstrator, &renderer);
  const cv::Mat jpeg = rig.Render(150).image[0];
  ASSERT_EQ(jpeg.size(), clean.size());
  EXPECT_GT(cv::norm(jpeg, clean, cv::NORM_L1) / clean.total(), 1.0);
  // The JPEG's 8x8 blocks: steps between neighbouring columns are larger
  // across block boundaries (columns 8k-1 | 8k) than inside the blocks,
  // which the clean frame's content, not aligned to any grid, does not show.
  auto blockiness = [](const cv::Mat& bgr) {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    double at_boundary = 0, inside = 0;
    int n_boundary = 0, n_inside = 0;
    for (int v = 0; v < gray.rows; ++v) {
      for (int u = 1; u < gray.cols; ++u) {
        const double step = std::abs(gray.at<uchar>(v, u) - gray.at<uchar>(v, u - 1));
        if (u % 8 == 0) {
          at_boundary += step;
          ++n_boundary;
        } else {
          inside += step;
          ++n_inside;
        }
      }
    }
    return (at_boundary / n_boundary) / std::max(1e-9, inside / n_inside);
  };
  EXPECT_LT(blockiness(clean), 1.1);
  EXPECT_GT(blockiness(jpeg), 1.25 * blockiness(clean));
  EXPECT_GT(rig.link_bytes(0), 0);
}

TEST(WebcamRig, H264FramesComeBackAtTheBitrate) {
  Scenario s = Quiet();
  s.imaging.noise_sigma = 2;
  s.imaging.compression.codec = CompressionSpec::Codec::kH264;
  s.imaging.compression.bitrate_kbps = 400;
  s.imaging.compression.gop = 15;
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  DeskRenderer clean_renderer(s);
  WebcamRig rig(s, demonstrator, &renderer);
  const int frames = 60;
  double error = 0;
  for (int f = 0; f < frames; ++f) {
    const WebcamFrame taken = rig.Render(f);
    ASSERT_EQ(taken.image[0].size(), cv::Size(640, 480));
    error += cv::norm(taken.image[0], clean_renderer.RenderFrame(0, f, demonstrator), cv::NORM_L1) /
             taken.image[0].total();
  }
  EXPECT_GT(error / frames, 0.5);  // not the clean frames
  // Two seconds at 400 kbit/s is 100 kB; rate control keeps it near that.
  const double kbps = rig.link_bytes(0) * 8.0 / 1000.0 / (frames / s.fps);
  EXPECT_GT(kbps, 200.0);
  EXPECT_LT(kbps, 800.0);
}

TEST(WebcamRig, RollingShutterRowsAreRenderedAtTheirOwnTimes) {
  Scenario s = Quiet();
  s.imaging.rolling_shutter_s = 0.03;
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  DeskRenderer reference(s);
  const int frame = FastestFrame(demonstrator, &reference, s.fps);
  WebcamRig rig(s, demonstrator, &renderer);
  const cv::Mat image = rig.Render(frame).image[0];
  const int bands = rig.last_bands(0);
  ASSERT_GT(bands, 2) << "the held block moves fast at frame " << frame;
  const int rows = image.rows;
  const double t = frame / s.fps;
  // Each band equals the global-shutter exposure at its rows' time.
  for (int b : {0, bands - 1}) {
    const int r0 = b * rows / bands, r1 = (b + 1) * rows / bands;
    const double tb = RowTime(t, 0.03, (r0 + r1 - 1) / 2, rows);
    const cv::Mat at_tb = reference.AddSensorNoise(0, frame, reference.RenderExposure(0, tb, demonstrator));
    EXPECT_EQ(cv::norm(image.rowRange(r0, r1), at_tb.rowRange(r0, r1), cv::NORM_INF), 0.0) << "band " << b;
  }
  // And it is not the global shutter's frame: the moving block is skewed.
  const cv::Mat global = reference.RenderFrame(0, frame, demonstrator);
  EXPECT_GT(cv::norm(image, global, cv::NORM_L1), 0.0);
  // Where the held block's top tag is, top and bottom of the readout: a
  // row lower in the image sees it later, by the readout's share of the
  // motion, as the truth at those times says.
  const DeskState early = demonstrator.StateAt(t - 0.015);
  const DeskState late = demonstrator.StateAt(t + 0.015);
  EXPECT_GT(reference.ImageTravelPx(0, early, late), 2.0);
}

TEST(WebcamRig, FlickerScalesEachRowByTheMainsCosineAtItsTime) {
  Scenario s = Quiet();
  s.imaging.rolling_shutter_s = 0.03;
  s.imaging.flicker.on = true;
  s.imaging.flicker.hz = 100;
  s.imaging.flicker.depth = 0.3;
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  Scenario plain = Quiet();
  DeskRenderer clean_renderer(plain);
  WebcamRig rig(s, demonstrator, &renderer);
  const cv::Mat image = rig.Render(0).image[0];
  const cv::Mat clean = clean_renderer.RenderFrame(0, 0, demonstrator);
  // Row means against the clean frame's: 3 flicker periods over the readout.
  double lo = 10, hi = 0;
  for (int r = 20; r < image.rows - 20; r += 7) {
    const double ratio = MeanGray(image.row(r)) / std::max(1.0, MeanGray(clean.row(r)));
    const double expected = FlickerGain(s.imaging.flicker, RowTime(0.0, 0.03, r, image.rows));
    EXPECT_NEAR(ratio, expected, 0.02) << "row " << r;
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  EXPECT_GT(hi - lo, 0.25);
}

TEST(WebcamRig, VignettingDarkensTheCornersAndDefocusBlurs) {
  Scenario s = Quiet();
  s.imaging.vignetting = 0.5;
  s.imaging.defocus_px = 1.5;
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  DeskRenderer clean_renderer(Quiet());
  WebcamRig rig(s, demonstrator, &renderer);
  const cv::Mat image = rig.Render(0).image[0];
  const cv::Mat clean = clean_renderer.RenderFrame(0, 0, demonstrator);
  const cv::Rect corner(0, 0, 8, 8), centre(316, 236, 8, 8);
  EXPECT_NEAR(MeanGray(image(corner)) / MeanGray(clean(corner)), 0.5, 0.05);
  EXPECT_NEAR(MeanGray(image(centre)) / MeanGray(clean(centre)), 1.0, 0.03);
  auto sharpness = [](const cv::Mat& bgr) {
    cv::Mat gray, lap;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    cv::Laplacian(gray, lap, CV_32F);
    cv::Scalar mean, dev;
    cv::meanStdDev(lap, mean, dev);
    return dev[0];
  };
  EXPECT_LT(sharpness(image), 0.6 * sharpness(clean));
}

TEST(WebcamRig, AutoExposureBringsALightChangeBackToItsTarget) {
  Scenario s = Quiet();
  EventSpec lamp;
  lamp.kind = EventSpec::Kind::kLight;
  lamp.at_s = 0.0;
  lamp.duration_s = 0.1;
  lamp.has_ambient = true;
  lamp.ambient = 0.05;
  lamp.has_light_dir = true;
  lamp.light_dir = Eigen::Vector3d(1.0, 0.0, 0.4);
  s.events = {lamp};
  const Demonstrator demonstrator(s);
  const double lamp_s = demonstrator.step_timings().front().begin_s;
  const int before = static_cast<int>(lamp_s * s.fps) - 2;
  const int after = static_cast<int>((lamp_s + 0.1) * s.fps) + 2;
  ASSERT_GT(before, 3);
  // Without auto exposure the frame stays darker (a blind drawn: less
  // ambient light, the lamp low at the side).
  DeskRenderer fixed_renderer(s);
  WebcamRig fixed(s, demonstrator, &fixed_renderer);
  const double fixed_before = MeanGray(fixed.Render(before).image[0]);
  const double fixed_after = MeanGray(fixed.Render(after + 40).image[0]);
  EXPECT_LT(fixed_after, fixed_before * 0.8);
  // With it, the gain falls back towards the target mean.
  s.imaging.auto_exposure.on = true;
  s.imaging.auto_exposure.target = 0.4;
  s.imaging.auto_exposure.rate = 0.2;
  DeskRenderer renderer(s);
  WebcamRig rig(s, demonstrator, &renderer);
  const double at_before = MeanGray(rig.Render(before).image[0]);
  EXPECT_NEAR(at_before / 255.0, 0.4, 0.03);
  const double jump = MeanGray(rig.Render(after).image[0]);
  EXPECT_LT(jump, at_before * 0.9);  // the change shows before the gain follows
  const double settled = MeanGray(rig.Render(after + 40).image[0]);
  EXPECT_NEAR(settled / 255.0, 0.4, 0.03);
  EXPECT_GT(rig.last_gain(0), 1.2);
}

TEST(WebcamRig, DroppedFramesAreMissingAndTimesCarryTheOffsets) {
  Scenario s = Task1();
  s.cameras[1].time_offset_s = 0.02;
  s.cameras[1].drop_rate = 0.2;
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  WebcamRig rig(s, demonstrator, &renderer);
  int dropped = 0;
  const int frames = 150;
  for (int f = 0; f < frames; ++f) {
    const bool predicted = rig.Dropped(1, f);
    const WebcamFrame taken = rig.Render(f);
    EXPECT_FALSE(taken.dropped[0]);
    EXPECT_EQ(taken.dropped[1], predicted);
    EXPECT_EQ(taken.image[1].empty(), taken.dropped[1]);
    EXPECT_NEAR(taken.t_s[0], f / s.fps, 1e-12);
    EXPECT_NEAR(taken.t_s[1], f / s.fps + 0.02, 1e-12);
    dropped += taken.dropped[1] ? 1 : 0;
  }
  EXPECT_FALSE(rig.Dropped(1, 0));
  EXPECT_GT(dropped, frames * 0.1);
  EXPECT_LT(dropped, frames * 0.3);
}

TEST(WebcamRig, AKnockedCameraMovesAndItsTruthFollows) {
  Scenario s = Quiet();
  EventSpec bump;
  bump.kind = EventSpec::Kind::kCameraBump;
  bump.camera = 0;
  bump.at_s = 1.0;
  bump.duration_s = 0.3;
  bump.rotate_deg = Eigen::Vector3d(0, 2.0, 0);
  bump.shift_m = Eigen::Vector3d(0.01, 0, 0);
  s.events = {bump};
  const Demonstrator demonstrator(s);
  DeskRenderer renderer(s);
  WebcamRig rig(s, demonstrator, &renderer);
  const double begin = demonstrator.step_timings().front().begin_s + 1.0;
  const int before = static_cast<int>(begin * s.fps) - 3;
  const int after = static_cast<int>((begin + 0.3) * s.fps) + 3;
  const DeskState still = demonstrator.StateAt(0);
  rig.Render(before);
  const std::vector<TagView> views_before = renderer.TagViews(0, still);
  const cv::Mat image_before = rig.Render(before).image[0];
  const WebcamFrame later = rig.Render(after);
  const std::vector<TagView> views_after = renderer.TagViews(0, still);
  const std::vector<TagView> right_after = renderer.TagViews(1, still);
  // A table marker (index 0) moves in the left image by about 2 degrees'
  // worth of focal length; the right camera is untouched.
  const double moved = (views_after[0].center_px - views_before[0].center_px).norm();
  EXPECT_GT(moved, 10.0);
  EXPECT_GT(cv::norm(later.image[0], image_before, cv::NORM_L1), 0.0);
  DeskRenderer untouched(Quiet());
  EXPECT_LT((right_after[0].center_px - untouched.TagViews(1, still)[0].center_px).norm(), 1e-9);
  // The image shows the marker where the moved truth says.
  EXPECT_EQ(renderer.camera_from_world(0).matrix(),
            rig.events().CameraFromWorldAt(0, after / s.fps).matrix());
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0f;
  detector->nthreads = 1;
  cv::Mat gray;
  cv::cvtColor(later.image[0], gray, cv::COLOR_BGR2GRAY);
  image_u8_t image{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
  zarray_t* detections = apriltag_detector_detect(detector, &image);
  int found = 0;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(detections, i, &d);
    for (const TagView& v : views_after) {
      if (v.tag != d->id || v.block >= 0 || !v.detectable) continue;
      ++found;
      EXPECT_LT((Eigen::Vector2d(d->c[0] - 0.5, d->c[1] - 0.5) - v.center_px).norm(), 1.0)
          << "marker " << v.tag;
    }
  }
  apriltag_detections_destroy(detections);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  EXPECT_GE(found, 3);
}

}  // namespace
}  // namespace heed
