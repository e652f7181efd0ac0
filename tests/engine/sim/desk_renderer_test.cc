#include "engine/sim/desk_renderer.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/sim/demonstrator.h"
#include "engine/sim/scenario.h"
#include "tests/support/scenario_file.h"

namespace heed {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(HEED_SOURCE_DIR) + "/resources/scenarios/" + name;
}

// The desk before anything moves: blocks on the table where the scenario
// puts them, no arm.
DeskState InitialState(const Scenario& scenario) {
  DeskState state;
  for (const auto& block : scenario.blocks) {
    BlockState b;
    b.id = block.id;
    b.center_in_world = Eigen::Vector3d(block.position.x(), block.position.y(), 0.5 * block.size_m);
    state.blocks.push_back(b);
  }
  return state;
}

struct Detection {
  int id = -1;
  std::array<Eigen::Vector2d, 4> corners;
};

// The AprilTag library as perception will run it: tag36h11, full
// resolution, edge refinement, one thread.
class Detector {
 public:
  Detector() : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
    apriltag_detector_add_family(detector_, family_);
    detector_->quad_decimate = 1.0f;
    detector_->refine_edges = true;
    detector_->nthreads = 1;
  }
  ~Detector() {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
  }
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  std::map<int, Detection> Detect(const cv::Mat& bgr) {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    image_u8_t image{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
    zarray_t* detections = apriltag_detector_detect(detector_, &image);
    std::map<int, Detection> out;
    for (int i = 0; i < zarray_size(detections); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(detections, i, &d);
      Detection det;
      det.id = d->id;
      // The library puts pixel centres at +0.5 (its image origin is the
      // top-left corner of the first pixel; AprilRobotics/apriltag#121),
      // OpenCV and the renderer's truth at integers.
      for (int k = 0; k < 4; ++k) det.corners[k] = Eigen::Vector2d(d->p[k][0] - 0.5, d->p[k][1] - 0.5);
      out[d->id] = det;
    }
    apriltag_detections_destroy(detections);
    return out;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* detector_;
};

// Every tag the truth says is in plain view and large enough is found, with
// each corner within `tolerance_px` of the true corner; `also_clear` (if
// given) must agree the tag is unoccluded (views of the same camera at
// other instants). Returns how many were checked.
int ExpectVisibleTagsDetected(const std::vector<TagView>& views, const cv::Mat& image, Detector* detector,
                              double tolerance_px, const std::string& where,
                              const std::vector<std::vector<TagView>>& also_clear = {}) {
  const std::map<int, Detection> detections = detector->Detect(image);
  int checked = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    const TagView& view = views[i];
    if (!view.detectable) continue;
    bool clear = true;
    for (const auto& other : also_clear) clear = clear && other[i].unoccluded;
    if (!clear) continue;
    ++checked;
    auto it = detections.find(view.tag);
    EXPECT_NE(it, detections.end()) << where << ": tag " << view.tag << " (block " << view.block
                                    << ", min edge " << view.min_edge_px << " px) not detected";
    if (it == detections.end()) continue;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT((it->second.corners[k] - view.corners_px[k]).norm(), tolerance_px)
          << where << ": tag " << view.tag << " corner " << k << " detected at "
          << it->second.corners[k].transpose() << ", true " << view.corners_px[k].transpose();
    }
  }
  // Nothing the detector finds may be a tag the truth places elsewhere.
  for (const auto& [id, det] : detections) {
    bool known = false;
    for (const TagView& view : views) known = known || view.tag == id;
    EXPECT_TRUE(known) << where << ": detected tag " << id << " is not in the scene";
  }
  return checked;
}

