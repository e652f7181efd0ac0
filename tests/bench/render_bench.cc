// Frames rendered per second per camera by the simulated desk's renderer
// (EGL, Mesa llvmpipe here), at the example scenario's 640x480 and at
// 1280x720, with the example's motion blur (6 sub-frame samples over the
// exposure) and without, with and without the static-layer cache; and the
// cost and tag-corner accuracy of each multisampling level. Every benchmark
// reports wall time and the process's CPU time (llvmpipe rasterises on its
// own threads, so the CPU column is what a busy machine pays).

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "tests/bench/bench_scenario.h"

#include "engine/sim/demonstrator.h"
#include "engine/sim/desk_renderer.h"
#include "engine/sim/scenario.h"

namespace heed {
namespace {

Scenario BenchScenario(int width_px, int height_px, bool motion_blur) {
  // Same horizontal field of view as the example's 640 px cameras.
  Scenario scenario = ResizedExampleScenario(width_px, height_px, KeepFieldOfView::kHorizontal);
  scenario.imaging.motion_blur = motion_blur;
  return scenario;
}

// One camera's frames from the middle of the demonstration, where the arm
// is moving (a still desk would let the renderer skip the blur samples),
// in order as a recording renders them; with the static layer cached (the
// default) and without (every sample draws the whole desk).
void BM_RenderFrame(benchmark::State& state) {
  const int width_px = static_cast<int>(state.range(0));
  const int height_px = static_cast<int>(state.range(1));
  const bool blur = state.range(2) != 0;
  const Scenario scenario = BenchScenario(width_px, height_px, blur);
  const Demonstrator demonstrator(scenario);
  DeskRendererOptions options;
  options.cache_static_layer = state.range(3) != 0;
  DeskRenderer renderer(scenario, options);
  const int first = demonstrator.frame_count() / 4;
  const int span = demonstrator.frame_count() / 2;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.RenderFrame(0, first + (i++ % span), demonstrator).data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["static_layer_renders"] = renderer.static_layer_renders();
  state.SetLabel(renderer.gl_renderer());
}
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"width", "height", "blur", "cache"})
    ->Args({640, 480, 1, 1})
    ->Args({640, 480, 1, 0})
    ->Args({640, 480, 0, 1})
    ->Args({640, 480, 0, 0})
    ->Args({1280, 720, 1, 1})
    ->Args({1280, 720, 1, 0})
    ->Args({1280, 720, 0, 1})
    ->Args({1280, 720, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The floor of a recorded frame: frame 0, where nothing moves, so after the
// first call no GL work is left, only the composite of the cached static
// layer and the sensor noise.
void BM_RenderStillFrame(benchmark::State& state) {
  const Scenario scenario =
      BenchScenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), true);
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderFrame(0, 0, demonstrator).data);
  state.counters["static_layer_renders"] = renderer.static_layer_renders();
}
BENCHMARK(BM_RenderStillFrame)
    ->ArgNames({"width", "height"})
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// What an evaluation pays: every frame of the example demonstration from
// both cameras, in recording order, blur and noise as the scenario asks
// (cache on). One iteration is the whole demonstration; the counters give
// the CPU time of the process (llvmpipe's threads included) and the wall
// time per camera frame, and how many frames were rendered.
void BM_RenderDemonstration(benchmark::State& state) {
  const Scenario scenario =
      BenchScenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), true);
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  const int frames = demonstrator.frame_count();
  for (auto _ : state) {
    for (int f = 0; f < frames; ++f) {
      for (int camera = 0; camera < 2; ++camera) {
        benchmark::DoNotOptimize(renderer.RenderFrame(camera, f, demonstrator).data);
      }
    }
  }
  state.counters["camera_frames"] = 2.0 * frames;
  state.counters["frames_per_s"] =
      benchmark::Counter(2.0 * frames * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(renderer.gl_renderer());
}
BENCHMARK(BM_RenderDemonstration)
    ->ArgNames({"width", "height"})
    ->Args({640, 480})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// A single clean render (no blur, no noise) of a moving desk state.