TEST(DeskRenderer, SameScenarioAndFrameRenderByteIdentical) {
  const Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath("task1-example.json"));
  const Demonstrator demonstrator(scenario);
  const int frame = demonstrator.frame_count() / 3;
  cv::Mat first[2], second[2];
  {
    DeskRenderer renderer(scenario);
    for (int camera = 0; camera < 2; ++camera)
      first[camera] = renderer.RenderFrame(camera, frame, demonstrator);
  }
  {
    DeskRenderer renderer(scenario);
    for (int camera = 0; camera < 2; ++camera)
      second[camera] = renderer.RenderFrame(camera, frame, demonstrator);
  }
  for (int camera = 0; camera < 2; ++camera) {
    ASSERT_EQ(first[camera].type(), CV_8UC3);
    ASSERT_EQ(first[camera].size(), cv::Size(640, 480));
    ASSERT_EQ(second[camera].size(), first[camera].size());
    EXPECT_EQ(cv::norm(first[camera], second[camera], cv::NORM_INF), 0.0) << "camera " << camera;
  }
  // And the two cameras see different pictures (each its own pose).
  EXPECT_GT(cv::norm(first[0], first[1], cv::NORM_L1), 0.0);
}

TEST(DeskRenderer, InitialTagsAreDetectedAtTheirTrueCorners) {
  Detector detector;
  for (const char* name : {"task1-example.json", "task2-example.json"}) {
    const Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath(name));
    DeskRenderer renderer(scenario);
    const DeskState state = InitialState(scenario);
    for (int camera = 0; camera < 2; ++camera) {
      const cv::Mat image = renderer.RenderState(camera, state);
      const std::vector<TagView> views = renderer.TagViews(camera, state);
      const int checked = ExpectVisibleTagsDetected(views, image, &detector, 1.0,
                                                    std::string(name) + " camera " + std::to_string(camera));
      // The four table markers and at least every block's top tag.
      EXPECT_GE(checked, 4 + static_cast<int>(scenario.blocks.size())) << name << " camera " << camera;
    }
  }
}

TEST(DeskRenderer, TagsInRecordedFramesAreDetectedAtTheirTrueCorners) {
  Detector detector;
  for (const char* name : {"task1-example.json", "task2-example.json"}) {
    const Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath(name));
    const Demonstrator demonstrator(scenario);
    DeskRenderer renderer(scenario);
    const int frames = demonstrator.frame_count();
    int arm_frames = 0;
    int checked = 0;
    for (int i = 0; i < 8; ++i) {
      const int frame = i * (frames - 1) / 7;
      // The truth at the frame time; the detector sees the exposure's
      // average, so a tag counts only if it is clear at the exposure's start
      // and end too (the arm may sweep over it meanwhile).
      const double t_s = frame / scenario.fps;
      const double half_exposure_s = 0.5 * scenario.imaging.exposure / scenario.fps;
      const DeskState state = demonstrator.StateAt(t_s);
      arm_frames += state.arm.present ? 1 : 0;
      for (int camera = 0; camera < 2; ++camera) {
        const cv::Mat image = renderer.RenderFrame(camera, frame, demonstrator);
        const std::vector<TagView> views = renderer.TagViews(camera, state);
        const std::vector<std::vector<TagView>> edges = {
            renderer.TagViews(camera, demonstrator.StateAt(t_s - half_exposure_s)),
            renderer.TagViews(camera, demonstrator.StateAt(t_s + half_exposure_s))};
        checked += ExpectVisibleTagsDetected(
            views, image, &detector, 1.0,
            std::string(name) + " frame " + std::to_string(frame) + " camera " + std::to_string(camera),
            edges);
      }
    }
    EXPECT_GT(arm_frames, 2) << name << ": too few sampled frames show the arm";
    EXPECT_GE(checked, 8 * 2 * 5) << name;
  }
}

const TagView& ViewOf(const std::vector<TagView>& views, int tag) {
  for (const auto& v : views) {
    if (v.tag == tag) return v;
  }
  throw std::runtime_error("no view of tag " + std::to_string(tag));
}

TEST(DeskRenderer, ABystandersArmOccludesTheTagsItPassesOver) {
  // A second person's hand sweeps along the row of task 1, a little in
  // front of it, at 18 cm: it comes between the cameras and block 2's top
  // tag (block 2 is never touched by the demonstrator).
  Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath("task1-example.json"));
  BystanderSpec b;
  b.start_s = 0.2;
  b.duration_s = 2.0;
  b.from = Eigen::Vector2d(-0.35, -0.08);
  b.to = Eigen::Vector2d(0.2, -0.08);
  b.height_m = 0.18;
  scenario.bystanders.push_back(b);
  const Demonstrator demonstrator(scenario);
  const Demonstrator::BystanderTiming w = demonstrator.bystander_timings().at(0);
  DeskRenderer renderer(scenario);
  const int kTopOfBlock2 = 20;
  for (int camera = 0; camera < 2; ++camera) {
    SCOPED_TRACE("camera " + std::to_string(camera));
    // Before the bystander reaches in the tag is in plain view.
    EXPECT_TRUE(
        ViewOf(renderer.TagViews(camera, demonstrator.StateAt(w.enter_s - 0.05)), kTopOfBlock2).unoccluded);
    // The cameras' lines of sight to the tag cross the sweep 40 % (left
    // camera) and 58 % (right) of the way along; sampled finely around
    // there, and at both ends, where the hand is far from the tag.
    std::vector<double> taus = {0.0, 1.0};
    for (int k = 0; k <= 24; ++k) taus.push_back(0.3 + 0.4 * k / 24);
    int hidden_by_bystander = 0;
    for (double tau : taus) {
      const DeskState with = demonstrator.StateAt(w.sweep_begin_s + tau * (w.sweep_end_s - w.sweep_begin_s));
      ASSERT_TRUE(with.bystander.present);
      DeskState without = with;
      without.bystander.present = false;
      const TagView seen = ViewOf(renderer.TagViews(camera, with), kTopOfBlock2);
      const TagView clear = ViewOf(renderer.TagViews(camera, without), kTopOfBlock2);
      // The arm only ever takes pixels away.
      EXPECT_LE(seen.visible_fraction, clear.visible_fraction + 1e-12);
      if (clear.unoccluded && !seen.unoccluded) ++hidden_by_bystander;
      if (tau == 0.0 || tau == 1.0) {
        EXPECT_EQ(seen.unoccluded, clear.unoccluded) << "tau " << tau;
      }
    }
    EXPECT_GE(hidden_by_bystander, 2) << "the bystander's hand never hid block 2's top tag";
    EXPECT_LE(hidden_by_bystander, 20) << "the bystander hid block 2's top tag all along the sweep";
  }
  // And it is drawn: the frame with the arm differs from the one without.
  const DeskState with = demonstrator.StateAt(0.5 * (w.sweep_begin_s + w.sweep_end_s));
  DeskState without = with;
  without.bystander.present = false;
  cv::Mat diff;
  cv::absdiff(renderer.RenderState(0, with), renderer.RenderState(0, without), diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(diff > 40), 500);
}