void BM_RenderState(benchmark::State& state) {
  const Scenario scenario =
      BenchScenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), false);
  const Demonstrator demonstrator(scenario);
  DeskRenderer renderer(scenario);
  const DeskState desk = demonstrator.StateAt(0.5 * demonstrator.duration_s());
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderState(0, desk).data);
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderState)
    ->ArgNames({"width", "height"})
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// What multisampling costs and what it buys: frames of the moving desk at
// 1 (off), 2 and 4 samples per pixel, timed as BM_RenderFrame (cache on),
// and the AprilTag library's corner error against the true projection over
// eight frames of the demonstration and both cameras (every tag the truth
// calls detectable and clear over the exposure), reported as counters:
// corner_err_mean_px, corner_err_p95_px, corner_err_max_px, tags (found /
// expected).
struct CornerErrors {
  double mean_px = 0, p95_px = 0, max_px = 0;
  int expected = 0, found = 0;
};

CornerErrors MeasureCornerErrors(const Scenario& scenario, int msaa_samples) {
  DeskRendererOptions options;
  options.msaa_samples = msaa_samples;
  DeskRenderer renderer(scenario, options);
  const Demonstrator demonstrator(scenario);
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0f;
  detector->refine_edges = true;
  detector->nthreads = 1;
  std::vector<double> errors;
  CornerErrors result;
  const int frames = demonstrator.frame_count();
  const double half_exposure_s = 0.5 * scenario.imaging.exposure / scenario.fps;
  for (int i = 0; i < 8; ++i) {
    const int frame = i * (frames - 1) / 7;
    const double t_s = frame / scenario.fps;
    for (int camera = 0; camera < 2; ++camera) {
      const cv::Mat image = renderer.RenderFrame(camera, frame, demonstrator);
      const std::vector<TagView> views = renderer.TagViews(camera, demonstrator.StateAt(t_s));
      const std::vector<TagView> start =
          renderer.TagViews(camera, demonstrator.StateAt(t_s - half_exposure_s));
      const std::vector<TagView> end = renderer.TagViews(camera, demonstrator.StateAt(t_s + half_exposure_s));
      cv::Mat gray;
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      image_u8_t u8{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
      zarray_t* detections = apriltag_detector_detect(detector, &u8);
      for (size_t v = 0; v < views.size(); ++v) {
        if (!views[v].detectable || !start[v].unoccluded || !end[v].unoccluded) continue;
        ++result.expected;
        for (int d = 0; d < zarray_size(detections); ++d) {
          apriltag_detection_t* det = nullptr;
          zarray_get(detections, d, &det);
          if (det->id != views[v].tag) continue;
          ++result.found;
          // The library's pixel centres are at +0.5 (AprilRobotics/apriltag#121).
          for (int k = 0; k < 4; ++k) {
            const Eigen::Vector2d corner(det->p[k][0] - 0.5, det->p[k][1] - 0.5);
            errors.push_back((corner - views[v].corners_px[k]).norm());
          }
          break;
        }
      }
      apriltag_detections_destroy(detections);
    }
  }
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    double sum = 0;
    for (double e : errors) sum += e;
    result.mean_px = sum / errors.size();
    result.p95_px = errors[static_cast<size_t>(0.95 * (errors.size() - 1))];
    result.max_px = errors.back();
  }
  return result;
}

void BM_RenderFrameMsaa(benchmark::State& state) {
  const int width_px = static_cast<int>(state.range(0));
  const int height_px = static_cast<int>(state.range(1));
  const int msaa = static_cast<int>(state.range(2));
  const Scenario scenario = BenchScenario(width_px, height_px, true);
  const CornerErrors errors = MeasureCornerErrors(scenario, msaa);
  const Demonstrator demonstrator(scenario);
  DeskRendererOptions options;
  options.msaa_samples = msaa;
  DeskRenderer renderer(scenario, options);
  const int first = demonstrator.frame_count() / 4;
  const int span = demonstrator.frame_count() / 2;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.RenderFrame(0, first + (i++ % span), demonstrator).data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["corner_err_mean_px"] = errors.mean_px;
  state.counters["corner_err_p95_px"] = errors.p95_px;
  state.counters["corner_err_max_px"] = errors.max_px;
  state.counters["tags_found"] = errors.found;
  state.counters["tags_expected"] = errors.expected;
}
BENCHMARK(BM_RenderFrameMsaa)
    ->ArgNames({"width", "height", "msaa"})
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Args({640, 480, 4})
    ->Args({1280, 720, 1})
    ->Args({1280, 720, 2})
    ->Args({1280, 720, 4})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace heed