TEST(DeskRenderer, DistortedPixelsLandWhereProjectPointsPutsThem) {
  Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath("task1-example.json"));
  for (auto& camera : scenario.cameras) camera.intrinsics.distortion = {-0.18, 0.05, 0.001, -0.0015, 0.0};
  DeskRenderer renderer(scenario);
  Detector detector;
  const DeskState state = InitialState(scenario);
  for (int camera = 0; camera < 2; ++camera) {
    const CameraSpec& spec = scenario.cameras[camera];
    const cv::Mat image = renderer.RenderState(camera, state);
    const std::vector<TagView> views = renderer.TagViews(camera, state);
    // The truth's corners are cv::projectPoints' answer for the markers.
    const Rigid3d camera_from_world = spec.CameraFromWorld();
    const Eigen::AngleAxisd rotation(camera_from_world.linear());
    const Eigen::Vector3d rvec_eigen = rotation.angle() * rotation.axis();
    const cv::Vec3d rvec(rvec_eigen.x(), rvec_eigen.y(), rvec_eigen.z());
    const cv::Vec3d tvec(camera_from_world.translation().x(), camera_from_world.translation().y(),
                         camera_from_world.translation().z());
    const CameraIntrinsics& in = spec.intrinsics;
    const cv::Matx33d k(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
    const std::vector<double> d(in.distortion.begin(), in.distortion.end());
    for (const auto& marker : scenario.table.markers) {
      const double h = 0.5 * marker.size_m;
      // Detection order: tag (-1, 1), (1, 1), (1, -1), (-1, -1), tag x = +x
      // and tag y (down the image of the tag) = -y on the table.
      const std::vector<cv::Point3d> corners_in_world = {{marker.center.x() - h, marker.center.y() - h, 0},
                                                         {marker.center.x() + h, marker.center.y() - h, 0},
                                                         {marker.center.x() + h, marker.center.y() + h, 0},
                                                         {marker.center.x() - h, marker.center.y() + h, 0}};
      std::vector<cv::Point2d> projected;
      cv::projectPoints(corners_in_world, rvec, tvec, k, d, projected);
      const TagView* view = nullptr;
      for (const auto& v : views) {
        if (v.tag == marker.tag) view = &v;
      }
      ASSERT_NE(view, nullptr);
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(view->corners_px[c].x(), projected[c].x, 1e-6);
        EXPECT_NEAR(view->corners_px[c].y(), projected[c].y, 1e-6);
      }
    }
    // The distortion is strong enough to matter: some marker corner moves
    // by more than 2 px against the pinhole projection.
    double largest_shift_px = 0;
    for (const auto& marker : scenario.table.markers) {
      const Eigen::Vector3d p = camera_from_world * Eigen::Vector3d(marker.center.x(), marker.center.y(), 0);
      const Eigen::Vector2d pinhole(in.fx * p.x() / p.z() + in.cx, in.fy * p.y() / p.z() + in.cy);
      Eigen::Vector2d distorted;
      ASSERT_TRUE(ProjectToPixel(in, p, &distorted));
      largest_shift_px = std::max(largest_shift_px, (distorted - pinhole).norm());
    }
    EXPECT_GT(largest_shift_px, 2.0);
    // And the rendered pixels agree: the detector finds the tags there.
    const int checked =
        ExpectVisibleTagsDetected(views, image, &detector, 1.0, "distorted camera " + std::to_string(camera));
    EXPECT_GE(checked, 4);
  }
}

// The example with camera 1 given lens distortion, so that the partial
// remap of the moving box is covered too; `half` halves the image size (the
// cache's behaviour does not depend on the resolution, a test's run time
// does).
Scenario ScenarioWithDistortion(const std::string& name, bool half) {
  Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath(name));
  for (auto& camera : scenario.cameras) {
    if (!half) break;
    CameraIntrinsics& in = camera.intrinsics;
    in.fx *= 0.5;
    in.fy *= 0.5;
    in.cx = 0.5 * (in.cx + 0.5) - 0.5;
    in.cy = 0.5 * (in.cy + 0.5) - 0.5;
    in.width_px /= 2;
    in.height_px /= 2;
  }
  scenario.cameras[1].intrinsics.distortion = {-0.18, 0.05, 0.001, -0.0015, 0.0};
  return scenario;
}

// The first frame at which a block is held and the first after it at
// which it is released.
std::pair<int, int> FirstCarry(const Demonstrator& demonstrator, const Scenario& scenario) {
  int pick = -1;
  for (int f = 0; f < demonstrator.frame_count(); ++f) {
    const int held = demonstrator.StateAt(f / scenario.fps).held_block;
    if (pick < 0 && held >= 0) pick = f;
    if (pick >= 0 && held < 0) return {pick, f};
  }
  return {pick, -1};
}

TEST(DeskRenderer, CachedStaticLayerRendersWhatTheWholeDeskRenderDoes) {
  const Scenario scenario = ScenarioWithDistortion("task1-example.json", true);
  const Demonstrator demonstrator(scenario);
  const auto [pick, release] = FirstCarry(demonstrator, scenario);
  ASSERT_GT(pick, 4);
  ASSERT_GT(release, pick);
  DeskRendererOptions uncached_options;
  uncached_options.cache_static_layer = false;
  DeskRenderer cached(scenario);
  DeskRenderer uncached(scenario, uncached_options);
  // Before the pick (the arm reaches in), the carry (every other frame)
  // and after the release, in the order a recording renders them.
  std::vector<int> frames;
  for (int f = pick - 4; f <= pick + 2; ++f) frames.push_back(f);
  for (int f = pick + 4; f < release - 2; f += 6) frames.push_back(f);
  for (int f = release - 2; f <= release + 4; ++f) frames.push_back(f);
  cv::Mat first_cached[2];
  int frames_with_motion = 0;
  for (int frame : frames) {
    for (int camera = 0; camera < 2; ++camera) {
      const cv::Mat a = cached.RenderFrame(camera, frame, demonstrator);
      const cv::Mat b = uncached.RenderFrame(camera, frame, demonstrator);
      if (frame == frames.front()) first_cached[camera] = a;
      ASSERT_EQ(a.size(), b.size());
      ASSERT_EQ(a.type(), b.type());
      // The same triangles, samples and noise, the static layer drawn
      // first in both (depth ties between a moving and a static surface go
      // the same way): the same bytes.
      EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0)
          << "frame " << frame << " camera " << camera << ": "
          << cv::countNonZero(cv::Mat(cv::abs(a - b)).reshape(1)) << " channel values differ";
    }
    frames_with_motion += demonstrator.StateAt(frame / scenario.fps).arm.present ? 1 : 0;
  }
  EXPECT_GT(frames_with_motion, static_cast<int>(frames.size()) / 2);
  // The static layer was drawn when the clip started, when the held block
  // left it and when it came back at its new place: a few times per
  // camera, not once per frame.
  EXPECT_GE(cached.static_layer_renders(), 2 * 2);
  EXPECT_LE(cached.static_layer_renders(), 2 * 4);
  // A frame does not depend on what the renderer drew before it.
  for (int camera = 0; camera < 2; ++camera) {
    const cv::Mat again = cached.RenderFrame(camera, frames.front(), demonstrator);
    EXPECT_EQ(cv::norm(again, first_cached[camera], cv::NORM_INF), 0.0) << "camera " << camera;
  }
}

TEST(DeskRenderer, BlockSetDownIsDrawnAtItsNewPlaceWithTheCache) {
  // Full size: at half size the blocks' tags are too small to decode.
  const Scenario scenario = ScenarioWithDistortion("task1-example.json", false);
  const Demonstrator demonstrator(scenario);
  const auto [pick, release] = FirstCarry(demonstrator, scenario);
  ASSERT_GT(release, pick);
  const int moved_block = demonstrator.StateAt(pick / scenario.fps).held_block;
  // Long after the release: the arm gone or far, the block at rest.
  const int last = demonstrator.frame_count() - 1;
  const DeskState before = demonstrator.StateAt(0.0);
  const DeskState after = demonstrator.StateAt(last / scenario.fps);
  const BlockState* moved_before = nullptr;
  const BlockState* moved_after = nullptr;
  for (size_t i = 0; i < before.blocks.size(); ++i) {
    if (before.blocks[i].id == moved_block) {
      moved_before = &before.blocks[i];
      moved_after = &after.blocks[i];
    }
  }
  ASSERT_NE(moved_before, nullptr);
  ASSERT_GT((moved_after->center_in_world - moved_before->center_in_world).norm(), 0.05);

  DeskRenderer renderer(scenario);
  Detector detector;
  for (int camera = 0; camera < 2; ++camera) {
    renderer.RenderFrame(camera, 0, demonstrator);  // the cache holds the block at its old place
    const cv::Mat image = renderer.RenderFrame(camera, last, demonstrator);
    const std::vector<TagView> views = renderer.TagViews(camera, after);
    // Every visible tag, the moved block's too, where the truth puts it now
    // (a stale static layer would show it at the old place, or twice).
    ExpectVisibleTagsDetected(views, image, &detector, 1.0, "camera " + std::to_string(camera));
    int moved_tags = 0;
    for (const TagView& view : views) moved_tags += view.block == moved_block && view.detectable ? 1 : 0;
    EXPECT_GE(moved_tags, 1) << "camera " << camera << ": the moved block shows no detectable tag";
    // And the old place shows what is there without the block, as the
    // render of the end state from scratch does (up to the noise, sigma 2).
    const cv::Mat clean = renderer.RenderState(camera, after);
    int old_places = 0;
    for (const TagView& view : renderer.TagViews(camera, before)) {
      if (view.block != moved_block || !view.in_image) continue;
      const cv::Rect patch =
          cv::Rect(static_cast<int>(view.center_px.x()) - 3, static_cast<int>(view.center_px.y()) - 3, 7, 7) &
          cv::Rect(0, 0, image.cols, image.rows);
      ASSERT_FALSE(patch.empty());
      cv::Mat diff;
      cv::absdiff(image(patch), clean(patch), diff);
      const cv::Scalar mean = cv::mean(diff);
      EXPECT_LT(std::max({mean[0], mean[1], mean[2]}), 4.0)
          << "camera " << camera << ": tag " << view.tag << "'s old place";
      ++old_places;
    }
    EXPECT_GE(old_places, 1) << "camera " << camera;
  }
}

TEST(DeskRenderer, BadCameraIndexIsAClearError) {
  const Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath("task1-example.json"));
  DeskRenderer renderer(scenario);
  const DeskState state = InitialState(scenario);
  try {
    renderer.RenderState(2, state);
    FAIL() << "camera 2 rendered";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera index 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderer.TagViews(-1, state), std::invalid_argument);
}

TEST(DeskRenderer, NoiseSigmaOnAFlatRegionMatchesTheScenario) {
  Scenario scenario = testing::LoadScenarioOrThrow(ScenarioPath("task1-example.json"));
  scenario.imaging.noise_sigma = 3.0;
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  // Frame 0: the arm is out of view and nothing moves. The clean render's
  // flat table area is the reference; the difference is the noise.
  const cv::Mat frame = renderer.RenderFrame(0, 0, demonstrator);
  const cv::Mat clean = renderer.RenderState(0, demonstrator.StateAt(0.0));
  // A patch of bare table near the teacher's edge, between the markers.
  const cv::Rect patch(230, 320, 80, 40);
  cv::Mat clean_patch = clean(patch);
  cv::Scalar clean_mean, clean_stddev;
  cv::meanStdDev(clean_patch, clean_mean, clean_stddev);
  for (int c = 0; c < 3; ++c) ASSERT_LT(clean_stddev[c], 0.5) << "the reference patch is not flat";
  cv::Mat difference;
  cv::subtract(frame(patch), clean_patch, difference, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(difference.reshape(1), mean, stddev);
  // Rounding to 8 bits adds 1/12 gray level^2 of variance.
  EXPECT_NEAR(stddev[0], std::sqrt(9.0 + 1.0 / 12.0), 0.15);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  // Different frames get different noise.
  const cv::Mat next = renderer.RenderFrame(0, 1, demonstrator);
  EXPECT_GT(cv::norm(frame, next, cv::NORM_L1), 0.0);
}

TEST(DeskRendererOptions, CheckNamesTheOffendingField) {
  DeskRendererOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.blur_samples = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("blur_samples"), std::string::npos);
  options = DeskRendererOptions();
  options.facing_max_angle_deg = 120;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("facing_max_angle_deg"), std::string::npos);
}

}  // namespace
}  // namespace heed
